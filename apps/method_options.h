#pragma once
// Method options shared by every subcommand that runs estimators (estimate, eval, compare,
// render, segment): one place that turns flags into curv::EstimateOptions.
#include "curv/estimators/estimate.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace curv::app {

struct MethodFlags {
  std::string normals = "auto";  // auto|input|max|area|angle|pca|robust[:N]
  bool paper = false;
  std::string region_scale;  // a number, or auto
  double wide_region_scale = -1, wide_curvature_radius = -1, wide_noise_radius = -1;
  double refine_region_scale = 0, refine_curvature_radius = -1, refine_noise_radius = -1,
         leverage_cutoff = -1, prior_offset = -1, nc_radius = 0, nc_radius_abs = 0;
  int max_iterations = 0, cubic_k = 0, cubic_rings = 0;
  std::string residual_scaling, normal_weight, normal_model, refine_sampling;
  int threads = 0;
};

//! Adds --normals, --threads and the method-specific flags (grouped in --help).
std::shared_ptr<MethodFlags> add_method_flags(CLI::App& sub);

//! Applies the flags to `options` and the thread count to `run` (the method, the derivatives and
//! the progress are the caller's). \throw UsageError for bad values.
void apply_method_flags(const MethodFlags& flags, EstimateOptions& options, RunOptions& run);

//! Applies one --normals value ("max", "robust", "robust:3", ...): robust[:N] sets
//! robust.refine_normals (N, or the configured passes, at least one) and robust_input_normals.
void apply_normals_spec(const std::string& spec, EstimateOptions& options);

//! The methods that handle this kind of surface, comma-separated.
std::string methods_for(bool mesh);

}  // namespace curv::app
