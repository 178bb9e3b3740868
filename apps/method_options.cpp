#include "method_options.h"

#include "curv/core/error.h"

#include <cmath>

namespace curv::app {

std::shared_ptr<MethodFlags> add_method_flags(CLI::App& sub) {
  auto f = std::make_shared<MethodFlags>();
  sub.add_option("--normals", f->normals,
                 "Input normals: auto (file's, else max / pca), input, max (Max 1999), area, "
                 "angle, pca, or robust[:N] (N passes of the paper's section 3 re-estimation; "
                 "robust: its refinement passes)")
      ->capture_default_str();
  sub.add_option("-j,--threads", f->threads, "Threads (0: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  const std::string g = "Robust estimator";
  sub.add_flag("--paper", f->paper,
               "robust: the paper's exact settings (region 3x, pure 1/d^2 prior, no normal "
               "refinement) instead of the project's defaults")
      ->group(g);
  sub.add_option("--region-scale", f->region_scale,
                 "robust: operating radius / mean 6-NN distance (default 3), or auto: the "
                 "re-estimation passes choose each vertex's radius from the data (see robust.h)")
      ->group(g);
  sub.add_option("--refine-region-scale", f->refine_region_scale,
                 "robust: operating radius / mean 6-NN distance of the normal re-estimation passes")
      ->check(CLI::PositiveNumber)
      ->group(g);
  sub.add_option("--refine-sampling", f->refine_sampling,
                 "robust: all-pairs or edges, the samples of the normal re-estimation passes")
      ->group(g);
  sub.add_option("--refine-curvature-radius", f->refine_curvature_radius,
                 "robust: bound of the re-estimation radius in radii of curvature (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  sub.add_option("--refine-noise-radius", f->refine_noise_radius,
                 "robust: bound of the re-estimation radius in sigma / |k| (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  sub.add_option("--wide-region-scale", f->wide_region_scale,
                 "robust: largest radius / mean 6-NN distance of the wide normal step after each "
                 "re-estimation pass (default 24; 0: no wide step)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  sub.add_option(
         "--wide-curvature-radius", f->wide_curvature_radius,
         "robust: bound of the wide step's radius in radii of curvature (default 0.4; 0: none)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  sub.add_option("--wide-noise-radius", f->wide_noise_radius,
                 "robust: bound of the wide step's radius in sigma / |k| (default 30; 0: none)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  sub.add_option("--max-iterations", f->max_iterations, "robust: IRLS iteration cap")
      ->check(CLI::PositiveNumber)
      ->group(g);
  sub.add_option("--leverage-cutoff", f->leverage_cutoff,
                 "robust: zero weight beyond this many sigmas (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  sub.add_option("--prior-offset", f->prior_offset,
                 "robust: constant term of the distance prior (paper: 0)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  sub.add_option("--residual-scaling", f->residual_scaling, "robust: none (paper) or length")
      ->group(g);
  sub.add_option("--normal-weight", f->normal_weight,
                 "robust: neighbour weights of the normal re-estimation")
      ->group(g);
  sub.add_option("--normal-model", f->normal_model,
                 "robust: normal-field model of the re-estimation")
      ->group(g);
  const std::string b = "Baselines";
  sub.add_option("--radius", f->nc_radius,
                 "normal-cycle-ball: radius as a multiple of the mean edge length (default 2)")
      ->check(CLI::PositiveNumber)
      ->group(b);
  sub.add_option("--radius-abs", f->nc_radius_abs,
                 "normal-cycle-ball: absolute radius (overrides --radius)")
      ->check(CLI::PositiveNumber)
      ->group(b);
  sub.add_option("--k", f->cubic_k, "cubic on point clouds: neighbours (default 20)")
      ->check(CLI::Range(3, 10000))
      ->group(b);
  sub.add_option("--rings", f->cubic_rings, "cubic on meshes: neighbourhood rings (default 2)")
      ->check(CLI::Range(1, 10))
      ->group(b);
  return f;
}

void apply_normals_spec(const std::string& spec, EstimateOptions& o) {
  if (spec.rfind("robust", 0) == 0) {
    o.normals.method = NormalMethod::automatic;
    if (spec == "robust") {
      o.robust.refine_normals = std::max(1, o.robust.refine_normals);
    } else if (spec.size() > 7 && spec[6] == ':') {
      try {
        size_t used = 0;
        const int n = std::stoi(spec.substr(7), &used);
        if (used != spec.size() - 7 || n < 0 || n > 100) throw std::invalid_argument(spec);
        o.robust.refine_normals = n;
      } catch (const std::exception&) {
        throw UsageError("--normals " + spec + ": expected robust or robust:N with 0 <= N <= 100");
      }
    } else {
      throw UsageError("--normals " + spec + ": expected robust or robust:N");
    }
    o.robust_input_normals = true;
    return;
  }
  o.normals.method = parse_normal_method(spec);
  o.robust_input_normals = false;
}

void apply_method_flags(const MethodFlags& f, EstimateOptions& o, RunOptions& run) {
  if (f.paper) o.robust = RobustOptions::paper();
  if (f.region_scale == "auto") {
    o.robust.adapt_refinement_region();
  } else if (!f.region_scale.empty()) {
    double x = 0.0;
    try {
      size_t used = 0;
      x = std::stod(f.region_scale, &used);
      if (used != f.region_scale.size()) throw std::invalid_argument(f.region_scale);
    } catch (const std::exception&) {
      throw UsageError("--region-scale " + f.region_scale + ": expected a number > 0 or auto");
    }
    if (!(x > 0.0) || !std::isfinite(x))
      throw UsageError("--region-scale " + f.region_scale + ": expected a number > 0 or auto");
    o.robust.region_scale = x;
  }
  if (f.refine_region_scale > 0) o.robust.refine_region_scale = f.refine_region_scale;
  if (f.refine_curvature_radius >= 0) o.robust.refine_curvature_radius = f.refine_curvature_radius;
  if (f.refine_noise_radius >= 0) o.robust.refine_noise_radius = f.refine_noise_radius;
  if (!f.refine_sampling.empty())
    o.robust.refine_edges = parse_robust_sampling(f.refine_sampling) == RobustSampling::edges;
  if (f.wide_region_scale >= 0) o.robust.wide_region_scale = f.wide_region_scale;
  if (f.wide_curvature_radius >= 0) o.robust.wide_curvature_radius = f.wide_curvature_radius;
  if (f.wide_noise_radius >= 0) o.robust.wide_noise_radius = f.wide_noise_radius;
  if (f.max_iterations > 0) o.robust.max_iterations = f.max_iterations;
  if (f.leverage_cutoff >= 0) o.robust.leverage_cutoff = f.leverage_cutoff;
  if (f.prior_offset >= 0) o.robust.prior_offset = f.prior_offset;
  if (!f.residual_scaling.empty())
    o.robust.residual_scaling = parse_residual_scaling(f.residual_scaling);
  if (!f.normal_weight.empty())
    o.robust.normal_weight = parse_robust_normal_weight(f.normal_weight);
  if (!f.normal_model.empty()) o.robust.normal_model = parse_robust_normal_model(f.normal_model);
  if (f.nc_radius > 0) o.normal_cycle_ball.radius = f.nc_radius;
  if (f.nc_radius_abs > 0) o.normal_cycle_ball.radius_abs = f.nc_radius_abs;
  if (f.cubic_k > 0) o.cubic.k = f.cubic_k;
  if (f.cubic_rings > 0) o.cubic.rings = f.cubic_rings;
  run.threads = f.threads;
  apply_normals_spec(f.normals, o);
}

std::string methods_for(bool mesh) {
  std::string s;
  for (const auto& m : available_methods())
    if (mesh ? m.meshes : m.point_clouds) s += (s.empty() ? "" : ",") + std::string(m.name);
  return s;
}

}  // namespace curv::app
