// curv: robust curvature estimation on discretized surfaces (Kalogerakis et al. 2007) and the
// tools built on it. One executable, one subcommand per job.
#include "command_line.h"
#include "process_memory.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <new>
#include <optional>

namespace {

// Ctrl-C, SIGTERM, SIGHUP or SIGQUIT: remove the temporary and
// staged output files, so no partial output and no output of an unfinished run is left behind.
// (SIGKILL cannot be caught: the next run writing the same output removes what it left.)
extern "C" void on_signal(int sig) {
  curv::remove_pending_temp_files();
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
  CommandLine cli;
  CLI::App& app = cli.app();
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  try {
    if (!cli.job().run) return kUsage;
    // One run's outputs together: written under temporary names, renamed at the end of a run
    // that succeeded, removed otherwise.
    std::optional<curv::OutputTransaction> outputs;
    if (!cli.job().commits_as_it_goes) outputs.emplace();
    const int rc = cli.job().run();
    if (rc == kOk && outputs) outputs->commit();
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
