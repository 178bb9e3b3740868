// curv compare: the estimators side by side on a real surface without ground truth.
#include "app.h"
#include "method_options.h"

#include "curv/core/error.h"
#include "curv/estimators/estimate.h"
#include "curv/eval/accuracy.h"
#include "curv/eval/compare.h"
#include "curv/io/atomic_file.h"
#include "curv/io/read.h"
#include "curv/io/read_csv.h"
#include "curv/render/camera.h"
#include "curv/render/image.h"
#include "curv/report/report.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>
#include <vector>

namespace curv::app {

namespace {

using report::ReportInput;
using report::ReportOptions;

struct CompareArgs {
  std::string input, methods, csv, reference;
  double threshold = 0.25;
  std::shared_ptr<MethodCli> flags;
  // The report (-o) and the ground truth.
  std::string output, what, view, size = "400x340", truth;
  double clamp = 0.0;
  int clusters = 6, regions = 0;
  bool keep_orientation = false;
};

std::vector<std::string> default_methods(const Surface& s) {
  std::vector<std::string> out;
  for (const auto& m : available_methods())
    if (s.is_mesh() ? m.meshes : m.point_clouds) out.emplace_back(m.name);
  return out;
}

void print_distribution(const char* what, const std::vector<MethodSummary>& ms,
                        Distribution MethodSummary::*field) {
  std::printf("\n%s percentiles\n%-18s", what, "method");
  for (double p : kComparePercentiles)
    std::printf(" %10s", ("p" + std::to_string(static_cast<int>(p))).c_str());
  std::printf("\n");
  for (const auto& m : ms) {
    std::printf("%-18s", m.method.c_str());
    for (double v : (m.*field).percentile) std::printf(" %10.4g", v);
    std::printf("\n");
  }
}

//! Parses --what ("curvature,contours,segments"). \throw UsageError for unknown names.
std::vector<std::string> parse_report_kinds(const std::string& what) {
  const std::vector<std::string>& known = report::report_kinds();
  std::vector<std::string> out;
  for (const std::string& k : split_list(what)) {
    if (std::find(known.begin(), known.end(), k) == known.end())
      throw UsageError("--what: unknown picture kind '" + k +
                       "' (known: curvature, contours, segments)");
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  }
  return out;
}

//! Parses --view AZ,EL[,DIST] into `o` (empty: the renderer's default view).
void parse_report_view(const std::string& view, ReportOptions& o) {
  o.azimuth = render::kDefaultAzimuth;
  o.elevation = render::kDefaultElevation;
  o.distance = 0.0;
  if (view.empty()) return;
  const auto v = parse_numbers(view, "--view");
  if (v.size() < 2 || v.size() > 3) throw UsageError("--view: expected AZ,EL[,DIST]");
  o.azimuth = v[0];
  o.elevation = v[1];
  if (v.size() == 3) {
    if (!(v[2] > 1.0)) throw UsageError("--view: DIST (in bounding-sphere radii) must exceed 1");
    o.distance = v[2];
  }
}

//! The report's options and the methods' flags, checked before any input is read.
ReportOptions plan_compare(const CompareArgs& a, const Globals& g) {
  ReportOptions ro;
  if (!a.output.empty()) {
    ro.dir = a.output;
    ro.kinds = a.what.empty() ? report::report_kinds() : parse_report_kinds(a.what);
    parse_report_view(a.view, ro);
    const Size size = parse_size(a.size, "--size", 64, 4096, "400x340");
    ro.width = size.width;
    ro.height = size.height;
    ro.clamp = a.clamp;
    ro.clusters = a.clusters;
    ro.regions = a.regions;
    ro.threads = threads_of(a.flags->given());
    ro.normals = a.flags->given().text("normals");
    ro.log = [&g](const std::string& line) { info(g, line); };
  } else if (!a.what.empty() || !a.view.empty() || a.clamp > 0.0) {
    throw UsageError("--what, --view and --clamp are options of the report: give -o REPORT_DIR");
  }
  EstimateOptions eo;
  RunOptions run;
  apply_method_flags(a.flags->given(), eo, run);
  if (!a.methods.empty())
    for (const auto& m : split_list(a.methods)) parse_method(m);
  return ro;
}

int run_compare(const CompareArgs& a, const Globals& g) {
  // Report options are checked before any estimate runs.
  const ReportOptions ro = plan_compare(a, g);
  // Load the PNG codec (~0.5 s) while the estimators run.
  std::thread png_preload;
  if (!a.output.empty()) png_preload = std::thread([] { render::preload_png_codec(); });
  struct Joiner {
    std::thread& t;
    ~Joiner() {
      if (t.joinable()) t.join();
    }
  } joiner{png_preload};

  ReadOptions read_options;
  read_options.orient = !a.keep_orientation;
  const Surface surface = read_surface(a.input, read_options);
  std::vector<TruthVertex> truth;
  if (!a.truth.empty()) {
    truth = read_truth_csv(a.truth);
    if (static_cast<int>(truth.size()) != surface.num_vertices())
      throw InputError(a.truth + ": " + std::to_string(truth.size()) + " rows, the surface has " +
                       std::to_string(surface.num_vertices()) + " vertices");
  }
  // Line drawings need the derivatives of the methods that estimate them (k1, k2 do not change).
  const bool want_derivatives =
      !a.output.empty() && surface.is_mesh() &&
      std::find(ro.kinds.begin(), ro.kinds.end(), "contours") != ro.kinds.end();
  const std::vector<std::string> methods =
      a.methods.empty() ? default_methods(surface) : split_list(a.methods);
  int reference = 0;
  const std::string ref_name = !a.reference.empty() ? a.reference : "robust";
  for (size_t i = 0; i < methods.size(); ++i)
    if (methods[i] == ref_name) reference = static_cast<int>(i);
  if (!a.reference.empty() && methods[reference] != a.reference)
    throw UsageError("--reference " + a.reference + " is not among --methods");

  std::vector<CurvatureField> fields;
  std::vector<double> seconds;
  for (const auto& m : methods) {
    EstimateOptions eo;
    RunOptions run;
    apply_method_flags(a.flags->given(), eo, run);
    eo.method = parse_method(m);
    run.derivatives = want_derivatives && method_info(eo.method).derivatives;
    Progress progress(g, "compare " + m);
    run.progress = progress.fn();
    const auto t0 = std::chrono::steady_clock::now();
    fields.push_back(estimate_curvature(surface, eo, run));
    seconds.push_back(seconds_since(t0));
  }
  ComparisonOptions co;
  co.reference = reference;
  co.threshold = a.threshold;
  const Comparison c = compare_fields(methods, fields, seconds, co);

  std::printf("%s: %d vertices; reference %s; differs = |k - k_ref| > %.4g (%.2f x p95 |k_ref|)\n",
              a.input.c_str(), surface.num_vertices(), methods[reference].c_str(),
              c.threshold_value, a.threshold);
  std::printf("\n%-18s %10s %10s %10s %10s %10s %10s\n", "method", "seconds", "us/vertex",
              "estimated", "mean k1", "mean k2", "differs%");
  for (const auto& m : c.methods)
    std::printf("%-18s %10.3f %10.2f %10d %10.4g %10.4g %10.2f\n", m.method.c_str(), m.seconds,
                1e6 * m.seconds / std::max(1, surface.num_vertices()), m.estimated, m.k1.mean,
                m.k2.mean, 100.0 * m.differs_fraction);
  print_distribution("k1", c.methods, &MethodSummary::k1);
  print_distribution("k2", c.methods, &MethodSummary::k2);
  print_distribution("mean curvature", c.methods, &MethodSummary::mean);
  std::printf("\nSpearman rank correlation of mean curvature\n%-18s", "");
  for (const auto& m : methods) std::printf(" %12s", m.c_str());
  std::printf("\n");
  for (size_t i = 0; i < methods.size(); ++i) {
    std::printf("%-18s", methods[i].c_str());
    for (double r : c.rank_correlation[i]) std::printf(" %12.4f", r);
    std::printf("\n");
  }
  std::vector<AccuracyStats> accuracy;
  if (!truth.empty()) {
    std::printf("\nAccuracy against %s (interior vertices)\n%-18s %10s %10s %10s %8s %7s %9s\n",
                a.truth.c_str(), "method", "rms_k1", "rms_k2", "rms_H", "gross%", "failed",
                "n_err");
    for (size_t i = 0; i < methods.size(); ++i) {
      accuracy.push_back(measure_accuracy(fields[i], truth));
      const AccuracyStats& st = accuracy.back();
      std::printf("%-18s %10.4g %10.4g %10.4g %8.2f %7d %9.3f\n", methods[i].c_str(), st.rms_k1,
                  st.rms_k2, st.rms_mean, 100.0 * st.gross_fraction, st.failed,
                  st.normal_error_mean_deg);
    }
  }
  std::fflush(stdout);

  if (!a.csv.empty()) write_file_atomically(a.csv, comparison_csv(c, /*seconds=*/true));
  if (!a.output.empty()) {
    ReportInput ri;
    ri.input = a.input;
    ri.surface = &surface;
    ri.methods = methods;
    ri.fields = &fields;
    ri.comparison = &c;
    ri.reference = reference;
    ri.threshold = a.threshold;
    if (!truth.empty()) {
      ri.truth_path = a.truth;
      ri.truth = &truth;
      ri.accuracy = accuracy;
    }
    if (png_preload.joinable()) png_preload.join();
    report::write_report(ri, ro);
  }
  return kOk;
}
}  // namespace

Job register_compare(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<CompareArgs>();
  sub.footer(
      "Runs each method on the same input and normals; prints per method the time, the\n"
      "percentiles of k1, k2 and mean curvature, the share of vertices that differ from the\n"
      "reference estimate (robust when listed) and the pairwise Spearman rank correlation.\n"
      "With -o REPORT_DIR also a report: curvature maps (H, k1, k2 on one shared colour scale),\n"
      "line drawings (one shared feature size), segmentations (one K and R), error maps with\n"
      "--truth, stats.csv, report.json and index.html (a self-contained page). Same input and\n"
      "options give byte-identical report files.");
  sub.add_option("input", a->input, "Mesh or point cloud")->required();
  sub.add_option("-m,--methods", a->methods, "Methods, comma-separated (default: all that apply)");
  sub.add_option("--reference", a->reference,
                 "Reference method for 'differs' (default: robust if listed, else the first)");
  sub.add_option("--threshold", a->threshold,
                 "Difference threshold as a fraction of the reference's p95 |k|")
      ->capture_default_str()
      ->check(finite_positive());
  a->flags = add_method_flags(sub);
  sub.add_option("--csv", a->csv, "Also write the table as CSV");
  add_keep_orientation(sub, a->keep_orientation);
  sub.add_option(
      "--truth", a->truth,
      "Ground truth CSV (`curv generate --truth`): adds RMS errors (and error maps to the report)");
  const std::string r = "Report (-o)";
  sub.add_option(
         "-o,--output", a->output,
         "Write a report into this directory: contact sheets, stats.csv, report.json, index.html")
      ->group(r);
  sub.add_option("--what", a->what, "Pictures: curvature,contours,segments (default: all)")
      ->group(r);
  sub.add_option("--view", a->view,
                 "Orbit view AZ,EL[,DIST] as `curv render` (default -90,90: from +z)")
      ->group(r);
  sub.add_option("--size", a->size, "Rendered size WxH of each panel")
      ->capture_default_str()
      ->group(r);
  sub.add_option("--clamp", a->clamp,
                 "Curvature colour scale +-C (default: 95th percentile of |H| of the reference)")
      ->check(finite_positive())
      ->group(r);
  sub.add_option("--clusters", a->clusters,
                 "Segmentations: K-means clusters K (the same for every method)")
      ->capture_default_str()
      ->check(finite_positive())
      ->group(r);
  sub.add_option("--regions", a->regions,
                 "Segmentations: merge down to R regions (default: by the merge threshold)")
      ->check(finite_positive())
      ->group(r);
  return {[a, &g] { return run_compare(*a, g); }, [a, &g] { plan_compare(*a, g); }};
}

}  // namespace curv::app
