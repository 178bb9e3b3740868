#include "command_line.h"

#include <string_view>

namespace curv::app {

void CommandLine::parse(int argc, const char* const* argv) {
  // The subcommand is the first word that is not a flag (the app's own flags take no value).
  int sub = 1;
  while (sub < argc && argv[sub][0] == '-') ++sub;
  int end = argc;
  globals_.task_words.clear();
  if (sub < argc && std::string_view(argv[sub]) == "batch")
    for (int i = sub + 1; i < argc; ++i)
      if (std::string_view(argv[i]) == "--") {
        globals_.task_words.assign(argv + i + 1, argv + argc);
        end = i;
        break;
      }
  if (end == argc && sub < argc && std::string_view(argv[sub]) == "batch") {
    try {
      app_.parse(end, argv);
    } catch (const CLI::ExtrasError& e) {  // most likely the task's options without the "--"
      throw CLI::ExtrasError(std::string(e.what()) +
                                 " (the task's options go after \"--\": curv batch SOURCE... "
                                 "--task TASK -o OUT_DIR -- OPTIONS)",
                             CLI::ExitCodes::ExtrasError);
    }
    return;
  }
  app_.parse(end, argv);
}

CommandLine::CommandLine()
    : app_{
          "curv: robust statistical curvature estimation on meshes and point clouds\n"
          "(Kalogerakis, Simari, Nowrouzezahrai & Singh, SGP 2007) and its baselines.\n"
          "Exit codes: 0 ok, 1 usage error, 2 bad input or I/O error, 3 internal failure.",
          "curv"} {
  app_.require_subcommand(1);
  app_.set_help_all_flag("--help-all", "Show help for all subcommands");
  auto add = [this](const char* name, const char* desc, Job (*reg)(CLI::App&, Globals&)) {
    CLI::App* sub = app_.add_subcommand(name, desc);
    sub->add_flag("-q,--quiet", globals_.quiet, "No progress or summary on stderr");
    Job job = reg(*sub, globals_);
    sub->callback([this, job] { job_ = job; });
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
  add("batch",
      "Run estimate, segment, render or compare over a corpus (a folder, a glob, a manifest) into "
      "a mirrored output tree; resumable, in parallel worker processes",
      register_batch);
  add("render",
      "Line drawing (contours, suggestive contours, ridges, apparent ridges) of a mesh to PNG/SVG",
      register_render);
}

}  // namespace curv::app
