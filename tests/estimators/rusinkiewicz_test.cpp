// Rusinkiewicz 2004 against analytic truth: per-vertex accuracy, the torus convention,
// convergence under refinement, rotation and scale covariance, derivatives, determinism.
#include "curv/estimators/rusinkiewicz.h"
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/core/topology_access.h"
#include "curv/estimators/estimate.h"
#include "curv/eval/accuracy.h"
#include "curv/surfaces/ground_truth.h"
#include "field_checks.h"
#include "surfaces/surface_test_util.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace curv {
namespace {

using test::make;

// The target on the clean regular torus of ~10K vertices.
constexpr double kTorusRmsTarget = 1e-3;

CurvatureField rusinkiewicz(const Surface& mesh, bool derivatives = false, int threads = 0) {
  EstimateOptions o;
  o.method = Method::rusinkiewicz;
  o.normals.method = NormalMethod::max1999;
  RunOptions run;
  run.derivatives = derivatives;
  run.threads = threads;
  return estimate_curvature(mesh, o, run);
}

TEST(Rusinkiewicz, CleanRegularTorusMeetsTarget) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto field = rusinkiewicz(g.mesh);
  const auto st = measure_accuracy(field, g.truth);
  EXPECT_EQ(st.failed, 0);
  EXPECT_LE(st.rms_k1, kTorusRmsTarget);
  EXPECT_LE(st.rms_k2, kTorusRmsTarget);
  EXPECT_EQ(st.gross_fraction, 0.0);
  // Per vertex: no vertex of the clean torus is off by more than a few times the RMS.
  EXPECT_LE(st.max_abs_k1, 5 * kTorusRmsTarget);
  EXPECT_LE(st.max_abs_k2, 5 * kTorusRmsTarget);
}

TEST(Rusinkiewicz, TorusConventionSignedOrderedRightHanded) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto field = rusinkiewicz(g.mesh);
  int outer = 0, inner = 0;
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    const auto& v = field.vertices[i];
    ASSERT_EQ(v.status, VertexStatus::ok);
    EXPECT_GE(v.k1, v.k2);
    EXPECT_NEAR(v.d1.cross(v.d2).dot(v.normal), 1.0, 1e-9);
    EXPECT_GT(v.normal.dot(g.truth[i].normal), 0.99);
    const Vec3& p = g.mesh.positions[i];
    const double rho = std::hypot(p.x(), p.y());
    if (std::abs(p.z()) < 0.05 && rho > 4.9) {  // outer equator: (1.0, 0.2), d1 along the tube
      ++outer;
      EXPECT_NEAR(v.k1, 1.0, 5e-3);
      EXPECT_NEAR(v.k2, 0.2, 5e-3);
      EXPECT_LT(std::abs(v.d1.dot(Vec3(-p.y(), p.x(), 0).normalized())), 0.05);
    }
    if (std::abs(p.z()) < 0.05 && rho < 3.1) {  // inner equator: (1.0, -1/3)
      ++inner;
      EXPECT_NEAR(v.k1, 1.0, 5e-3);
      EXPECT_NEAR(v.k2, -1.0 / 3.0, 5e-3);
    }
  }
  EXPECT_GT(outer, 10);
  EXPECT_GT(inner, 10);
}

TEST(Rusinkiewicz, SphereIsExactAndTorusConvergesUnderRefinement) {
  // With Max (1999) normals, exact on a sphere, every normal difference equals dp / R: the fit
  // is exact on any tessellation of the sphere.
  const auto sphere = make(AnalyticSurface::sphere, Tessellation::irregular, 4000);
  const auto fs = rusinkiewicz(sphere.mesh);
  for (const auto& v : fs.vertices) {
    ASSERT_EQ(v.status, VertexStatus::ok);
    EXPECT_NEAR(v.k1, 1.0, 1e-9);
    EXPECT_NEAR(v.k2, 1.0, 1e-9);
  }
  // Regular torus: second-order convergence, so each 4x refinement must at least halve the error.
  double previous = 1e9;
  for (int n : {2500, 10000, 40000}) {
    const auto g = make(AnalyticSurface::torus, Tessellation::regular, n);
    const auto st = measure_accuracy(rusinkiewicz(g.mesh), g.truth);
    EXPECT_EQ(st.failed, 0) << n;
    const double rms = std::max(st.rms_k1, st.rms_k2);
    EXPECT_LT(rms, 0.5 * previous) << "error must fall under refinement, n = " << n;
    previous = rms;
  }
}

TEST(Rusinkiewicz, CylinderDirectionsRunAroundTheCircle) {
  const auto c = make(AnalyticSurface::cylinder, Tessellation::regular, 8000);
  const auto field = rusinkiewicz(c.mesh);
  const auto st = measure_accuracy(field, c.truth);
  EXPECT_LT(std::max(st.rms_k1, st.rms_k2), 5e-3);
  for (int i = 0; i < c.mesh.num_vertices(); ++i) {
    if (!c.truth[i].interior) continue;
    // d1 runs around the circle: perpendicular to the axis (z).
    EXPECT_LT(std::abs(field.vertices[i].d1.z()), 0.05) << i;
  }
}

TEST(Rusinkiewicz, RotationAndScaleCovariance) {
  const auto g = make(AnalyticSurface::ellipsoid, Tessellation::irregular, 4000);
  const auto base = rusinkiewicz(g.mesh);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  for (double s : {1e-6, 1.0, 1e6}) {
    Surface m = g.mesh;
    for (auto& p : m.positions) p = s * (R * p);
    const auto f = rusinkiewicz(m);
    for (int i = 0; i < m.num_vertices(); ++i) {
      const auto& a = base.vertices[i];
      const auto& b = f.vertices[i];
      ASSERT_EQ(b.status, a.status);
      const double scale = std::max(1.0, std::abs(a.k1));
      EXPECT_NEAR(b.k1 * s, a.k1, 1e-8 * scale) << "s = " << s << " vertex " << i;
      EXPECT_NEAR(b.k2 * s, a.k2, 1e-8 * scale) << "s = " << s << " vertex " << i;
      if (a.k1 - a.k2 > 1e-3) {
        EXPECT_GT(std::abs(b.d1.dot(R * a.d1)), 1 - 1e-6);
      }
    }
  }
}

TEST(Rusinkiewicz, DerivativesAgainstTorusTruthAndConvergence) {
  double previous = 1e9;
  for (int n : {5000, 20000}) {
    const auto g = make(AnalyticSurface::torus, Tessellation::regular, n);
    const auto field = rusinkiewicz(g.mesh, true);
    ASSERT_TRUE(field.has_derivatives);
    double se = 0, norm = 0;
    int count = 0;
    for (int i = 0; i < g.mesh.num_vertices(); ++i) {
      const auto& t = g.truth[i];
      if (!t.has_dcurv) continue;
      const auto& v = field.vertices[i];
      // Same frame up to the sign of d1 (d2 follows by handedness): odd components flip
      // with d1 -> -d1, d2 -> -d2.
      const double sign = v.d1.dot(t.d1) >= 0 ? 1.0 : -1.0;
      for (int k = 0; k < 4; ++k) {
        const double e = sign * v.dcurv[k] - t.dcurv[k];
        se += e * e;
        norm += t.dcurv[k] * t.dcurv[k];
      }
      ++count;
    }
    ASSERT_GT(count, n / 2);
    const double rel = std::sqrt(se / norm);
    EXPECT_LT(rel, 0.05) << "relative RMS error of the derivative tensor, n = " << n;
    EXPECT_LT(rel, previous);
    previous = rel;
  }
}

TEST(Rusinkiewicz, ThreadCountDoesNotChangeResults) {
  const auto g = make(AnalyticSurface::helicoid, Tessellation::irregular, 6000, 0.05);
  test::expect_identical_fields(rusinkiewicz(g.mesh, true, 1), rusinkiewicz(g.mesh, true, 2));
}

TEST(Rusinkiewicz, BuildsNoEdgeStructuresAndEveryMethodServesItself) {
  // The topology builds its edges on first use: rusinkiewicz and the vertex normals use the
  // vertex -> face lists alone, so a topology given to it keeps none (their memory is the
  // estimate's); the other methods and the section 3 normals build them.
  const auto g = make(AnalyticSurface::torus, Tessellation::irregular, 4000, 0.02);
  const MeshTopology full(g.mesh), lazy(g.mesh);
  EXPECT_FALSE(full.edges().empty());
  EstimateOptions o;
  o.method = Method::rusinkiewicz;
  RunOptions run;
  run.derivatives = true;
  test::expect_identical_fields(estimate_curvature(g.mesh, o, run, &full),
                                estimate_curvature(g.mesh, o, run, &lazy));
  EXPECT_FALSE(detail::TopologyAccess::edges_built(lazy));
  for (Method m : {Method::robust, Method::robust_edge, Method::normal_cycle, Method::cubic}) {
    EstimateOptions e;
    e.method = m;
    const MeshTopology fresh(g.mesh);
    test::expect_identical_fields(estimate_curvature(g.mesh, e, {}, &fresh),
                                  estimate_curvature(g.mesh, e, {}, &full));
    EXPECT_TRUE(detail::TopologyAccess::edges_built(fresh)) << name_of(m);
  }
  o.robust_input_normals = true;  // section 3 normals use the edges
  o.robust.refine_normals = 1;
  const MeshTopology fresh(g.mesh);
  test::expect_identical_fields(estimate_curvature(g.mesh, o, run, &fresh),
                                estimate_curvature(g.mesh, o, run, &full));
  EXPECT_TRUE(detail::TopologyAccess::edges_built(fresh));
}

TEST(Rusinkiewicz, StatusesForDegenerateInput) {
  Surface m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {7, 7, 7}, {2, 0, 0}};
  m.faces = {{0, 1, 2}, {0, 1, 4}};  // the second face is flat (zero area)
  set_identity_face_source(m);
  const auto f = rusinkiewicz(m);
  EXPECT_EQ(f.vertices[3].status, VertexStatus::unreferenced);
  EXPECT_EQ(f.vertices[4].status, VertexStatus::degenerate);  // only a zero-area face: no normal
  EXPECT_EQ(f.vertices[0].status, VertexStatus::ok);
  EXPECT_NEAR(f.vertices[0].k1, 0.0, 1e-12);  // flat triangle: zero curvature
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = m.positions;
  EXPECT_THROW(rusinkiewicz(cloud), UsageError);
}

}  // namespace
}  // namespace curv
