// Cubic patch fitting (Goldfeather & Interrante 2004) against analytic truth: exactness on a
// cubic graph, accuracy per vertex on sphere, cylinder and torus, the sign and direction
// conventions, convergence, the point-cloud path (exact and PCA normals), derivatives, statuses
// of degenerate neighbourhoods, determinism, rotation/scale covariance.
#include "curv/estimators/cubic.h"
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/eval/accuracy.h"
#include "curv/normals/normals.h"
#include "curv/surfaces/ground_truth.h"
#include "field_checks.h"
#include "surfaces/surface_test_util.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

namespace curv {
namespace {

using test::make;
using test::max_normals;

// The target on the clean regular torus of ~10K vertices. Met by k2; k1 (the tube
// direction, curvature 1 sampled every 2 pi / 50 rad) carries the model's own bias: the cubic
// cannot represent the quartic term of the circle, and the least-squares slope equations then
// overestimate the curvature by about (1/2) sum x^4 / sum x^2 ~ 1.7 h^2 over a two-ring
// (h = 0.126: +0.027; measured +0.024 RMS, and a quarter of it at 4x the vertices).
constexpr double kTorusRmsTarget = 1e-3;
constexpr double kTorusK1ModelBias = 3e-2;
// Rounding-level agreement for an exactly representable surface / transformed copies.
constexpr double kExact = 1e-9;
constexpr double kCovariance = 1e-9;
// The torus as a point cloud, 20 nearest neighbours: with exact normals (measured RMS 2.3e-2,
// 5.4e-4: the same model bias as the two-ring), with PCA normals (measured 4.1e-2, 1.3e-2).
constexpr double kCloudExactRmsK1 = kTorusK1ModelBias, kCloudExactRmsK2 = 1e-3;
constexpr double kCloudPcaRmsK1 = 6e-2, kCloudPcaRmsK2 = 2e-2;

std::vector<Vec3> truth_normals(const GeneratedSurface& g) {
  std::vector<Vec3> n;
  for (const auto& t : g.truth) n.push_back(t.normal);
  return n;
}

CurvatureField cubic(const Surface& s, const std::vector<Vec3>& normals, const RunOptions& run = {},
                     const CubicOptions& o = {}) {
  if (s.is_mesh()) {
    const MeshTopology topo(s);
    return cubic_curvature(s, &topo, normals, o, run);
  }
  return cubic_curvature(s, nullptr, normals, o, run);
}

RunOptions with_derivatives(int threads = 0) {
  RunOptions run;
  run.derivatives = true;
  run.threads = threads;
  return run;
}

Surface as_cloud(const Surface& mesh) {
  Surface c;
  c.kind = SurfaceKind::point_cloud;
  c.positions = mesh.positions;
  return c;
}

TEST(Cubic, ExactOnACubicGraph) {
  // z = A/2 x^2 + B x y + C/2 y^2 + D x^3 + E x^2 y + F x y^2 + G y^3 is the model itself: at the
  // origin (normal +z) the fit must be exact, S = -[[A, B], [B, C]], and the derivative tensor
  // must satisfy C(w, w, w) = -6 (D x^3 + E x^2 y + F x y^2 + G y^3) for every unit tangent w.
  const double A = -1.0, B = 0.3, C = -0.4, D = 0.2, E = -0.1, F = 0.15, G = 0.05;
  const auto height = [&](double x, double y) {
    return A / 2 * x * x + B * x * y + C / 2 * y * y + D * x * x * x + E * x * x * y +
           F * x * y * y + G * y * y * y;
  };
  Surface m;
  std::vector<Vec3> normals;
  const int n = 5;  // (2n+1)^2 grid with spacing 0.1, centre vertex at the origin
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const double x = 0.1 * i + 0.013 * j, y = 0.1 * j;  // sheared, not axis-symmetric
      m.positions.emplace_back(x, y, height(x, y));
      const double hx = A * x + B * y + 3 * D * x * x + 2 * E * x * y + F * y * y;
      const double hy = B * x + C * y + E * x * x + 2 * F * x * y + 3 * G * y * y;
      normals.push_back(Vec3(-hx, -hy, 1.0).normalized());
    }
  const int w = 2 * n + 1;
  for (int j = 0; j + 1 < w; ++j)
    for (int i = 0; i + 1 < w; ++i) {
      const int a = j * w + i;
      m.faces.push_back({a, a + 1, a + w + 1});
      m.faces.push_back({a, a + w + 1, a + w});
    }
  set_identity_face_source(m);
  const auto field = cubic(m, normals, with_derivatives());
  const auto& v = field.vertices[n * w + n];
  ASSERT_EQ(v.status, VertexStatus::ok);
  Eigen::Matrix2d S;
  S << -A, -B, -B, -C;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
  EXPECT_NEAR(v.k1, es.eigenvalues()(1), kExact);
  EXPECT_NEAR(v.k2, es.eigenvalues()(0), kExact);
  EXPECT_NEAR(std::abs(v.d1.head<2>().dot(es.eigenvectors().col(1))), 1.0, kExact);
  EXPECT_NEAR(v.d1.cross(v.d2).dot(Vec3::UnitZ()), 1.0, kExact);
  for (int k = 0; k < 8; ++k) {
    const double t = 0.4 * k, c = std::cos(t), s = std::sin(t);
    const Vec3 dir = c * v.d1 + s * v.d2;
    const auto& q = v.dcurv;
    const double model =
        q[0] * c * c * c + 3 * q[1] * c * c * s + 3 * q[2] * c * s * s + q[3] * s * s * s;
    const double x = dir.x(), y = dir.y();
    EXPECT_NEAR(model, -6.0 * (D * x * x * x + E * x * x * y + F * x * y * y + G * y * y * y),
                kExact);
  }
}

TEST(Cubic, CleanRegularTorus) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto st = measure_accuracy(cubic(g.mesh, max_normals(g.mesh)), g.truth);
  std::printf("cubic torus 10K: rms k1 %.3e k2 %.3e, max %.3e %.3e\n", st.rms_k1, st.rms_k2,
              st.max_abs_k1, st.max_abs_k2);
  EXPECT_EQ(st.failed, 0);
  EXPECT_LE(st.rms_k2, kTorusRmsTarget);
  EXPECT_LE(st.max_abs_k2, 2 * kTorusRmsTarget);
  EXPECT_LE(st.rms_k1, kTorusK1ModelBias);  // NOT the 1e-3 target: see kTorusK1ModelBias
  EXPECT_LE(st.max_abs_k1, kTorusK1ModelBias);
}

TEST(Cubic, TorusConventionSignedOrderedRightHanded) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto field = cubic(g.mesh, max_normals(g.mesh));
  int outer = 0, inner = 0;
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    const auto& v = field.vertices[i];
    ASSERT_EQ(v.status, VertexStatus::ok);
    EXPECT_GE(v.k1, v.k2);
    EXPECT_GT(v.k1, 1.0);  // the model's bias is an overestimate of the tube curvature
    EXPECT_NEAR(v.d1.cross(v.d2).dot(v.normal), 1.0, 1e-9);
    const Vec3& p = g.mesh.positions[i];
    const double rho = std::hypot(p.x(), p.y());
    const Vec3 big_circle = Vec3(-p.y(), p.x(), 0).normalized();
    if (std::abs(p.z()) < 0.05 && rho > 4.9) {  // outer equator: (1.0, 0.2), d1 along the tube
      ++outer;
      EXPECT_NEAR(v.k1, 1.0, kTorusK1ModelBias);
      EXPECT_NEAR(v.k2, 0.2, 2e-3);
      EXPECT_GT(std::abs(v.d2.dot(big_circle)), 1.0 - 1e-6);
    }
    if (std::abs(p.z()) < 0.05 && rho < 3.1) {  // inner equator: (1.0, -1/3), concave
      ++inner;
      EXPECT_NEAR(v.k1, 1.0, kTorusK1ModelBias);
      EXPECT_NEAR(v.k2, -1.0 / 3.0, 2e-3);
      EXPECT_GT(std::abs(v.d2.dot(big_circle)), 1.0 - 1e-6);
    }
  }
  EXPECT_GT(outer, 10);
  EXPECT_GT(inner, 10);
}

TEST(Cubic, SphereAndCylinderPerVertex) {
  {
    const auto g = make(AnalyticSurface::sphere, Tessellation::regular, 10000);
    const auto field = cubic(g.mesh, max_normals(g.mesh));
    const auto st = measure_accuracy(field, g.truth);
    std::printf("cubic sphere 10K: rms k1 %.3e k2 %.3e, max %.3e %.3e\n", st.rms_k1, st.rms_k2,
                st.max_abs_k1, st.max_abs_k2);
    EXPECT_EQ(st.failed, 0);
    EXPECT_LE(st.max_abs_k1, 5e-3);  // measured 3.0e-3 (the same quartic bias, h = 0.035)
    EXPECT_LE(st.max_abs_k2, 5e-3);
    for (const auto& v : field.vertices) EXPECT_GT(v.k2, 0.99);  // convex positive
  }
  {
    const auto g = make(AnalyticSurface::cylinder, Tessellation::regular, 10000);
    const auto field = cubic(g.mesh, max_normals(g.mesh));
    int checked = 0;
    for (int i = 0; i < g.mesh.num_vertices(); ++i) {
      const auto& v = field.vertices[i];
      ASSERT_EQ(v.status, VertexStatus::ok);  // boundary vertices too (one-sided rings)
      if (!g.truth[i].interior) continue;
      ++checked;
      EXPECT_NEAR(v.k1, 1.0, 5e-3) << i;  // measured 3.8e-3
      EXPECT_NEAR(v.k2, 0.0, 1e-3) << i;  // measured 1.4e-4
      // d1 around the circle, to 1e-4 rad (measured 3.3e-5: the diagonals make the two-ring
      // slightly asymmetric, which tilts the frame by a small mixed term B)
      EXPECT_LT(std::abs(v.d1.z()), 1e-4) << i;
      EXPECT_GT(std::abs(v.d2.z()), 1.0 - 1e-8) << i;
    }
    EXPECT_GT(checked, 8000);
  }
}

TEST(Cubic, ConvergesUnderRefinement) {
  // O(h^2): a quarter of the error at four times the vertices (measured factor 6.9 for k1 and 18
  // for k2 from 2.5K to 10K). Require at least 3.
  const auto coarse = make(AnalyticSurface::torus, Tessellation::regular, 2500);
  const auto fine = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto a = measure_accuracy(cubic(coarse.mesh, max_normals(coarse.mesh)), coarse.truth);
  const auto b = measure_accuracy(cubic(fine.mesh, max_normals(fine.mesh)), fine.truth);
  EXPECT_LT(b.rms_k1, a.rms_k1 / 3.0);
  EXPECT_LT(b.rms_k2, a.rms_k2 / 3.0);
}

TEST(Cubic, DerivativesOnTorus) {
  // The only non-zero derivative on the torus is C122 (the change of the big-circle curvature
  // along the tube), RMS 0.19 over the surface; the others vanish by symmetry.
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const auto field = cubic(g.mesh, max_normals(g.mesh), with_derivatives());
  EXPECT_TRUE(field.has_derivatives);
  double se[4] = {0, 0, 0, 0};
  int n = 0;
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    const auto& t = g.truth[i];
    if (!t.interior || !t.has_dcurv) continue;
    const auto& v = field.vertices[i];
    const double s = v.d1.dot(t.d1) < 0 ? -1.0 : 1.0;  // an odd tensor flips with (d1, d2)
    for (int k = 0; k < 4; ++k) se[k] += std::pow(s * v.dcurv[k] - t.dcurv[k], 2);
    ++n;
  }
  ASSERT_GT(n, 9000);
  for (int k = 0; k < 4; ++k) {
    const double rms = std::sqrt(se[k] / n);
    std::printf("cubic torus 10K: dcurv[%d] rms error %.3e\n", k, rms);
    EXPECT_LE(rms, 6e-3) << k;  // measured <= 3.6e-3, i.e. 2% of the RMS of C122
  }
}

TEST(Cubic, PointCloudTorus) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000);
  const Surface cloud = as_cloud(g.mesh);
  const auto exact = measure_accuracy(cubic(cloud, truth_normals(g)), g.truth);
  NormalOptions no;
  no.method = NormalMethod::pca;
  const auto pca_normals = vertex_normals(cloud, nullptr, no);
  const auto pca = measure_accuracy(cubic(cloud, pca_normals), g.truth);
  std::printf("cubic torus cloud 10K, k=20: exact normals rms %.3e %.3e; PCA rms %.3e %.3e\n",
              exact.rms_k1, exact.rms_k2, pca.rms_k1, pca.rms_k2);
  EXPECT_EQ(exact.failed, 0);
  EXPECT_EQ(pca.failed, 0);
  EXPECT_LE(exact.rms_k1, kCloudExactRmsK1);
  EXPECT_LE(exact.rms_k2, kCloudExactRmsK2);
  EXPECT_LE(pca.rms_k1, kCloudPcaRmsK1);
  EXPECT_LE(pca.rms_k2, kCloudPcaRmsK2);
  EXPECT_EQ(pca.gross_fraction, 0.0);
}

TEST(Cubic, FlippedNeighbourNormalsAreHarmless) {
  // The slopes are ratios of normal components: a neighbour normal given with the wrong sign (an
  // orientation slip of a point-cloud normal) changes nothing.
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500);
  const Surface cloud = as_cloud(g.mesh);
  auto normals = truth_normals(g);
  const auto a = cubic(cloud, normals);
  for (size_t i = 1; i < normals.size(); i += 7) normals[i] = -normals[i];
  const auto b = cubic(cloud, normals);
  for (int i = 0; i < cloud.num_vertices(); ++i) {
    if (i % 7 == 1) continue;  // those centres now face inward: their k flip sign
    EXPECT_NEAR(a.vertices[i].k1, b.vertices[i].k1, kCovariance) << i;
    EXPECT_NEAR(a.vertices[i].k2, b.vertices[i].k2, kCovariance) << i;
  }
}

TEST(Cubic, RotationAndScaleCovariance) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500, 0.05);
  const auto normals = max_normals(g.mesh);
  const Eigen::Matrix3d q = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (bool cloud : {false, true}) {
    const Surface base_s = cloud ? as_cloud(g.mesh) : g.mesh;
    const auto base = cubic(base_s, normals);
    for (double scale : {1e-3, 1e3}) {
      const test::MovedInput m = test::moved(base_s, normals, scale, q);
      test::expect_covariant(base, cubic(m.surface, m.normals), scale, q, kCovariance);
    }
  }
}

TEST(Cubic, DeterministicAcrossThreadCounts) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 10000, 0.1);
  const auto normals = max_normals(g.mesh);
  for (bool cloud : {false, true}) {
    const Surface s = cloud ? as_cloud(g.mesh) : g.mesh;
    test::expect_identical_fields(cubic(s, normals, with_derivatives(1)),
                                  cubic(s, normals, with_derivatives(2)));
  }
}

TEST(Cubic, DegenerateNeighbourhoodsGetAStatus) {
  // Mesh: an isolated triangle (each vertex has two neighbours), an unreferenced vertex, and a
  // vertex of a small grid given a zero normal.
  Surface m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
  m.faces = {{0, 1, 2}};
  const int base = static_cast<int>(m.positions.size());
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) m.positions.emplace_back(10 + 0.1 * i, 0.1 * j, 0.0);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const int a = base + j * 5 + i;
      m.faces.push_back({a, a + 1, a + 6});
      m.faces.push_back({a, a + 6, a + 5});
    }
  set_identity_face_source(m);
  std::vector<Vec3> normals(m.positions.size(), Vec3(0, 0, 1));
  const int centre = base + 12, corner = base;
  normals[centre] = Vec3::Zero();
  normals[corner] = Vec3(1.0, 0.0, 0.1).normalized();  // 84 degrees off all its neighbours'
  const auto f = cubic(m, normals);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(f.vertices[i].status, VertexStatus::too_few_samples);
  EXPECT_EQ(f.vertices[3].status, VertexStatus::unreferenced);
  EXPECT_EQ(f.vertices[centre].status, VertexStatus::degenerate);
  EXPECT_EQ(f.vertices[corner].status, VertexStatus::degenerate);
  // The zero normal of the centre and the steep one of the corner only drop their slope
  // equations from their neighbours' fits.
  for (int i = base; i < m.num_vertices(); ++i) {
    if (i == centre || i == corner) continue;
    EXPECT_EQ(f.vertices[i].status, VertexStatus::ok) << i;
    EXPECT_NEAR(f.vertices[i].k1, 0.0, kExact) << i;  // a plane
    EXPECT_NEAR(f.vertices[i].k2, 0.0, kExact) << i;
  }
  for (const auto& v : f.vertices) EXPECT_TRUE(std::isfinite(v.k1) && std::isfinite(v.k2));

  // Point clouds: collinear points cannot determine the fit; two points are too few.
  Surface line;
  line.kind = SurfaceKind::point_cloud;
  for (int i = 0; i < 30; ++i) line.positions.emplace_back(0.1 * i, 0.05 * i, 0.0);
  const auto fl = cubic(line, std::vector<Vec3>(30, Vec3(0, 0, 1)));
  for (const auto& v : fl.vertices) EXPECT_EQ(v.status, VertexStatus::ill_conditioned);
  Surface few;
  few.kind = SurfaceKind::point_cloud;
  few.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const auto ff = cubic(few, std::vector<Vec3>(3, Vec3(0, 0, 1)));
  for (const auto& v : ff.vertices) EXPECT_EQ(v.status, VertexStatus::too_few_samples);
  // Points all on the centre's normal line: no tangential extent at all.
  Surface stack;
  stack.kind = SurfaceKind::point_cloud;
  for (int i = 0; i < 5; ++i) stack.positions.emplace_back(0.0, 0.0, 0.1 * i);
  const auto fs = cubic(stack, std::vector<Vec3>(5, Vec3(0, 0, 1)));
  for (const auto& v : fs.vertices) EXPECT_EQ(v.status, VertexStatus::degenerate);
}

TEST(Cubic, PreconditionsThrow) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500);
  const auto normals = max_normals(g.mesh);
  const MeshTopology topo(g.mesh);
  std::vector<Vec3> short_normals(normals.begin(), normals.end() - 1);
  EXPECT_THROW(cubic_curvature(g.mesh, &topo, short_normals), UsageError);
  EXPECT_THROW(cubic_curvature(g.mesh, nullptr, normals), UsageError);
  CubicOptions o;
  o.rings = 0;
  EXPECT_THROW(cubic_curvature(g.mesh, &topo, normals, o), UsageError);
  o = {};
  o.k = 2;
  EXPECT_THROW(cubic_curvature(as_cloud(g.mesh), nullptr, normals, o), UsageError);
  o = {};
  o.min_normal_z = 1.0;
  EXPECT_THROW(cubic_curvature(g.mesh, &topo, normals, o), UsageError);
}

TEST(Cubic, RegisteredInEstimate) {
  EXPECT_TRUE(method_info(Method::cubic).meshes);
  EXPECT_TRUE(method_info(Method::cubic).point_clouds);
  EXPECT_TRUE(method_info(Method::cubic).derivatives);
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, 2500);
  EstimateOptions o;
  o.method = Method::cubic;
  o.normals.method = NormalMethod::max1999;
  const auto via = estimate_curvature(g.mesh, o, with_derivatives());
  const auto direct = cubic(g.mesh, max_normals(g.mesh), with_derivatives());
  EXPECT_TRUE(via.has_derivatives);
  for (int i = 0; i < g.mesh.num_vertices(); ++i) {
    ASSERT_EQ(via.vertices[i].k1, direct.vertices[i].k1);
    ASSERT_EQ(via.vertices[i].dcurv, direct.vertices[i].dcurv);
  }
  Surface cloud = as_cloud(g.mesh);
  cloud.normals = truth_normals(g);
  o.normals.method = NormalMethod::input;
  const auto fc = estimate_curvature(cloud, o, with_derivatives());
  EXPECT_EQ(fc.status_counts()[static_cast<int>(VertexStatus::ok)], cloud.num_vertices());
}

}  // namespace
}  // namespace curv
