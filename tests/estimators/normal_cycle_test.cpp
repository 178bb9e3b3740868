// Normal cycle (Cohen-Steiner & Morvan 2003), one-ring and ball regions, against analytic truth:
// accuracy per vertex, the sign and direction conventions (cylinder, torus), convergence under
// refinement, statuses of degenerate neighbourhoods, determinism, rotation/scale covariance.
#include "curv/estimators/normal_cycle.h"
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/eval/accuracy.h"
#include "curv/normals/normals.h"
#include "curv/surfaces/ground_truth.h"
#include "field_checks.h"
#include "surfaces/surface_test_util.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

namespace curv {
namespace {

using test::make;
using test::max_normals;

// The target for the one-ring normal cycle on the clean regular torus of ~10K vertices.
constexpr double kTorusRmsTarget = 2e-3;
// Largest per-vertex error on that torus (measured 6.6e-4 for k1, 2.2e-3 for k2).
constexpr double kTorusPerVertex = 3e-3;
// Equator checks on the same torus (measured errors <= 2.3e-3).
constexpr double kEquatorTol = 5e-3;
// The ball of radius 2 x mean edge length on the same torus (measured RMS 4.8e-2 for k1,
// 1.6e-2 for k2): the clipped-edge sum over a ball a few edges wide carries a lattice bias
// that does not shrink under refinement at a fixed radius-to-edge ratio.
constexpr double kBallTorusRmsK1 = 6e-2;
constexpr double kBallTorusRmsK2 = 2.5e-2;
// Rounding-level agreement between transformed copies of one computation.
constexpr double kCovariance = 1e-9;

// The two regions: normal_cycle_curvature and normal_cycle_ball_curvature.
enum class Region { one_ring, ball };

CurvatureField nc(const Surface& mesh, const std::vector<Vec3>& normals,
                  Region region = Region::one_ring, int threads = 0,
                  const NormalCycleBallOptions& ball = {}) {
  const MeshTopology topo(mesh);
  RunOptions run;
  run.threads = threads;
  if (region == Region::ball) return normal_cycle_ball_curvature(mesh, topo, normals, ball, run);
  return normal_cycle_curvature(mesh, topo, normals, {}, run);
}

CurvatureField nc(const Surface& mesh, Region region = Region::one_ring) {
  return nc(mesh, max_normals(mesh), region);
}

TEST(NormalCycle, CleanRegularTorusMeetsTarget) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto st = measure_accuracy(nc(g.mesh), g.truth);
  std::printf("normal-cycle torus 10K: rms k1 %.3e k2 %.3e, max %.3e %.3e\n", st.rms_k1, st.rms_k2,
              st.max_abs_k1, st.max_abs_k2);
  EXPECT_EQ(st.failed, 0);
  EXPECT_LE(st.rms_k1, kTorusRmsTarget);
  EXPECT_LE(st.rms_k2, kTorusRmsTarget);
  EXPECT_LE(st.max_abs_k1, kTorusPerVertex);
  EXPECT_LE(st.max_abs_k2, kTorusPerVertex);
}

TEST(NormalCycle, OneRingWeightingIsUnbiasedOnCylinder) {
  // Documents the one-ring weighting: the estimate equals (spokes + outer / 2) / star area. With
  // full outer edges every curvature would be 4/3 too large; with no outer edges 2/3 too small.
  // Check the weighting through its consequence on the cylinder, where only the axial edges have
  // a dihedral angle (exactly 2 pi / columns): k1 must be 1 to O(h^2), not 4/3 or 2/3.
  const auto g = make(AnalyticSurface::cylinder, Tessellation::regular, 2500);
  const auto field = nc(g.mesh);
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    if (!g.truth[i].interior) continue;
    EXPECT_NEAR(field.vertices[i].k1, 1.0, 1e-3) << "vertex " << i;
  }
}

TEST(NormalCycle, TorusConventionSignedOrderedRightHanded) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto field = nc(g.mesh);
  int outer = 0, inner = 0;
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    const auto& v = field.vertices[i];
    ASSERT_EQ(v.status, VertexStatus::ok);
    EXPECT_GE(v.k1, v.k2);
    EXPECT_NEAR(v.d1.cross(v.d2).dot(v.normal), 1.0, 1e-9);
    EXPECT_NEAR(v.d1.dot(v.normal), 0.0, 1e-9);
    EXPECT_GT(v.normal.dot(g.truth[i].normal), 0.999);
    const Vec3& p = g.mesh.positions[i];
    const double rho = std::hypot(p.x(), p.y());
    const Vec3 big_circle = Vec3(-p.y(), p.x(), 0).normalized();
    if (std::abs(p.z()) < 0.05 && rho > 4.9) {  // outer equator: (1.0, 0.2), d1 along the tube
      ++outer;
      EXPECT_NEAR(v.k1, 1.0, kEquatorTol);
      EXPECT_NEAR(v.k2, 0.2, kEquatorTol);
      EXPECT_LT(std::abs(v.d1.dot(big_circle)), 1e-3);
      EXPECT_GT(std::abs(v.d2.dot(big_circle)), 1.0 - 1e-6);
    }
    if (std::abs(p.z()) < 0.05 && rho < 3.1) {  // inner equator: (1.0, -1/3), concave k2 < 0
      ++inner;
      EXPECT_NEAR(v.k1, 1.0, kEquatorTol);
      EXPECT_NEAR(v.k2, -1.0 / 3.0, kEquatorTol);
      EXPECT_LT(v.k2, -0.3);
      EXPECT_GT(std::abs(v.d2.dot(big_circle)), 1.0 - 1e-6);
    }
  }
  EXPECT_GT(outer, 10);
  EXPECT_GT(inner, 10);
}

TEST(NormalCycle, CylinderDirectionRunsAroundTheCircle) {
  const auto g = make(AnalyticSurface::cylinder, Tessellation::regular, 10000);
  for (auto region : {Region::one_ring, Region::ball}) {
    const auto field = nc(g.mesh, region);
    // The ball's lattice bias (see kBallTorusRmsK1) is ~5% on this mesh too.
    const double tol = region == Region::one_ring ? 2e-4 : 6e-2;
    int checked = 0;
    for (int i = 0; i < g.mesh.num_vertices(); ++i) {
      const auto& v = field.vertices[i];
      if (!g.truth[i].interior) {
        EXPECT_EQ(v.status, VertexStatus::ok);  // boundary vertices: an estimate, less accurate
        EXPECT_TRUE(std::isfinite(v.k1) && std::isfinite(v.k2));
        continue;
      }
      ++checked;
      ASSERT_EQ(v.status, VertexStatus::ok);
      EXPECT_NEAR(v.k1, 1.0, tol) << i;
      EXPECT_NEAR(v.k2, 0.0, 1e-9) << i;               // circle and diagonal edges are flat exactly
      EXPECT_LT(std::abs(v.d1.z()), 1e-9) << i;        // d1 around the circle ...
      EXPECT_GT(std::abs(v.d2.z()), 1.0 - 1e-9) << i;  // ... d2 along the axis
      EXPECT_GT(v.normal.dot(g.truth[i].normal), 1.0 - 1e-9);
    }
    EXPECT_GT(checked, 8000);
  }
}

TEST(NormalCycle, SphereIsConvexPositive) {
  // The regular sphere is a stack of latitude rings with varying vertex counts: the one-ring
  // normal cycle is exact only on average there (it converges as a measure, not pointwise), with
  // errors up to 1/3 at the poles. Check the sign everywhere, the RMS, and the consistency of the
  // weighting: the star-area-weighted mean of the mean curvature is the polyhedron's total mean
  // curvature over its area, 1 + O(h^2).
  const auto g = make(AnalyticSurface::sphere, Tessellation::regular, 10000);
  const auto field = nc(g.mesh);
  const auto st = measure_accuracy(field, g.truth);
  std::printf("normal-cycle sphere 10K: rms k1 %.3e k2 %.3e\n", st.rms_k1, st.rms_k2);
  EXPECT_LE(st.rms_k1, 1.5e-2);
  EXPECT_LE(st.rms_k2, 1.5e-2);
  std::vector<double> star(g.mesh.positions.size(), 0.0);
  for (const Face& f : g.mesh.faces) {
    const auto& p = g.mesh.positions;
    const double a = 0.5 * (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]).norm();
    for (int k : f) star[k] += a;
  }
  double h = 0.0, w = 0.0;
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    EXPECT_GT(field.vertices[i].k2, 0.5) << i;
    h += field.vertices[i].mean() * star[i];
    w += star[i];
  }
  std::printf("normal-cycle sphere 10K: weighted mean H %.6f\n", h / w);
  EXPECT_NEAR(h / w, 1.0, 5e-4);  // measured 6e-5
}

TEST(NormalCycle, ConvergesUnderRefinement) {
  // O(h^2) on the regular torus: four times the vertices, half the edge length, a quarter of the
  // error (measured factor 7.5 from 2.5K to 10K). Require at least 3.
  const auto coarse = make(AnalyticSurface::torus, Tessellation::regular, 2500);
  const auto fine = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto a = measure_accuracy(nc(coarse.mesh), coarse.truth);
  const auto b = measure_accuracy(nc(fine.mesh), fine.truth);
  EXPECT_LT(b.rms_k1, a.rms_k1 / 3.0);
  EXPECT_LT(b.rms_k2, a.rms_k2 / 3.0);
}

TEST(NormalCycleBall, TorusAccuracyAndConvention) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto field = nc(g.mesh, Region::ball);
  const auto st = measure_accuracy(field, g.truth);
  std::printf("normal-cycle-ball torus 10K: rms k1 %.3e k2 %.3e\n", st.rms_k1, st.rms_k2);
  EXPECT_EQ(st.failed, 0);
  EXPECT_LE(st.rms_k1, kBallTorusRmsK1);
  EXPECT_LE(st.rms_k2, kBallTorusRmsK2);
  EXPECT_LT(st.direction_error_mean_deg, 0.1);
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    const Vec3& p = g.mesh.positions[i];
    if (std::abs(p.z()) < 0.05 && std::hypot(p.x(), p.y()) < 3.1) {
      EXPECT_LT(field.vertices[i].k2, -0.25);  // inner equator stays concave
    }
  }
}

TEST(NormalCycleBall, FixedAbsoluteRadiusConvergesToTheSmoothedValue) {
  // With a fixed absolute radius the lattice term shrinks as the mesh is refined (the ball holds
  // more and more edges): the error at 10K is well below the error at 2.5K.
  NormalCycleBallOptions o;
  o.radius_abs = 0.6;
  const auto coarse = make(AnalyticSurface::torus, Tessellation::regular, 2500);
  const auto fine = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto a =
      measure_accuracy(nc(coarse.mesh, max_normals(coarse.mesh), Region::ball, 0, o), coarse.truth);
  const auto b =
      measure_accuracy(nc(fine.mesh, max_normals(fine.mesh), Region::ball, 0, o), fine.truth);
  std::printf("normal-cycle-ball r=0.6: 2.5K rms %.3e %.3e, 10K rms %.3e %.3e\n", a.rms_k1,
              a.rms_k2, b.rms_k1, b.rms_k2);
  EXPECT_LT(b.rms_k1, a.rms_k1);
  EXPECT_LT(b.rms_k2, a.rms_k2);
}

TEST(NormalCycleBall, SmallerThanNoiseErrorOfOneRing) {
  // Under 10% noise the one-ring is unusable while the ball averages the noise out.
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000, 0.1);
  const auto one = measure_accuracy(nc(g.mesh), g.truth);
  const auto ball = measure_accuracy(nc(g.mesh, Region::ball), g.truth);
  std::printf("noise 0.1: one-ring rms %.3e %.3e, ball rms %.3e %.3e\n", one.rms_k1, one.rms_k2,
              ball.rms_k1, ball.rms_k2);
  EXPECT_LT(ball.rms_k1, 0.5 * one.rms_k1);
  EXPECT_LT(ball.rms_k2, 0.5 * one.rms_k2);
}

TEST(NormalCycle, OrientationFlipNegatesCurvatures) {
  auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500, 0.05);
  auto normals = max_normals(g.mesh);
  const auto a = nc(g.mesh, normals);
  for (auto& f : g.mesh.faces) std::swap(f[1], f[2]);
  for (auto& n : normals) n = -n;
  const auto b = nc(g.mesh, normals);
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    EXPECT_NEAR(b.vertices[i].k1, -a.vertices[i].k2, kCovariance);
    EXPECT_NEAR(b.vertices[i].k2, -a.vertices[i].k1, kCovariance);
  }
}

TEST(NormalCycle, RotationAndScaleCovariance) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500, 0.05);
  const auto normals = max_normals(g.mesh);
  const Eigen::Matrix3d q = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (auto region : {Region::one_ring, Region::ball}) {
    const auto base = nc(g.mesh, normals, region);
    for (double scale : {1e-3, 1e3}) {
      const test::MovedInput m = test::moved(g.mesh, normals, scale, q);
      test::expect_covariant(base, nc(m.surface, m.normals, region), scale, q, kCovariance);
    }
  }
}

TEST(NormalCycle, DeterministicAcrossThreadCounts) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000, 0.1);
  const auto normals = max_normals(g.mesh);
  for (auto region : {Region::one_ring, Region::ball}) {
    test::expect_identical_fields(nc(g.mesh, normals, region, 1), nc(g.mesh, normals, region, 2));
  }
}

TEST(NormalCycle, DegenerateNeighbourhoodsGetAStatus) {
  // An isolated triangle (all edges on the boundary: no dihedral angle), an unreferenced vertex,
  // and a tetrahedron vertex given a zero normal.
  Surface m;
  m.positions = {{0, 0, 0},  {1, 0, 0},  {0, 1, 0},  {5, 5, 5},    // triangle + unreferenced
                 {10, 0, 0}, {11, 0, 0}, {10, 1, 0}, {10, 0, 1}};  // tetrahedron
  m.faces = {{0, 1, 2}, {4, 6, 5}, {4, 5, 7}, {4, 7, 6}, {5, 6, 7}};
  set_identity_face_source(m);
  std::vector<Vec3> normals(m.positions.size(), Vec3(0, 0, 1));
  const Vec3 centroid = (m.positions[4] + m.positions[5] + m.positions[6] + m.positions[7]) / 4.0;
  for (int i = 5; i < 8; ++i) normals[i] = (m.positions[i] - centroid).normalized();
  normals[4] = Vec3::Zero();
  for (auto region : {Region::one_ring, Region::ball}) {
    const auto f = nc(m, normals, region);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(f.vertices[i].status, VertexStatus::too_few_samples);
    EXPECT_EQ(f.vertices[3].status, VertexStatus::unreferenced);
    EXPECT_EQ(f.vertices[4].status, VertexStatus::degenerate);
    for (int i = 5; i < 8; ++i) {
      EXPECT_EQ(f.vertices[i].status, VertexStatus::ok);
      EXPECT_GT(f.vertices[i].k2, 0.0);  // a convex corner
    }
    for (const auto& v : f.vertices) {
      EXPECT_TRUE(std::isfinite(v.k1) && std::isfinite(v.k2));
    }
  }
  const auto counts = nc(m, normals).status_counts();
  EXPECT_EQ(counts[static_cast<int>(VertexStatus::too_few_samples)], 3);
}

TEST(NormalCycle, PreconditionsThrow) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500);
  const auto normals = max_normals(g.mesh);
  const MeshTopology topo(g.mesh);
  std::vector<Vec3> short_normals(normals.begin(), normals.end() - 1);
  EXPECT_THROW(normal_cycle_curvature(g.mesh, topo, short_normals), UsageError);
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = g.mesh.positions;
  EXPECT_THROW(normal_cycle_curvature(cloud, topo, normals), UsageError);
  NormalCycleBallOptions o;
  o.radius = 0.0;
  EXPECT_THROW(normal_cycle_ball_curvature(g.mesh, topo, normals, o), UsageError);
  o.radius = std::nan("");
  EXPECT_THROW(normal_cycle_ball_curvature(g.mesh, topo, normals, o), UsageError);
  o.radius = 2.0;
  o.radius_abs = -1.0;
  EXPECT_THROW(normal_cycle_ball_curvature(g.mesh, topo, normals, o), UsageError);
  // The normal cycle gives no curvature derivatives.
  RunOptions derivatives;
  derivatives.derivatives = true;
  EXPECT_THROW(normal_cycle_curvature(g.mesh, topo, normals, {}, derivatives), UsageError);
  EXPECT_THROW(normal_cycle_ball_curvature(g.mesh, topo, normals, {}, derivatives), UsageError);
}

TEST(NormalCycle, RegisteredInEstimate) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500);
  for (Method m : {Method::normal_cycle, Method::normal_cycle_ball}) {
    const std::string_view name = name_of(m);
    EXPECT_TRUE(method_info(m).meshes);
    EXPECT_FALSE(method_info(m).point_clouds);
    EstimateOptions o;
    o.method = m;
    o.normals.method = NormalMethod::max1999;
    const auto via = estimate_curvature(g.mesh, o);
    RunOptions derivatives;
    derivatives.derivatives = true;
    EXPECT_THROW(estimate_curvature(g.mesh, o, derivatives), UsageError) << name;
    const auto direct = nc(g.mesh, m == Method::normal_cycle ? Region::one_ring : Region::ball);
    for (int i = 0; i < g.mesh.num_vertices(); ++i)
      ASSERT_EQ(via.vertices[i].k1, direct.vertices[i].k1);
  }
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = g.mesh.positions;
  cloud.normals = g.mesh.positions;
  EstimateOptions o;
  o.method = Method::normal_cycle;
  EXPECT_THROW(estimate_curvature(cloud, o), UsageError);
}

}  // namespace
}  // namespace curv
