// The robust estimator on irregular tessellations, per vertex against analytic truth: no wild
// vertex on meshes with slivers and near-duplicate vertices, gross errors rare, the region grown
// where near-duplicates leave too few points, statuses that mean the fit is determined, and the
// standard errors of k1, k2 (finite, scale-covariant, larger under more noise).
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/estimators/robust.h"
#include "curv/eval/accuracy.h"
#include "curv/io/read_csv.h"
#include "curv/io/write.h"
#include "curv/normals/normals.h"
#include "curv/surfaces/ground_truth.h"
#include "field_checks.h"
#include "surfaces/surface_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace curv {
namespace {

using test::make;

// Issue targets (docs/results.md): on irregular meshes with 2% noise the larger RMS error of k1
// and k2 at most this, gross errors (|k - k*| > 0.5 max|k*|) on at most this share of the
// interior vertices, and no vertex off by more than this many max|k*|.
constexpr double kIrregularRms = 0.03;
constexpr double kGrossShare = 0.001;
constexpr double kWildFactor = 10.0;
// The grown region: at least this many points where the defaults ask for 12.
constexpr int kMinGrownPoints = 12;

CurvatureField estimate(const Surface& m, const std::string& method = "robust",
                        bool adaptive = false) {
  EstimateOptions o;
  o.method = parse_method(method);
  if (adaptive) o.robust.adapt_refinement_region();
  return estimate_curvature(m, o);
}

double largest_truth(const std::vector<TruthVertex>& truth) {
  double k = 0.0;
  for (const auto& t : truth)
    if (t.interior) k = std::max({k, std::abs(t.k1), std::abs(t.k2)});
  return k;
}

// Per vertex: every interior vertex with an estimate within kWildFactor max|k*| of the truth, and
// at most kGrossShare of them (with the failed ones) gross; returns max(RMS k1, RMS k2).
double check_per_vertex(const CurvatureField& f, const std::vector<TruthVertex>& truth,
                        const std::string& what) {
  const double kmax = largest_truth(truth);
  int interior = 0, gross = 0;
  for (int i = 0; i < f.size(); ++i) {
    if (!truth[i].interior) continue;
    ++interior;
    const VertexCurvature& v = f.vertices[i];
    if (!status_has_estimate(v.status)) {
      ++gross;
      continue;
    }
    const double err = std::max(std::abs(v.k1 - truth[i].k1), std::abs(v.k2 - truth[i].k2));
    EXPECT_LE(err, kWildFactor * kmax)
        << what << ": vertex " << i << " k = (" << v.k1 << ", " << v.k2 << "), truth ("
        << truth[i].k1 << ", " << truth[i].k2 << "), status " << status_name(v.status);
    gross += err > 0.5 * kmax;
  }
  EXPECT_LE(gross, kGrossShare * interior) << what << ": " << gross << " gross of " << interior;
  const AccuracyStats st = measure_accuracy(f, truth);
  return std::max(st.rms_k1, st.rms_k2);
}

TEST(RobustIrregular, SliversAndNearDuplicatesLeaveNoWildVertex) {
  // No wild vertex, gross errors rare and the RMS target met, with the defaults (RMS 0.0148
  // torus, 0.0177 helicoid) and with the data-chosen re-estimation radius (0.011, 0.017).
  for (AnalyticSurface s : {AnalyticSurface::torus, AnalyticSurface::helicoid}) {
    const auto g = make(s, Tessellation::slivers, 32000, 0.02);
    const std::string what = std::string(name_of(s)) + " slivers 32K";
    EXPECT_LE(check_per_vertex(estimate(g.mesh), g.truth, what), kIrregularRms) << what;
    EXPECT_LE(check_per_vertex(estimate(g.mesh, "robust", true), g.truth, what + " auto"),
              kIrregularRms)
        << what;
  }
}

// On the irregular torus and helicoid with 2% noise, 8K and 32K vertices: the targets met per
// vertex, and the error falling from 8K to 32K.
void expect_targets_and_convergence(bool adaptive) {
  for (AnalyticSurface s : {AnalyticSurface::torus, AnalyticSurface::helicoid}) {
    double previous = 0.0;
    for (int n : {8000, 32000}) {
      const auto g = make(s, Tessellation::irregular, n, 0.02);
      const std::string what =
          std::string(name_of(s)) + " irregular " + std::to_string(n) + (adaptive ? " auto" : "");
      const double rms = check_per_vertex(estimate(g.mesh, "robust", adaptive), g.truth, what);
      EXPECT_LE(rms, kIrregularRms) << what;
      if (previous > 0.0) {
        EXPECT_LT(rms, previous) << what;
      }
      previous = rms;
    }
  }
}

void expect_independent_of_the_thread_count(int n, bool adaptive) {
  const auto g = make(AnalyticSurface::helicoid, Tessellation::slivers, n, 0.02);
  EstimateOptions o;
  if (adaptive) o.robust.adapt_refinement_region();
  RunOptions run;
  run.threads = 1;
  const CurvatureField a = estimate_curvature(g.mesh, o, run);
  run.threads = 2;
  const CurvatureField b = estimate_curvature(g.mesh, o, run);
  test::expect_identical_fields(a, b);
  EXPECT_EQ(a.standard_error, b.standard_error);
}

TEST(RobustIrregular, IrregularTorusAndHelicoidMeetTheTargetsAndConverge) {
  // With the defaults (the wide normal step: torus 0.0141 -> 0.0128, helicoid 0.0277 -> 0.0161;
  // without it the helicoid's stayed at 0.030 from 8K to 32K and rose to 0.048 at 128K).
  expect_targets_and_convergence(false);
}

TEST(RobustIrregular, DefaultsIndependentOfTheThreadCount) {
  // The defaults' wide normal step included (its subsample hashes the point indices).
  expect_independent_of_the_thread_count(8000, false);
}

TEST(RobustIrregular, AdaptiveRefinementConvergesUnderRefinement) {
  // With the data-chosen re-estimation radius (torus 0.0138 -> 0.0094, helicoid 0.0284 ->
  // 0.0151).
  expect_targets_and_convergence(true);
}

TEST(RobustIrregular, AdaptiveRefinementIndependentOfTheThreadCount) {
  expect_independent_of_the_thread_count(4000, true);
}

TEST(RobustIrregular, EdgeSamplingNoWorseThanRusinkiewicz) {
  for (Tessellation t : {Tessellation::irregular, Tessellation::slivers})
    for (AnalyticSurface s : {AnalyticSurface::torus, AnalyticSurface::helicoid}) {
      const auto g = make(s, t, 8000, 0.02);
      const std::string what = std::string(name_of(s)) + " " + std::string(name_of(t));
      const AccuracyStats edge = measure_accuracy(estimate(g.mesh, "robust-edge"), g.truth);
      const AccuracyStats rus = measure_accuracy(estimate(g.mesh, "rusinkiewicz"), g.truth);
      EXPECT_LT(std::max(edge.rms_k1, edge.rms_k2), std::max(rus.rms_k1, rus.rms_k2)) << what;
      EXPECT_LE(edge.gross_fraction, rus.gross_fraction) << what;
    }
}

TEST(RobustIrregular, NearDuplicateClusterGetsAGrownRegion) {
  // The inserted vertices of the slivers tessellation come last; each lies 1-5% of the median
  // edge from another vertex, so its 6-NN spacing and the paper's region are small.
  const auto g = make(AnalyticSurface::torus, Tessellation::slivers, 8000, 0.0);
  const MeshTopology topo(g.mesh);
  NormalOptions no;
  no.method = NormalMethod::area;
  const auto normals = vertex_normals(g.mesh, &topo, no);
  int grown = 0, checked = 0;
  for (int c = g.mesh.num_vertices() - 40; c < g.mesh.num_vertices(); ++c) {
    RobustOptions growing;
    growing.refine_normals = 0;  // the fits on the area normals
    RobustOptions fixed = growing;
    fixed.min_region_points = 0;
    const IrlsTrace small = robust_trace_vertex(g.mesh, &topo, normals, c, fixed);
    const IrlsTrace t = robust_trace_vertex(g.mesh, &topo, normals, c, growing);
    ++checked;
    EXPECT_GE(t.points.size(), static_cast<size_t>(kMinGrownPoints)) << "vertex " << c;
    EXPECT_GE(t.radius, small.radius) << "vertex " << c;
    EXPECT_LE(t.radius, RobustOptions{}.max_region_growth * small.radius * (1 + 1e-12));
    if (small.points.size() < static_cast<size_t>(kMinGrownPoints)) {
      ++grown;
      EXPECT_GT(t.radius, small.radius) << "vertex " << c;
    }
  }
  EXPECT_GT(grown, 0) << "no near-duplicate among the " << checked << " had a small region";
}

TEST(RobustStatus, AFitOfTooFewPointsIsNotOk) {
  // A separate strip of three triangles (5 points) beside a sphere: the paper's settings fit its
  // vertices from 4-5 points and call them ok; the defaults need 6 fitted points.
  auto g = make(AnalyticSurface::sphere, Tessellation::irregular, 2000, 0.0);
  Surface& m = g.mesh;
  const int base = m.num_vertices();
  for (Vec3 p : {Vec3(5, 0, 0), Vec3(5.1, 0, 0), Vec3(5, 0.1, 0), Vec3(5.1, 0.1, 0.01),
                 Vec3(5.2, 0.05, 0.0)})
    m.positions.push_back(p);
  m.faces.push_back({base, base + 1, base + 2});
  m.faces.push_back({base + 1, base + 3, base + 2});
  m.faces.push_back({base + 1, base + 4, base + 3});
  set_identity_face_source(m);
  EstimateOptions o;
  const CurvatureField f = estimate_curvature(m, o);
  for (int c = base; c < base + 5; ++c)
    EXPECT_EQ(f.vertices[c].status, VertexStatus::too_few_samples) << "vertex " << c;
  // The sphere's vertices are determined: none too_few_samples or ill_conditioned. (On this clean
  // sphere the wide normal step leaves normals so exact that one vertex of 2000 creeps past the
  // 50-iteration cap, not_converged; it converges by 200 to the same k within 1e-5.)
  for (int c = 0; c < base; ++c) {
    ASSERT_NE(f.vertices[c].status, VertexStatus::too_few_samples) << c;
    ASSERT_NE(f.vertices[c].status, VertexStatus::ill_conditioned) << c;
    ASSERT_TRUE(status_has_estimate(f.vertices[c].status)) << c;
  }
  EstimateOptions paper;
  paper.robust = RobustOptions::paper();
  const CurvatureField fp = estimate_curvature(m, paper);
  int ok = 0;
  for (int c = base; c < base + 5; ++c) ok += fp.vertices[c].status == VertexStatus::ok;
  EXPECT_GT(ok, 0) << "the paper's settings should still fit the strip";
}

TEST(RobustStandardErrors, FiniteScaleCovariantAndGrowingWithNoise) {
  auto median_se = [](const CurvatureField& f) {
    std::vector<double> se;
    for (int i = 0; i < f.size(); ++i)
      if (status_has_estimate(f.vertices[i].status))
        se.push_back(std::max(f.standard_error[i][0], f.standard_error[i][1]));
    std::nth_element(se.begin(), se.begin() + se.size() / 2, se.end());
    return se[se.size() / 2];
  };
  // The standard error holds the noise and the linear model's misfit to the curvature's change
  // over the region: on this coarse torus the misfit dominates up to 20% noise (se x spacing
  // ~0.0011 at 0, 0.0012 at 0.2), and 10x the noise of 5% doubles it.
  const auto low = make(AnalyticSurface::torus, Tessellation::regular, 4000, 0.05);
  const auto high = make(AnalyticSurface::torus, Tessellation::regular, 4000, 0.5);
  const CurvatureField fl = estimate(low.mesh), fh = estimate(high.mesh);
  ASSERT_EQ(fl.standard_error.size(), static_cast<size_t>(fl.size()));
  for (int i = 0; i < fl.size(); ++i) {
    const auto& se = fl.standard_error[i];
    if (status_has_estimate(fl.vertices[i].status)) {
      EXPECT_TRUE(std::isfinite(se[0]) && se[0] > 0.0 && std::isfinite(se[1]) && se[1] > 0.0) << i;
    } else {
      EXPECT_EQ(se[0], 0.0) << i;
    }
  }
  EXPECT_GT(median_se(fh), 1.5 * median_se(fl));

  // Scaling the mesh by s divides curvatures and their standard errors by s.
  constexpr double kScale = 1e3;
  Surface big = low.mesh;
  for (auto& p : big.positions) p *= kScale;
  const CurvatureField fb = estimate(big);
  for (int i = 0; i < fl.size(); ++i) {
    if (!status_has_estimate(fl.vertices[i].status)) continue;
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(fb.standard_error[i][k] * kScale, fl.standard_error[i][k],
                  1e-6 * fl.standard_error[i][k] + 1e-12)
          << "vertex " << i;
  }
  // Baselines estimate none.
  EXPECT_TRUE(estimate(low.mesh, "rusinkiewicz").standard_error.empty());
}

TEST(RobustStandardErrors, CsvRoundTrip) {
  const auto g = make(AnalyticSurface::torus, Tessellation::irregular, 2000, 0.02);
  EstimateOptions o;
  RunOptions run;
  run.derivatives = true;
  const CurvatureField f = estimate_curvature(g.mesh, o, run);
  const auto path = std::filesystem::temp_directory_path() / "curv_se_roundtrip.csv";
  write_curvature_csv(path.string(), f);
  const CurvatureField r = read_curvature_csv(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(r.standard_error.size(), f.standard_error.size());
  EXPECT_TRUE(r.has_derivatives);
  for (int i = 0; i < f.size(); ++i) {
    if (!status_has_estimate(f.vertices[i].status)) continue;
    for (int k = 0; k < 2; ++k)
      EXPECT_EQ(r.standard_error[i][k], f.standard_error[i][k]) << i;  // shortest float text
  }
}

}  // namespace
}  // namespace curv
