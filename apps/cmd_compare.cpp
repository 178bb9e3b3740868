// curv compare: the estimators side by side on a real surface without ground truth.
#include "app.h"
#include "method_options.h"

#include "curv/core/error.h"
#include "curv/estimators/estimate.h"
#include "curv/eval/compare.h"
#include "curv/io/atomic_file.h"
#include "curv/io/read.h"
#include "curv/io/write.h"

#include <cstdio>

namespace curv::app {

namespace {
struct CompareArgs {
  std::string input, methods, csv, reference;
  double threshold = 0.25;
  std::shared_ptr<MethodFlags> flags;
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
  for (double p : kComparePercentiles) std::printf(" %10s", ("p" + std::to_string(static_cast<int>(p))).c_str());
  std::printf("\n");
  for (const auto& m : ms) {
    std::printf("%-18s", m.method.c_str());
    for (double v : (m.*field).percentile) std::printf(" %10.4g", v);
    std::printf("\n");
  }
}

int run_compare(const CompareArgs& a, const Globals& g) {
  const Surface surface = read_surface(a.input);
  const std::vector<std::string> methods = a.methods.empty() ? default_methods(surface) : split_list(a.methods);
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
    apply_method_flags(*a.flags, eo);
    eo.method = m;
    Progress progress(g, "compare " + m);
    eo.progress = progress.fn();
    const auto t0 = std::chrono::steady_clock::now();
    fields.push_back(estimate_curvature(surface, eo));
    seconds.push_back(seconds_since(t0));
  }
  ComparisonOptions co;
  co.reference = reference;
  co.threshold = a.threshold;
  const Comparison c = compare_fields(methods, fields, seconds, co);

  std::printf("%s: %d vertices; reference %s; differs = |k - k_ref| > %.4g (%.2f x p95 |k_ref|)\n",
              a.input.c_str(), surface.num_vertices(), methods[reference].c_str(), c.threshold_value,
              a.threshold);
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

  if (!a.csv.empty()) {
    std::string s = "method,seconds,estimated,differs_fraction";
    for (const char* q : {"k1", "k2", "mean"}) {
      for (double p : kComparePercentiles) s += std::string(",") + q + "_p" + std::to_string(static_cast<int>(p));
      s += std::string(",") + q + "_mean";
    }
    for (const auto& m : methods) s += ",spearman_" + m;
    s += "\n";
    for (size_t i = 0; i < c.methods.size(); ++i) {
      const auto& m = c.methods[i];
      s += m.method + ",";
      append_number(s, m.seconds);
      s += "," + std::to_string(m.estimated) + ",";
      append_number(s, m.differs_fraction);
      for (const Distribution* d : {&m.k1, &m.k2, &m.mean}) {
        for (double v : d->percentile) {
          s += ',';
          append_number(s, v);
        }
        s += ',';
        append_number(s, d->mean);
      }
      for (double r : c.rank_correlation[i]) {
        s += ',';
        append_number(s, r);
      }
      s += "\n";
    }
    write_file_atomically(a.csv, s);
  }
  return kOk;
}
}  // namespace

Runner register_compare(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<CompareArgs>();
  sub.footer("Runs each method on the same input and normals; prints per method the time, the\n"
             "percentiles of k1, k2 and mean curvature, the share of vertices that differ from the\n"
             "reference estimate (robust when listed) and the pairwise Spearman rank correlation.");
  sub.add_option("input", a->input, "Mesh or point cloud")->required();
  sub.add_option("-m,--methods", a->methods, "Methods, comma-separated (default: all that apply)");
  sub.add_option("--reference", a->reference, "Reference method for 'differs' (default: robust if listed, else the first)");
  sub.add_option("--threshold", a->threshold, "Difference threshold as a fraction of the reference's p95 |k|")
      ->capture_default_str()->check(CLI::PositiveNumber);
  a->flags = add_method_flags(sub);
  sub.add_option("--csv", a->csv, "Also write the table as CSV");
  return [a, &g] { return run_compare(*a, g); };
}

}  // namespace curv::app
