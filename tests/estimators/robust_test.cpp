// Robust statistical curvature (Kalogerakis et al. 2007) against analytic truth: per-vertex
// accuracy on clean surfaces, the torus convention, noise (versus Rusinkiewicz), structured
// outliers at a crease (Fig. 7), the IRLS of one vertex (Fig. 8), normal re-estimation (Fig. 9),
// point clouds, derivatives, determinism, rotation and scale covariance, statuses.
#include "curv/estimators/robust.h"
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/estimators/rusinkiewicz.h"
#include "curv/eval/accuracy.h"
#include "curv/normals/normals.h"
#include "curv/surfaces/ground_truth.h"
#include "field_checks.h"
#include "surfaces/surface_test_util.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace curv {
namespace {

using test::make;
using test::max_normals;

// Per-vertex tolerances on clean meshes, relative to the largest principal curvature.
constexpr double kCleanSpherePerVertex = 0.01;    // 1% anywhere on a ~4K sphere
constexpr double kCleanCylinderPerVertex = 0.01;  // 1% on interior vertices of a cylinder
constexpr double kCleanTorusRms = 2e-3;           // issue target on the clean regular torus
constexpr double kCleanTorusPerVertex = 0.01;
// Noise: the robust estimate must beat Rusinkiewicz (same Max normals) by at least this factor.
constexpr double kNoiseGainOverRusinkiewicz = 5.0;
// Fig. 8: within 10% of (1.0, 0.2) (relative norm of the error vector), in at most 20 iterations.
constexpr double kFig8Relative = 0.10;
constexpr int kFig8Iterations = 20;
// Fig. 9: re-estimated normals at least halve the mean angular error of Max (1999) normals.
constexpr double kFig9Reduction = 0.5;
// Derivative tensor: relative RMS error on a clean regular torus / irregular ellipsoid of ~10K
// vertices (random Delaunay meshes are rough: Rusinkiewicz's error there exceeds 100%).
constexpr double kDerivativeTorus = 0.05;
constexpr double kDerivativeEllipsoid = 0.30;
// Point clouds: RMS on a regular torus cloud with 5% noise and PCA normals.
constexpr double kTorusCloudRms = 0.03;
constexpr double kTorusCloudPaperRms = 0.06;

CurvatureField robust(const Surface& m, const RobustOptions& o = {}) {
  const MeshTopology topo(m);
  return robust_curvature(m, &topo, max_normals(m, topo), o);
}

double rms_max(const AccuracyStats& st) { return std::max(st.rms_k1, st.rms_k2); }

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 /
         std::numbers::pi;
}

TEST(Robust, CleanSpherePerVertex) {
  const auto g = make(AnalyticSurface::sphere, Tessellation::irregular, 4000);
  const auto f = robust(g.mesh);
  for (int i = 0; i < f.size(); ++i) {
    const auto& v = f.vertices[i];
    ASSERT_TRUE(status_has_estimate(v.status)) << i;
    EXPECT_NEAR(v.k1, 1.0, kCleanSpherePerVertex) << i;
    EXPECT_NEAR(v.k2, 1.0, kCleanSpherePerVertex) << i;
  }
}

TEST(Robust, CleanCylinderPerVertexAndDirections) {
  const auto g = make(AnalyticSurface::cylinder, Tessellation::regular, 4000);
  const auto f = robust(g.mesh);
  int checked = 0;
  for (int i = 0; i < f.size(); ++i) {
    if (!g.truth[i].interior) continue;
    const auto& v = f.vertices[i];
    ASSERT_TRUE(status_has_estimate(v.status)) << i;
    EXPECT_NEAR(v.k1, 1.0, kCleanCylinderPerVertex) << i;
    EXPECT_NEAR(v.k2, 0.0, kCleanCylinderPerVertex) << i;
    EXPECT_LT(std::abs(v.d1.z()), 0.05) << "d1 runs around the circle, vertex " << i;
    ++checked;
  }
  EXPECT_GT(checked, 2000);
}

TEST(Robust, CleanTorusRmsPerVertexAndConvention) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto f = robust(g.mesh);
  const auto st = measure_accuracy(f, g.truth);
  EXPECT_EQ(st.failed, 0);
  EXPECT_LE(rms_max(st), kCleanTorusRms);
  EXPECT_LE(std::max(st.max_abs_k1, st.max_abs_k2), kCleanTorusPerVertex);
  int outer = 0, inner = 0;
  for (int i = 0; i < f.size(); ++i) {
    const auto& v = f.vertices[i];
    EXPECT_GE(v.k1, v.k2);
    EXPECT_NEAR(v.d1.cross(v.d2).dot(v.normal), 1.0, 1e-9);
    EXPECT_GT(v.normal.dot(g.truth[i].normal), 0.99);
    const Vec3& p = g.mesh.positions[i];
    const double rho = std::hypot(p.x(), p.y());
    if (std::abs(p.z()) < 0.05 && rho > 4.9) {  // outer equator: (1.0, 0.2), d1 along the tube
      ++outer;
      EXPECT_NEAR(v.k1, 1.0, kCleanTorusPerVertex);
      EXPECT_NEAR(v.k2, 0.2, kCleanTorusPerVertex);
      EXPECT_LT(std::abs(v.d1.dot(Vec3(-p.y(), p.x(), 0).normalized())), 0.05);
    }
    if (std::abs(p.z()) < 0.05 && rho < 3.1) {  // inner equator: (1.0, -1/3), signed
      ++inner;
      EXPECT_NEAR(v.k1, 1.0, kCleanTorusPerVertex);
      EXPECT_NEAR(v.k2, -1.0 / 3.0, kCleanTorusPerVertex);
    }
  }
  EXPECT_GT(outer, 10);
  EXPECT_GT(inner, 10);
}

TEST(Robust, NoisyTorusBeatsRusinkiewiczByAClearFactor) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 5000, 0.1);
  const MeshTopology topo(g.mesh);
  const auto normals = max_normals(g.mesh, topo);
  const auto rus = measure_accuracy(rusinkiewicz_curvature(g.mesh, topo, normals), g.truth);
  const auto rob = measure_accuracy(robust_curvature(g.mesh, &topo, normals, {}), g.truth);
  RobustOptions edge;
  edge.sampling = RobustSampling::edges;
  const auto red = measure_accuracy(robust_curvature(g.mesh, &topo, normals, edge), g.truth);
  EXPECT_EQ(rob.failed, 0);
  EXPECT_EQ(rob.gross_fraction, 0.0);
  EXPECT_LE(rms_max(rob), rms_max(rus) / kNoiseGainOverRusinkiewicz)
      << "robust " << rms_max(rob) << " rusinkiewicz " << rms_max(rus);
  // The paper's exact settings still beat Rusinkiewicz clearly (its Fig. 10a).
  const auto paper =
      measure_accuracy(robust_curvature(g.mesh, &topo, normals, RobustOptions::paper()), g.truth);
  EXPECT_LE(rms_max(paper), rms_max(rus) / 3.0);
  // Edge sampling is never worse than Rusinkiewicz.
  EXPECT_LE(rms_max(red), rms_max(rus));
}

TEST(Robust, StructuredOutliersAcrossTheCreaseLoseTheirWeight) {
  // Paper Fig. 7: at a cylinder vertex near the crease, the samples whose points lie on the crease
  // (Max normals blending cylinder and cone) or beyond it end with low weights, the same-side
  // ones keep theirs. The vertex is two rows from the crease: its operating region reaches across
  // the crease, its one-ring does not (see the limitation in robust.h).
  const auto g = make(AnalyticSurface::cylinder_cone, Tessellation::regular, 6000);
  const MeshTopology topo(g.mesh);
  const auto normals = max_normals(g.mesh, topo);
  const double h = median_edge_length(g.mesh);
  int centre = -1;
  double best = 1e9;
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    const double z = g.mesh.positions[i].z();
    if (z < -1.5 * h && std::abs(z + 2.0 * h) < best) {
      best = std::abs(z + 2.0 * h);
      centre = i;
    }
  }
  ASSERT_GE(centre, 0);
  for (RobustOptions o : {RobustOptions::paper(), RobustOptions{}}) {
    o.refine_normals = 0;  // the fit on the given normals
    const auto t = robust_trace_vertex(g.mesh, &topo, normals, centre, o);
    ASSERT_TRUE(status_has_estimate(t.status));
    ASSERT_EQ(t.point_mean_robust_weight.size(), t.points.size());
    double across_w = 0, same_w = 0;
    int across = 0, same = 0;
    for (size_t p = 1; p < t.points.size(); ++p) {
      if (g.mesh.positions[t.points[p]].z() > -0.25 * h) {
        across_w += t.point_mean_robust_weight[p];
        ++across;
      } else {
        same_w += t.point_mean_robust_weight[p];
        ++same;
      }
    }
    ASSERT_GE(across, 3) << "the operating region must reach across the crease";
    ASSERT_GT(same, 3);
    across_w /= across;
    same_w /= same;
    EXPECT_LT(across_w, 0.3 * same_w)
        << "final mean weights: across " << across_w << " same side " << same_w;
    // And the estimate is the cylinder's (k1, k2) = (1, 0).
    EXPECT_NEAR(t.result.k1, 1.0, 0.01);
    EXPECT_NEAR(t.result.k2, 0.0, 0.01);
  }
}

TEST(Robust, Fig8OuterEquatorVertexUnderTwentyPercentNoise) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000, 0.2);
  const MeshTopology topo(g.mesh);
  int centre = 0;
  for (int i = 0; i < g.mesh.num_vertices(); ++i)
    if (g.truth[i].normal.x() > g.truth[centre].normal.x()) centre = i;  // nearest (5, 0, 0)
  ASSERT_NEAR(g.truth[centre].k2, 0.2, 1e-3);
  // The default pipeline: normals re-estimated (refine_normals passes), then the traced fit.
  const RobustOptions o;
  const auto t = robust_trace_vertex(g.mesh, &topo, max_normals(g.mesh, topo), centre, o);
  ASSERT_TRUE(status_has_estimate(t.status));
  EXPECT_LE(t.iterations, kFig8Iterations);
  ASSERT_GE(t.cost.size(), 2u);
  ASSERT_EQ(t.cost.size(), t.k.size());
  EXPECT_LT(t.cost.back(), t.cost.front());
  const double err = std::hypot(t.result.k1 - 1.0, t.result.k2 - 0.2) / std::hypot(1.0, 0.2);
  EXPECT_LE(err, kFig8Relative) << "k = (" << t.result.k1 << ", " << t.result.k2 << ")";
  EXPECT_NEAR(t.k.back().first, t.result.k1, 1e-12);
  EXPECT_NEAR(t.k.back().second, t.result.k2, 1e-12);
  // Beyond the one vertex of the figure: most outer-equator vertices meet the same bound.
  int near = 0, total = 0;
  const auto field = robust_curvature(g.mesh, &topo, max_normals(g.mesh, topo), o);
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    if (g.truth[i].k2 < 0.199) continue;  // the outer equator ring: k2 = 0.2 at its maximum
    ++total;
    const auto& v = field.vertices[i];
    if (std::hypot(v.k1 - 1.0, v.k2 - 0.2) <= kFig8Relative * std::hypot(1.0, 0.2)) ++near;
  }
  ASSERT_GT(total, 10);
  EXPECT_GE(near, 0.8 * total) << near << " of " << total;
}

TEST(Robust, TraceRunsTheRefinementPassesFirst) {
  // refine_normals passes of robust_normals(), then the fit, as robust_curvature's final one.
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500, 0.1);
  const MeshTopology topo(g.mesh);
  const auto input = max_normals(g.mesh, topo);
  RobustOptions o;
  o.refine_normals = 1;
  RobustOptions given = o;
  given.refine_normals = 0;
  const auto refined = robust_normals(g.mesh, &topo, input, o);
  for (int c : {0, 777, 1500}) {
    const IrlsTrace a = robust_trace_vertex(g.mesh, &topo, input, c, o);
    const IrlsTrace b = robust_trace_vertex(g.mesh, &topo, refined, c, given);
    EXPECT_EQ(a.cost, b.cost) << c;
    EXPECT_EQ(a.k, b.k) << c;
    EXPECT_EQ(a.result.normal, b.result.normal) << c;
    EXPECT_EQ(a.final_weight, b.final_weight) << c;
  }
}

TEST(Robust, Fig9ReestimatedNormalsHalveTheNormalError) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 5000, 0.1);
  const MeshTopology topo(g.mesh);
  const auto input = max_normals(g.mesh, topo);
  for (const RobustOptions& o : {RobustOptions::paper(), RobustOptions{}}) {
    RobustOptions one = o;
    one.refine_normals = 1;  // one re-estimation pass, as in the paper's figure
    const auto out = robust_normals(g.mesh, &topo, input, one);
    double before = 0, after = 0;
    for (int i = 0; i < g.mesh.num_vertices(); ++i) {
      before += angle_deg(input[i], g.truth[i].normal);
      after += angle_deg(out[i], g.truth[i].normal);
    }
    EXPECT_LE(after, kFig9Reduction * before)
        << "mean error " << before / g.mesh.num_vertices() << " -> "
        << after / g.mesh.num_vertices() << " degrees";
  }
}

TEST(Robust, PointCloudSphereExactNormalsAndTorusPcaNormals) {
  {
    // Exact normals on a sphere: every normal difference is dp / R, the fit is exact.
    const auto g = make(AnalyticSurface::sphere, Tessellation::irregular, 4000);
    Surface cloud;
    cloud.kind = SurfaceKind::point_cloud;
    cloud.positions = g.mesh.positions;
    std::vector<Vec3> normals;
    for (const auto& t : g.truth) normals.push_back(t.normal);
    const auto f = robust_curvature(cloud, nullptr, normals, {});
    for (const auto& v : f.vertices) {
      ASSERT_TRUE(status_has_estimate(v.status));
      EXPECT_NEAR(v.k1, 1.0, 1e-6);
      EXPECT_NEAR(v.k2, 1.0, 1e-6);
    }
  }
  // A torus cloud with PCA normals (12 nearest neighbours, MST orientation).
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 5000, 0.05);
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = g.mesh.positions;
  NormalOptions no;
  no.method = NormalMethod::pca;
  const auto normals = vertex_normals(cloud, nullptr, no);
  const auto paper =
      measure_accuracy(robust_curvature(cloud, nullptr, normals, RobustOptions::paper()), g.truth);
  const auto f = robust_curvature(cloud, nullptr, normals, {});
  const auto st = measure_accuracy(f, g.truth);
  EXPECT_EQ(st.failed, 0);
  EXPECT_EQ(st.gross_fraction, 0.0);
  EXPECT_LE(rms_max(st), kTorusCloudRms);
  EXPECT_LE(rms_max(paper), kTorusCloudPaperRms);
}

double derivative_error(const GeneratedSurface& g, const CurvatureField& f, int& count) {
  double se = 0, norm = 0;
  count = 0;
  for (int i = 0; i < f.size(); ++i) {
    const auto& t = g.truth[i];
    const auto& v = f.vertices[i];
    if (!t.has_dcurv || !t.interior || !status_has_estimate(v.status)) continue;
    if (t.k1 - t.k2 < 0.1) continue;  // principal frame undefined near umbilics
    // Same frame up to the sign of d1 (d2 follows): all four components flip with it.
    const double sign = v.d1.dot(t.d1) >= 0 ? 1.0 : -1.0;
    for (int k = 0; k < 4; ++k) {
      const double e = sign * v.dcurv[k] - t.dcurv[k];
      se += e * e;
      norm += t.dcurv[k] * t.dcurv[k];
    }
    ++count;
  }
  return std::sqrt(se / norm);
}

TEST(Robust, DerivativeTensorAgainstTruthAndConvergence) {
  const RobustOptions o;
  RunOptions run;
  run.derivatives = true;
  struct Case {
    AnalyticSurface surface;
    Tessellation tess;
    double tolerance;
  };
  for (const Case& c :
       {Case{AnalyticSurface::torus, Tessellation::regular, kDerivativeTorus},
        Case{AnalyticSurface::ellipsoid, Tessellation::irregular, kDerivativeEllipsoid}}) {
    double previous = 1e9;
    for (int n : {2500, 10000}) {
      const auto g = make(c.surface, c.tess, n);
      const MeshTopology topo(g.mesh);
      const auto normals = max_normals(g.mesh, topo);
      const auto f = robust_curvature(g.mesh, &topo, normals, o, run);
      ASSERT_TRUE(f.has_derivatives);
      int count = 0;
      const double rel = derivative_error(g, f, count);
      ASSERT_GT(count, n / 4);
      if (n == 10000) {
        EXPECT_LE(rel, c.tolerance) << name_of(c.surface);
        if (c.tess == Tessellation::irregular) {
          int rcount = 0;
          const double rrel =
              derivative_error(g, rusinkiewicz_curvature(g.mesh, topo, normals, run), rcount);
          EXPECT_LE(rel, 0.25 * rrel) << "rusinkiewicz " << rrel;
        }
      }
      EXPECT_LT(rel, previous) << "must fall under refinement: " << name_of(c.surface) << " " << n;
      previous = rel;
    }
  }
}

// A point far from the rest of a cloud has a huge 6-NN spacing, so its operating radius takes in
// the whole cloud; its region keeps the nearest 512 points (all pairs: 130,816 samples) instead of
// all of them, so memory stays bounded on scans with outliers. The other points are unaffected.
TEST(Robust, FarOutlierRegionIsBounded) {
  const auto g = make(AnalyticSurface::sphere, Tessellation::irregular, 3000);
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = g.mesh.positions;
  cloud.positions.push_back(Vec3(0.0, 0.0, 40.0));  // the outlier, 39 radii above the pole
  const MeshTopology* none = nullptr;
  std::vector<Vec3> normals;
  for (const auto& p : cloud.positions) normals.push_back(p.normalized());
  RobustOptions o;
  o.diagnostics = true;
  const auto f = robust_curvature(cloud, none, normals, o);
  const int outlier = cloud.num_vertices() - 1;
  constexpr int kMaxSamples = 512 * 511 / 2;
  EXPECT_LE(f.diagnostics.samples[outlier], kMaxSamples);
  EXPECT_GT(f.diagnostics.samples[outlier], 1000);  // it did gather a (capped) region
  int good = 0;
  for (int i = 0; i < outlier; ++i)
    good += std::abs(f.vertices[i].k1 - 1.0) < 0.05 && std::abs(f.vertices[i].k2 - 1.0) < 0.05;
  EXPECT_GT(good, 2900);
}

TEST(Robust, ThreadCountDoesNotChangeResults) {
  const auto g = make(AnalyticSurface::helicoid, Tessellation::irregular, 3000, 0.05);
  const MeshTopology topo(g.mesh);
  const auto normals = max_normals(g.mesh, topo);
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = g.mesh.positions;
  for (RobustSampling sampling : {RobustSampling::all_pairs, RobustSampling::edges}) {
    for (bool use_cloud : {false, true}) {
      if (use_cloud && sampling == RobustSampling::edges) continue;
      RobustOptions o;
      o.sampling = sampling;
      o.diagnostics = true;
      const Surface& s = use_cloud ? cloud : g.mesh;
      RunOptions run;
      run.derivatives = true;
      run.threads = 1;
      const auto a = robust_curvature(s, use_cloud ? nullptr : &topo, normals, o, run);
      run.threads = 2;
      const auto b = robust_curvature(s, use_cloud ? nullptr : &topo, normals, o, run);
      test::expect_identical_fields(a, b);
      for (int i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.diagnostics.iterations[i], b.diagnostics.iterations[i]);
        ASSERT_EQ(a.diagnostics.sigma[i], b.diagnostics.sigma[i]);
      }
    }
  }
}

TEST(Robust, RotationAndScaleCovariance) {
  const auto g = make(AnalyticSurface::ellipsoid, Tessellation::irregular, 3000, 0.02);
  const auto base = robust(g.mesh);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  // Each IRLS stops at a relative cost change of 1e-6: rounding differences of a rotated or
  // scaled input may stop it one iteration earlier or later, which moves k by far less than this.
  constexpr double kCovariance = 1e-5;
  for (double s : {1e-6, 1.0, 1e6}) {
    Surface m = g.mesh;
    for (auto& p : m.positions) p = s * (R * p);
    const auto f = robust(m);
    int compared = 0;
    for (int i = 0; i < m.num_vertices(); ++i) {
      const auto& a = base.vertices[i];
      const auto& b = f.vertices[i];
      ASSERT_EQ(status_has_estimate(b.status), status_has_estimate(a.status)) << i;
      if (!status_has_estimate(a.status)) continue;
      const double scale = std::max(1.0, std::abs(a.k1));
      EXPECT_NEAR(b.k1 * s, a.k1, kCovariance * scale) << "s = " << s << " vertex " << i;
      EXPECT_NEAR(b.k2 * s, a.k2, kCovariance * scale) << "s = " << s << " vertex " << i;
      EXPECT_GT(b.normal.dot(R * a.normal), 1 - 1e-9);
      ++compared;
    }
    EXPECT_GT(compared, 2900);
  }
}

TEST(Robust, StatusesAndPreconditions) {
  Surface m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.1}, {7, 7, 7}};
  m.faces = {{0, 1, 2}, {1, 3, 2}};
  set_identity_face_source(m);
  const MeshTopology topo(m);
  std::vector<Vec3> normals(5, Vec3::UnitZ());
  normals[1] = Vec3::Zero();
  normals[2] = Vec3::Zero();
  const auto f = robust_curvature(m, &topo, normals, RobustOptions::paper());
  EXPECT_EQ(f.vertices[4].status, VertexStatus::unreferenced);
  EXPECT_EQ(f.vertices[1].status, VertexStatus::degenerate);
  EXPECT_EQ(f.vertices[2].status, VertexStatus::degenerate);
  // Vertices 1 and 2 (zero normals) are pruned: two points remain, too few for a fit.
  EXPECT_EQ(f.vertices[0].status, VertexStatus::too_few_samples);
  EXPECT_EQ(f.vertices[3].status, VertexStatus::too_few_samples);

  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = {{0, 0, 0}, {1, 0, 0}};
  const auto fc = robust_curvature(cloud, nullptr, {Vec3::UnitZ(), Vec3::UnitZ()}, {});
  EXPECT_EQ(fc.vertices[0].status, VertexStatus::too_few_samples);

  RobustOptions edge;
  edge.sampling = RobustSampling::edges;
  EXPECT_THROW(robust_curvature(cloud, nullptr, {Vec3::UnitZ(), Vec3::UnitZ()}, edge), UsageError);
  EXPECT_THROW(robust_curvature(m, &topo, {Vec3::UnitZ()}, {}), UsageError);
  EXPECT_THROW(robust_curvature(m, nullptr, normals, {}), UsageError);
  RobustOptions bad;
  bad.region_scale = 0.0;
  EXPECT_THROW(robust_curvature(m, &topo, normals, bad), UsageError);
  EXPECT_THROW(robust_trace_vertex(m, &topo, normals, 5, {}), UsageError);
  // Neither the normals nor the trace give curvature derivatives.
  RunOptions derivatives;
  derivatives.derivatives = true;
  EXPECT_THROW(robust_normals(m, &topo, normals, {}, derivatives), UsageError);
  EXPECT_THROW(robust_trace_vertex(m, &topo, normals, 0, {}, derivatives), UsageError);
  EXPECT_EQ(parse_robust_sampling("edges"), RobustSampling::edges);
  EXPECT_EQ(parse_residual_scaling(name_of(ResidualScaling::length)), ResidualScaling::length);
  EXPECT_THROW(parse_robust_sampling("dense"), UsageError);
  for (auto w :
       {RobustNormalWeight::sample, RobustNormalWeight::point, RobustNormalWeight::point_robust})
    EXPECT_EQ(parse_robust_normal_weight(name_of(w)), w);
  for (auto nm : {RobustNormalModel::linear, RobustNormalModel::corrected})
    EXPECT_EQ(parse_robust_normal_model(name_of(nm)), nm);
  bad = {};
  bad.sigma_floor = 1.5;
  EXPECT_THROW(robust_curvature(m, &topo, normals, bad), UsageError);
}

TEST(Robust, EstimateCurvatureDispatch) {
  const auto g = make(AnalyticSurface::sphere, Tessellation::irregular, 2000);
  EstimateOptions o;
  o.method = Method::robust_edge;
  RunOptions run;
  run.derivatives = true;
  const auto f = estimate_curvature(g.mesh, o, run);
  EXPECT_TRUE(f.has_derivatives);
  EXPECT_NEAR(f.vertices[0].k1, 1.0, 0.02);
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = g.mesh.positions;
  EXPECT_THROW(estimate_curvature(cloud, o, run), UsageError);
  o.method = Method::robust;
  run.derivatives = false;
  o.robust.diagnostics = true;
  const auto fc = estimate_curvature(cloud, o, run);
  EXPECT_EQ(fc.diagnostics.iterations.size(), cloud.positions.size());
  EXPECT_NEAR(fc.vertices[0].k1, 1.0, 0.05);
}

}  // namespace
}  // namespace curv
