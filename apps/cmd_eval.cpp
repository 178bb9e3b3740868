// curv eval: estimators against analytic ground truth, case by case (the paper's Fig. 10).
#include "app.h"
#include "method_options.h"

#include "curv/core/error.h"
#include "curv/estimators/estimate.h"
#include "curv/eval/accuracy.h"
#include "curv/io/atomic_file.h"
#include "curv/io/write.h"
#include "curv/surfaces/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

namespace curv::app {

namespace {
struct EvalArgs {
  std::string surfaces = "torus", tessellations = "regular", vertices = "10000", noise = "0",
              methods = "robust,robust-edge,rusinkiewicz", csv;
  std::uint64_t seed = 1;
  double slivers = kDefaultSliverFraction;
  bool point_cloud = false;
  std::shared_ptr<MethodCli> flags;
  CLI::Option* slivers_option = nullptr;  // --slivers, to tell its default from a given value
};

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

//! The lists of cases, every name and number checked before the first case runs.
struct EvalPlan {
  std::vector<std::string> surfaces, tessellations, methods, normal_specs;
  std::vector<int> counts;
  std::vector<double> noises;
};

EvalPlan plan_eval(const EvalArgs& a) {
  EvalPlan p;
  p.surfaces = split_list(a.surfaces);
  p.tessellations = split_list(a.tessellations);
  p.methods = split_list(a.methods);
  for (const auto& s : p.surfaces) parse_analytic_surface(s);
  for (const auto& t : p.tessellations) parse_tessellation(t);
  p.counts = parse_integers(a.vertices, "--vertices", 16, 50000000);
  p.noises = parse_numbers(a.noise, "--noise");
  for (double x : p.noises)
    if (x < 0.0 || x > 10.0) throw UsageError("--noise: each level must be in [0, 10]");
  for (const auto& m : p.methods) parse_method(m);
  const bool slivers_given = a.slivers_option->count() > 0;
  if (slivers_given &&
      std::find(p.tessellations.begin(), p.tessellations.end(), "slivers") == p.tessellations.end())
    throw UsageError(
        "--slivers applies to the slivers tessellation only (add it to --tessellation)");
  p.normal_specs = split_list(a.flags->given().text("normals"));
  for (const auto& spec : p.normal_specs) {
    MethodFlags flags = a.flags->given();
    flags.give("normals", spec);
    EstimateOptions eo;
    RunOptions run;
    apply_method_flags(flags, eo, run);
  }
  return p;
}

int run_eval(const EvalArgs& a, const Globals& g) {
  const EvalPlan plan = plan_eval(a);
  const auto &surfaces = plan.surfaces, &tessellations = plan.tessellations,
             &methods = plan.methods, &normal_specs = plan.normal_specs;
  const auto& counts = plan.counts;
  const auto& noises = plan.noises;
  const bool slivers_given = a.slivers_option->count() > 0;

  std::string csv =
      "surface,tessellation,target_vertices,vertices,noise,seed,method,rms_k1,rms_k2,rms_mean,"
      "gross_pct,failed,normal_err_deg,normal_err_p99_deg,dir_err_deg,us_per_vertex,normals,kind\n";
  std::printf("%-14s %-9s %8s %6s %-10s %-18s %10s %10s %7s %6s %8s %9s\n", "surface", "tess", "V",
              "noise", "normals", "method", "rms_k1", "rms_k2", "gross%", "failed", "n_err",
              "us/vert");
  for (const auto& sname : surfaces)
    for (const auto& tname : tessellations)
      for (int n : counts)
        for (double p : noises) {
          GenerateOptions go;
          go.surface = parse_analytic_surface(sname);
          go.tessellation = parse_tessellation(tname);
          go.vertices = n;
          go.noise = p;
          go.seed = a.seed;
          if (slivers_given && go.tessellation == Tessellation::slivers)
            go.sliver_fraction = a.slivers;
          GeneratedSurface gen = generate_surface(go);
          if (a.point_cloud) {  // the same points without their faces
            gen.mesh.kind = SurfaceKind::point_cloud;
            gen.mesh.faces.clear();
            gen.mesh.face_source.clear();
            gen.mesh.input_face_count = 0;
          }
          for (const auto& spec : normal_specs)
            for (const auto& m : methods) {
              EstimateOptions eo;
              RunOptions run;
              MethodFlags flags = a.flags->given();
              flags.give("normals", spec);
              apply_method_flags(flags, eo, run);
              eo.method = parse_method(m);
              Progress progress(g, sname + " " + std::to_string(n) + " " + m);
              run.progress = progress.fn();
              const auto t0 = std::chrono::steady_clock::now();
              const CurvatureField field = estimate_curvature(gen.mesh, eo, run);
              const double us = 1e6 * seconds_since(t0) / gen.mesh.num_vertices();
              const AccuracyStats st = measure_accuracy(field, gen.truth);
              std::printf("%-14s %-9s %8d %6.3f %-10s %-18s %10.3e %10.3e %7.2f %6d %8.3f %9.2f\n",
                          sname.c_str(), tname.c_str(), gen.mesh.num_vertices(), p, spec.c_str(),
                          m.c_str(), st.rms_k1, st.rms_k2, 100.0 * st.gross_fraction, st.failed,
                          st.normal_error_mean_deg, us);
              std::fflush(stdout);
              csv += sname + "," + tname + "," + std::to_string(n) + "," +
                     std::to_string(gen.mesh.num_vertices()) + ",";
              append_number(csv, p);
              csv += "," + std::to_string(a.seed) + "," + m;
              for (double x : {st.rms_k1, st.rms_k2, st.rms_mean, 100.0 * st.gross_fraction}) {
                csv += ',';
                append_number(csv, x);
              }
              csv += "," + std::to_string(st.failed);
              for (double x : {st.normal_error_mean_deg, st.normal_error_p99_deg,
                               st.direction_error_mean_deg}) {
                csv += ',';
                append_number(csv, x);
              }
              csv += "," + fmt("%.3f", us) + "," + spec + "," + (a.point_cloud ? "cloud" : "mesh") +
                     "\n";
            }
        }
  if (!a.csv.empty()) write_file_atomically(a.csv, csv);
  (void)g;
  return kOk;
}
}  // namespace

Job register_eval(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<EvalArgs>();
  sub.footer(
      "Prints per case and method: RMS error of k1 and k2 over interior vertices, gross\n"
      "errors (|k - k*| > 0.5 max|k*|, failed vertices included), mean normal error in\n"
      "degrees, time per vertex. Lists are comma-separated (also --normals, e.g. max,robust:1);\n"
      "every combination is run. Tessellations: regular, irregular, mixed, slivers (see\n"
      "curv generate --help; --slivers sets its share of near-duplicate vertices).");
  sub.add_option("-s,--surface", a->surfaces, "Surface(s)")->capture_default_str();
  sub.add_option("-t,--tessellation", a->tessellations,
                 "Tessellation(s): regular, irregular, mixed, slivers")
      ->capture_default_str();
  sub.add_option("-n,--vertices", a->vertices, "Vertex count(s), e.g. 2000,8000,32000")
      ->capture_default_str();
  sub.add_option("--noise", a->noise, "Noise level(s) as fractions of the median edge length")
      ->capture_default_str();
  sub.add_option("-m,--methods", a->methods, "Methods, comma-separated")->capture_default_str();
  sub.add_option("--seed", a->seed, "Random seed")->capture_default_str();
  a->slivers_option = sub.add_option("--slivers", a->slivers,
                                     "slivers: share of near-duplicate vertices, in [0, 0.5]")
                          ->capture_default_str();
  sub.add_flag("--point-cloud", a->point_cloud,
               "Drop the faces: estimate on the vertices as a point cloud");
  a->flags = add_method_flags(sub);
  sub.add_option("--csv", a->csv, "Also write the table as CSV");
  return {[a, &g] { return run_eval(*a, g); }, [a] { plan_eval(*a); }};
}

}  // namespace curv::app
