// curv estimate: curvature of a mesh or point cloud, written as PLY (MeshLab-ready) and/or CSV.
#include "app.h"
#include "method_options.h"
#include "process_memory.h"

#include "curv/core/error.h"
#include "curv/estimators/estimate.h"
#include "curv/io/read.h"
#include "curv/io/write.h"

#include <sstream>

namespace curv::app {

namespace {
struct EstimateArgs {
  std::string input, output, csv, method = std::string(name_of(EstimateOptions{}.method)),
                                  diagnostics, refined_normals;
  bool derivatives = false, ascii = false, single_precision = false, keep_orientation = false;
  int precision = 0;                              // --csv digits; 0: round-trip
  const CLI::Option* precision_option = nullptr;  // to tell a given --precision from the default
  std::shared_ptr<MethodCli> flags;
};

std::string method_list() {
  std::string s;
  for (const auto& m : available_methods())
    s += "  " + std::string(m.name) + ": " + std::string(m.summary) + "\n";
  return s;
}

// --refine-normals: at least one re-estimation pass, so the written normals are the re-estimated
// ones. Where the method would run none (a baseline without --normals robust[:N], or N = 0), every
// method's input normals get the passes the flags other than --normals configure, at least one.
void ensure_refined_normals(const MethodFlags& flags, EstimateOptions& opt) {
  const bool robust = opt.method == Method::robust || opt.method == Method::robust_edge;
  if ((robust || opt.robust_input_normals) && opt.robust.refine_normals > 0) return;
  MethodFlags without_normals = flags;
  without_normals.give("normals", std::string("auto"));
  EstimateOptions configured;
  RunOptions unused;
  apply_method_flags(without_normals, configured, unused);
  opt.robust.refine_normals = std::max(1, configured.robust.refine_normals);
  opt.robust_input_normals = true;
}

//! What the flags give before any input is read: every check that needs no surface.
struct EstimatePlan {
  EstimateOptions options;
  RunOptions run;  // without the progress
};

EstimatePlan plan_estimate(const EstimateArgs& a) {
  if (a.output.empty() && a.csv.empty() && a.refined_normals.empty())
    throw UsageError(
        "nothing to write: give -o OUT.ply, --csv OUT.csv or --refine-normals OUT.ply");
  check_distinct_outputs({{"-o", a.output},
                          {"--csv", a.csv},
                          {"--diagnostics", a.diagnostics},
                          {"--refine-normals", a.refined_normals}});
  if (a.precision_option->count() > 0) {
    if (a.csv.empty())
      throw UsageError("--precision is the precision of --csv: give --csv OUT.csv");
    if (a.precision < 1 || a.precision > 17)
      throw UsageError("--precision " + std::to_string(a.precision) +
                       ": significant digits must be 1..17 (without it: the shortest text that "
                       "reads back as the same double)");
  }
  if (a.single_precision && a.output.empty() && a.refined_normals.empty())
    throw UsageError("--float is for the PLY outputs: give -o OUT.ply or --refine-normals OUT.ply");
  if (!a.diagnostics.empty() && a.method != "robust" && a.method != "robust-edge")
    throw UsageError("--diagnostics is recorded by the robust methods only");
  const MethodFlags flags = a.flags->given();
  EstimatePlan p;
  apply_method_flags(flags, p.options, p.run);
  p.options.method = parse_method(a.method);
  p.run.derivatives = a.derivatives;
  p.options.robust.diagnostics = !a.diagnostics.empty();
  if (!a.refined_normals.empty()) ensure_refined_normals(flags, p.options);
  return p;
}

int run_estimate(const EstimateArgs& a, const Globals& g) {
  const EstimatePlan plan = plan_estimate(a);
  const auto t0 = std::chrono::steady_clock::now();
  ReadReport report;
  ReadOptions read_options;
  read_options.keep_topology = true;  // built once, for the report and the estimate
  read_options.orient = !a.keep_orientation;
  read_options.threads = plan.run.threads;
  const Surface surface = read_surface(a.input, read_options, &report);
  const double t_read = seconds_since(t0);
  {
    std::ostringstream s;
    s << a.input << ": " << (surface.is_mesh() ? "mesh" : "point cloud") << ", "
      << surface.num_vertices() << " vertices";
    if (surface.is_mesh()) s << ", " << surface.num_faces() << " triangles";
    s << " (" << report.format << ", read in " << t_read << " s)";
    info(g, s.str());
    if (report.inconsistent_edges)
      info(g, "  note: inconsistent face orientation (" +
                  std::to_string(report.inconsistent_edges) +
                  " edges traversed the same way by both faces): " +
                  (report.flipped_faces ? std::to_string(report.flipped_faces) + " faces reoriented"
                                        : std::string("kept as read (--keep-orientation)")));
    if (report.inconsistent_normals)
      info(g, "  note: " + std::to_string(report.inconsistent_normals) +
                  " given normals point against their neighbours': " +
                  (report.flipped_normals ? std::string("reversed")
                                          : std::string("kept as read (--keep-orientation)")));
    if (report.unreferenced_vertices)
      info(g, "  note: " + std::to_string(report.unreferenced_vertices) +
                  " unreferenced vertices (status 'unreferenced')");
    if (report.nonmanifold_edges || report.nonmanifold_vertices)
      info(g, "  note: non-manifold input: " + std::to_string(report.nonmanifold_edges) +
                  " edges, " + std::to_string(report.nonmanifold_vertices) +
                  " vertices (kept as they are)");
    if (report.degenerate_faces)
      info(g, "  note: " + std::to_string(report.degenerate_faces) +
                  " degenerate faces (skipped by estimators)");
  }
  const EstimateOptions& opt = plan.options;
  RunOptions run = plan.run;
  Progress progress(g, "estimate " + a.method);
  run.progress = progress.fn();
  const auto t1 = std::chrono::steady_clock::now();
  const CurvatureField field = estimate_curvature(surface, opt, run, report.topology.get());
  const double t_est = seconds_since(t1);
  report.topology.reset();
  process_memory::release_free_memory();  // the outputs' page cache reuses the freed heap

  if (!a.output.empty())
    write_curvature_ply(a.output, surface, field, {a.ascii, a.derivatives, a.single_precision});
  if (!a.csv.empty()) write_curvature_csv(a.csv, field, {a.precision});
  if (!a.diagnostics.empty()) write_diagnostics_csv(a.diagnostics, field);
  if (!a.refined_normals.empty()) {
    std::vector<Vec3> normals(field.vertices.size());
    for (size_t i = 0; i < normals.size(); ++i) normals[i] = field.vertices[i].normal;
    write_normals_ply(a.refined_normals, surface, normals, a.ascii, a.single_precision);
  }

  std::ostringstream s;
  s << a.method << ": " << t_est << " s (" << 1e6 * t_est / std::max(1, surface.num_vertices())
    << " us/vertex); status:";
  const auto counts = field.status_counts();
  for (int k = 0; k < kVertexStatusCount; ++k)
    if (counts[k]) s << " " << status_name(static_cast<VertexStatus>(k)) << "=" << counts[k];
  info(g, s.str());
  return kOk;
}
}  // namespace

Job register_estimate(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<EstimateArgs>();
  sub.footer(
      "Methods:\n" + method_list() +
      "PLY vertex properties: x y z nx ny nz k1 k2 d1x d1y d1z d2x d2y d2z [a b c d] quality red "
      "green blue\n"
      "PLY types: x y z float where the input's coordinates are floats (nothing lost), else "
      "double; the rest double; all float with --float\n"
      "CSV columns: k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,nx,ny,nz[,a,b,c,d],status (input vertex order)\n"
      "Conventions: k1 >= k2 signed, outward normals (sphere: +1/R), (d1, d2, n) right-handed.\n"
      "Diagnostics CSV: iterations,sigma,mean_weight,samples,status");
  sub.add_option("input", a->input, "Mesh (OFF, OBJ, PLY, STL) or point cloud (PLY, XYZ)")
      ->required();
  sub.add_option("-o,--output", a->output, "Output PLY with curvature per vertex");
  sub.add_option("--csv", a->csv, "Output CSV with curvature per vertex");
  sub.add_option("-m,--method", a->method, "Estimator (see below)")->capture_default_str();
  sub.add_flag("--derivatives", a->derivatives,
               "Also estimate the curvature derivative tensor (a, b, c, d)");
  sub.add_option("--diagnostics", a->diagnostics,
                 "robust: write per-vertex IRLS iterations, final sigma, mean final weight and "
                 "sample count to this CSV");
  sub.add_option("--refine-normals", a->refined_normals,
                 "Write the robustly re-estimated normals (paper section 3) to this PLY; with a "
                 "baseline method they are also its input normals");
  sub.add_flag("--ascii", a->ascii, "Write ascii PLY instead of binary");
  sub.add_flag("--float", a->single_precision,
               "Write every PLY vertex property as float (about half the size; what trimesh2 and "
               "rtsc read)");
  a->precision_option = sub.add_option("--precision", a->precision,
                                       "Significant digits of the --csv numbers, 1..17 (default: "
                                       "the shortest text that reads back as the same double)");
  add_keep_orientation(sub, a->keep_orientation);
  a->flags = add_method_flags(sub);
  return {[a, &g] { return run_estimate(*a, g); }, [a] { plan_estimate(*a); }};
}

}  // namespace curv::app
