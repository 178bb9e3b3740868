#include "method_options.h"

namespace curv::app {

std::shared_ptr<MethodCli> add_method_flags(CLI::App& sub) {
  return std::make_shared<MethodCli>(sub, frontend::estimate_options());
}

void apply_method_flags(const MethodFlags& flags, EstimateOptions& options, RunOptions& run) {
  frontend::EstimateTarget t{options, run};
  flags.apply(t);
  options = std::move(t.options);
  run = std::move(t.run);
}

int threads_of(const MethodFlags& flags) {
  EstimateOptions o;
  RunOptions run;
  apply_method_flags(flags, o, run);
  return run.threads;
}

std::string methods_for(bool mesh) {
  std::string s;
  for (const auto& m : available_methods())
    if (mesh ? m.meshes : m.point_clouds) s += (s.empty() ? "" : ",") + std::string(m.name);
  return s;
}

}  // namespace curv::app
