// curv: robust curvature estimation on discretized surfaces (Kalogerakis et al. 2007) and the
// tools built on it. One executable, one subcommand per job.
#include "app.h"
#include "process_memory.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <new>

namespace {

// Ctrl-C, SIGTERM, SIGHUP or SIGQUIT: remove the temporary and
// staged output files, so no partial output and no output of an unfinished run is left behind.
// (SIGKILL cannot be caught: the next run writing the same output removes what it left.)
extern "C" void on_signal(int sig) {
  static const char* paths[4096];
  const int n = curv::pending_temp_files(paths, 4096);
  for (int i = 0; i < n; ++i) ::unlink(paths[i]);
  ::_exit(128 + sig);
}

}  // namespace

int main(int argc, char** argv) {
  curv::process_memory::use_policy();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);
  std::signal(SIGQUIT, on_signal);
  // A file-size limit (ulimit -f): the write fails with EFBIG instead of killing the process, so
  // the run ends as on a full disk: exit 2 naming the output, every temporary removed.
  std::signal(SIGXFSZ, SIG_IGN);

  using namespace curv::app;
  CLI::App app{
      "curv: robust statistical curvature estimation on meshes and point clouds\n"
      "(Kalogerakis, Simari, Nowrouzezahrai & Singh, SGP 2007) and its baselines.\n"
      "Exit codes: 0 ok, 1 usage error, 2 bad input or I/O error, 3 internal failure.",
      "curv"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for all subcommands");
  Globals globals;
  Runner runner;
  auto add = [&](const char* name, const char* desc, Runner (*reg)(CLI::App&, Globals&)) {
    CLI::App* sub = app.add_subcommand(name, desc);
    sub->add_flag("-q,--quiet", globals.quiet, "No progress or summary on stderr");
    Runner r = reg(*sub, globals);
    sub->callback([&runner, r] { runner = r; });
  };
  add("estimate", "Estimate curvature of a mesh or point cloud; write PLY and/or CSV",
      register_estimate);
  add("generate", "Tessellate an analytic surface; write the mesh and its exact curvature",
      register_generate);
  add("eval", "Measure estimators against analytic ground truth (the paper's Fig. 10)",
      register_eval);
  add("compare", "Run several estimators on one input and compare their outputs", register_compare);
  add("trace", "Follow the robust IRLS at one vertex (cost per iteration, final weights)",
      register_trace);
  add("methods", "List the curvature estimators", register_methods);
  add("segment", "Segment a mesh by curvature clustering; write .seg labels, coloured PLY, JSON",
      register_segment);
  add("segeval", "Score a segmentation against reference .seg files (Princeton benchmark metrics)",
      register_segeval);
  add("render",
      "Line drawing (contours, suggestive contours, ridges, apparent ridges) of a mesh to PNG/SVG",
      register_render);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  try {
    if (!runner) return kUsage;
    // One run's outputs together: written under temporary names, renamed at the end of a run
    // that succeeded, removed otherwise.
    curv::OutputTransaction outputs;
    const int rc = runner();
    if (rc == kOk) outputs.commit();
    return rc;
  } catch (const curv::UsageError& e) {
    std::cerr << "curv: error: " << e.what() << "\n";
    return kUsage;
  } catch (const curv::InputError& e) {
    std::cerr << "curv: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const curv::OutputError& e) {
    std::cerr << "curv: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "curv: error: out of memory (the input is too large for this machine)\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "curv: internal error: " << e.what() << "\n";
    return kInternal;
  }
}
