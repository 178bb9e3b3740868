#pragma once
// Method options shared by every subcommand that runs estimators (estimate, eval, compare,
// trace): the rows of frontend::estimate_options() as flags, turned into curv::EstimateOptions.
#include "option_table.h"

#include "curv/estimators/estimate.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace curv::app {

//! The method flags given on a command line.
using MethodFlags = frontend::Given<frontend::EstimateTarget>;
using MethodCli = CliOptions<frontend::EstimateTarget>;

//! Adds --normals, --threads and the method-specific flags (grouped in --help).
std::shared_ptr<MethodCli> add_method_flags(CLI::App& sub);

//! Applies the flags to `options` and the thread count to `run` (the method, the derivatives and
//! the progress are the caller's). \throw UsageError for bad values.
void apply_method_flags(const MethodFlags& flags, EstimateOptions& options, RunOptions& run);

//! The thread count the flags give (0: all cores).
int threads_of(const MethodFlags& flags);

//! The methods that handle this kind of surface, comma-separated.
std::string methods_for(bool mesh);

}  // namespace curv::app
