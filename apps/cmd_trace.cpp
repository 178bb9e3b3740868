// curv trace: the IRLS of the robust estimator at one vertex, iteration by iteration (the
// paper's Fig. 8), and the final sample weights around it (Figs. 6 and 7).
#include "app.h"
#include "method_options.h"
#include "option_table.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/robust.h"
#include "curv/io/atomic_file.h"
#include "curv/io/read.h"
#include "curv/io/write.h"
#include "curv/normals/normals.h"
#include "curv/surfaces/ground_truth.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

namespace curv::app {

namespace {
//! The noise of the generated surface unless --noise says otherwise: a trace is for noisy data.
constexpr double kTraceNoise = 0.2;

struct TraceArgs {
  std::string input, near = "5,0,0", csv, weights, method = "robust";
  int vertex = -1;
  std::shared_ptr<CliOptions<GenerateOptions>> generate;  // the surface when there is no input
  std::shared_ptr<MethodCli> flags;
};

//! What the flags give before a surface is read or generated: the point --near names.
Vec3 plan_trace(const TraceArgs& a) {
  if (a.method != "robust" && a.method != "robust-edge")
    throw UsageError("trace follows robust or robust-edge");
  MethodFlags flags = a.flags->given();
  if (!flags.find("normals")) flags.give("normals", std::string("max"));
  EstimateOptions eo;
  RunOptions run;
  apply_method_flags(flags, eo, run);
  if (a.input.empty()) {  // the generated surface's options
    GenerateOptions go;
    go.noise = kTraceNoise;
    a.generate->given().apply(go);
  }
  if (a.vertex >= 0) return Vec3::Zero();
  const std::vector<double> near = parse_numbers(a.near, "--near");
  if (near.size() != 3) throw UsageError("--near takes X,Y,Z");
  return Vec3(near[0], near[1], near[2]);
}

int run_trace(const TraceArgs& a, const Globals& g) {
  const Vec3 q = plan_trace(a);
  Surface surface;
  if (!a.input.empty()) {
    surface = read_surface(a.input);
  } else {
    GenerateOptions go;
    go.noise = kTraceNoise;
    a.generate->given().apply(go);
    surface = generate_surface(go).mesh;
  }
  int vertex = a.vertex;
  if (vertex < 0) {  // the vertex nearest to --near
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < surface.num_vertices(); ++i)
      if (const double d = (surface.positions[i] - q).squaredNorm(); d < best) {
        best = d;
        vertex = i;
      }
  }
  if (vertex < 0 || vertex >= surface.num_vertices())
    throw UsageError("--vertex " + std::to_string(vertex) + " is out of range");

  EstimateOptions eo;
  RunOptions run;
  MethodFlags flags = a.flags->given();
  // The default normals are Max's (meshes); a point cloud has no faces for them: its own normals
  // when the file has them, else PCA, as everywhere else.
  if (surface.is_mesh() && !flags.find("normals")) flags.give("normals", std::string("max"));
  apply_method_flags(flags, eo, run);
  RobustOptions ro = eo.robust;
  ro.sampling = a.method == "robust-edge" ? RobustSampling::edges : RobustSampling::all_pairs;
  // The fit on the --normals ones, re-estimated by the trace's own passes only with robust[:N].
  if (!eo.robust_input_normals) ro.refine_normals = 0;
  std::optional<MeshTopology> topology;
  if (surface.is_mesh()) topology.emplace(surface);
  const std::vector<Vec3> normals =
      vertex_normals(surface, topology ? &*topology : nullptr, eo.normals);
  const IrlsTrace t =
      robust_trace_vertex(surface, topology ? &*topology : nullptr, normals, vertex, ro, run);

  const Vec3& p = surface.positions[vertex];
  std::printf(
      "vertex %d at (%.4f, %.4f, %.4f): %s, %d IRLS solves, sigma %.4g (initial %.4g), "
      "radius %.4g, %zu points, %zu samples\n",
      vertex, p.x(), p.y(), p.z(), std::string(status_name(t.status)).c_str(), t.iterations,
      t.sigma, t.initial_sigma, t.radius, t.points.size(), t.samples.size());
  std::printf("%9s %14s %10s %10s\n", "iteration", "cost", "k1", "k2");
  std::string csv = "iteration,cost,k1,k2\n";
  for (size_t i = 0; i < t.cost.size(); ++i) {
    std::printf("%9zu %14.6g %10.5f %10.5f\n", i, t.cost[i], t.k[i].first, t.k[i].second);
    csv += std::to_string(i) + ",";
    append_number(csv, t.cost[i]);
    csv += ",";
    append_number(csv, t.k[i].first);
    csv += ",";
    append_number(csv, t.k[i].second);
    csv += "\n";
  }
  if (!a.csv.empty()) write_file_atomically(a.csv, csv);
  if (!a.weights.empty()) {
    std::vector<double> w(surface.positions.size(), std::numeric_limits<double>::quiet_NaN());
    double hi = 0;
    for (size_t i = 0; i < t.points.size(); ++i) {
      w[t.points[i]] = t.point_mean_robust_weight[i];
      hi = std::max(hi, t.point_mean_robust_weight[i]);
    }
    write_scalar_ply(a.weights, surface, w, 0.0, hi);
  }
  (void)g;
  return kOk;
}
}  // namespace

Job register_trace(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<TraceArgs>();
  sub.footer(
      "Without INPUT a surface is generated (default: the torus of the paper's Fig. 8 with\n"
      "20% noise, at the outer-equator vertex nearest (5, 0, 0)). CSV: iteration,cost,k1,k2.\n"
      "--weights writes a PLY coloured by the mean final Geman-McLure weight of the samples\n"
      "containing each vertex (grey outside the operating region), as in Figs. 6 and 7.");
  sub.add_option("input", a->input, "Mesh or point cloud (instead of a generated surface)");
  sub.add_option("-m,--method", a->method, "robust or robust-edge")->capture_default_str();
  a->generate = std::make_shared<CliOptions<GenerateOptions>>(sub, frontend::generate_options());
  a->generate->option("noise")->default_str(frontend::format_value(kTraceNoise));
  sub.add_option("--vertex", a->vertex, "Vertex index (default: nearest to --near)");
  sub.add_option("--near", a->near, "Pick the vertex nearest to X,Y,Z")->capture_default_str();
  sub.add_option("--csv", a->csv, "Write the per-iteration table as CSV");
  sub.add_option("--weights", a->weights,
                 "Write the final weights around the vertex as a coloured PLY");
  a->flags = add_method_flags(sub);
  a->flags->option("normals")->default_str("max");  // the default --help shows (meshes)
  return {[a, &g] { return run_trace(*a, g); }, [a] { plan_trace(*a); }};
}

Job register_methods(CLI::App& sub, Globals& g) {
  auto mesh = std::make_shared<bool>(false), cloud = std::make_shared<bool>(false);
  sub.add_flag("--mesh", *mesh, "Only methods for triangle meshes");
  sub.add_flag("--cloud", *cloud, "Only methods for point clouds");
  Job job;
  job.check = [] {};  // two flags, nothing to check
  job.run = [mesh, cloud, &g] {
    (void)g;
    if (*mesh || *cloud) {
      std::printf("%s\n", methods_for(*mesh).c_str());
      return static_cast<int>(kOk);
    }
    for (const auto& m : available_methods())
      std::printf("%-18s %-6s %-6s %-11s %s\n", std::string(m.name).c_str(), m.meshes ? "mesh" : "",
                  m.point_clouds ? "cloud" : "", m.derivatives ? "derivatives" : "",
                  std::string(m.summary).c_str());
    return static_cast<int>(kOk);
  };
  return job;
}

}  // namespace curv::app
