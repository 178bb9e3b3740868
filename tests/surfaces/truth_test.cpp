// Per-vertex ground truth of the analytic surfaces against closed forms computed here from the
// vertex positions alone (noise-free meshes).
#include "surface_test_util.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace curv::test {
namespace {

// Closed forms are evaluated in double precision from positions: agreement to ~1e-12.
constexpr double kExact = 1e-10;
// The derivative tensor is a 5-point finite difference (step 2e-4): truncation ~1e-10 x C^(5).
constexpr double kDerivative = 1e-6;
constexpr int kVertices = 3000;

//! Orthonormal right-handed frame, k1 >= k2, on every vertex of every surface and tessellation.
TEST(Truth, FramesAreOrthonormalRightHandedAndOrdered) {
  for (const auto& c : all_combos()) {
    const auto g = make(c.surface, c.tessellation, kVertices);
    ASSERT_EQ(g.truth.size(), g.mesh.positions.size()) << label(c);
    double worst = 0.0;
    for (const auto& t : g.truth) {
      ASSERT_GE(t.k1, t.k2) << label(c);
      worst = std::max({worst, std::abs(t.normal.norm() - 1), std::abs(t.d1.norm() - 1),
                        std::abs(t.d2.norm() - 1), std::abs(t.d1.dot(t.normal)),
                        std::abs(t.d2.dot(t.normal)), std::abs(t.d1.dot(t.d2)),
                        (t.d1.cross(t.d2) - t.normal).norm()});
    }
    EXPECT_LT(worst, kExact) << label(c);
  }
}

TEST(Truth, SphereClosedForm) {
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::mixed,
                    Tessellation::slivers}) {
    const auto g = make(AnalyticSurface::sphere, tess, kVertices);
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      ASSERT_NEAR(p.norm(), 1.0, kExact);
      ASSERT_NEAR(t.k1, 1.0, kExact);
      ASSERT_NEAR(t.k2, 1.0, kExact);
      ASSERT_LT((t.normal - p).norm(), kExact);
      // Every point is umbilic with a parallel second fundamental form: C = 0 in any frame.
      ASSERT_TRUE(t.has_dcurv);
      for (double x : t.dcurv) ASSERT_EQ(x, 0.0);
      ASSERT_TRUE(t.interior);
    }
  }
}

//! Torus angles of a point: tube angle t (0 on the outer equator) and big-circle angle p.
struct TorusAngles {
  double t, p;
};
TorusAngles torus_angles(const Vec3& x) {
  return {std::atan2(x.z(), std::hypot(x.x(), x.y()) - 4.0), std::atan2(x.y(), x.x())};
}

TEST(Truth, TorusClosedFormIncludingDerivative) {
  const double R = 4.0, r = 1.0;
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::slivers}) {
    const auto g = make(AnalyticSurface::torus, tess, kVertices);
    double worst_k = 0, worst_n = 0, worst_dir = 0, worst_c = 0;
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const auto [t, p] = torus_angles(g.mesh.positions[v]);
      const auto& tv = g.truth[v];
      const Vec3 n(std::cos(t) * std::cos(p), std::cos(t) * std::sin(p), std::sin(t));
      const Vec3 e_tube(-std::sin(t) * std::cos(p), -std::sin(t) * std::sin(p), std::cos(t));
      const double w = R + r * std::cos(t);
      worst_k = std::max({worst_k, std::abs(tv.k1 - 1.0 / r), std::abs(tv.k2 - std::cos(t) / w)});
      worst_n = std::max(worst_n, (tv.normal - n).norm());
      // k1 = 1/r along the tube circle, k2 along the big circle.
      const double sign = tv.d1.dot(e_tube) > 0 ? 1.0 : -1.0;
      worst_dir =
          std::max({worst_dir, (tv.d1 - sign * e_tube).norm(), (tv.d2 - n.cross(tv.d1)).norm()});
      // k1 constant: C111 = C112 = 0; k2 = cos t / (R + r cos t) depends on t only:
      // C122 = dk2/ds along d1 = sign x (1/r) dk2/dt = -sign R sin t / (r w^2); C222 = 0.
      ASSERT_TRUE(tv.has_dcurv);
      const double c122 = -sign * R * std::sin(t) / (r * w * w);
      worst_c = std::max({worst_c, std::abs(tv.dcurv[0]), std::abs(tv.dcurv[1]),
                          std::abs(tv.dcurv[2] - c122), std::abs(tv.dcurv[3])});
      ASSERT_TRUE(tv.interior);
    }
    EXPECT_LT(worst_k, kExact) << name_of(tess);
    EXPECT_LT(worst_n, kExact) << name_of(tess);
    EXPECT_LT(worst_dir, kExact) << name_of(tess);
    EXPECT_LT(worst_c, kDerivative) << name_of(tess);
    std::printf("[ measure  ] torus %s: max |k - exact| %.1e, max |C - exact| %.1e\n",
                std::string(name_of(tess)).c_str(), worst_k, worst_c);
  }
}

//! The paper's Fig. 8 vertex: outer equator (k1, k2) = (1, 0.2), d1 along the tube (z), d2 along
//! the big circle; inner equator k2 = -1/3. The regular grid has vertices on both equators.
TEST(Truth, TorusEquatorVertices) {
  const auto g = make(AnalyticSurface::torus, Tessellation::regular, kVertices);
  int outer = -1, inner = -1;
  for (int v = 0; v < g.mesh.num_vertices(); ++v) {
    if ((g.mesh.positions[v] - Vec3(5, 0, 0)).norm() < 1e-12) outer = v;
    if ((g.mesh.positions[v] - Vec3(3, 0, 0)).norm() < 1e-12) inner = v;
  }
  ASSERT_GE(outer, 0);
  ASSERT_GE(inner, 0);
  const auto& o = g.truth[outer];
  EXPECT_NEAR(o.k1, 1.0, kExact);
  EXPECT_NEAR(o.k2, 0.2, kExact);
  EXPECT_NEAR(std::abs(o.d1.z()), 1.0, kExact);
  EXPECT_NEAR(std::abs(o.d2.y()), 1.0, kExact);
  EXPECT_LT((o.normal - Vec3(1, 0, 0)).norm(), kExact);
  const auto& i = g.truth[inner];
  EXPECT_NEAR(i.k1, 1.0, kExact);
  EXPECT_NEAR(i.k2, -1.0 / 3.0, kExact);
  EXPECT_NEAR(std::abs(i.d1.z()), 1.0, kExact);
  EXPECT_LT((i.normal - Vec3(-1, 0, 0)).norm(), kExact);
}

TEST(Truth, CylinderClosedForm) {
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::slivers}) {
    const auto g = make(AnalyticSurface::cylinder, tess, kVertices);
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      ASSERT_NEAR(std::hypot(p.x(), p.y()), 1.0, kExact);
      ASSERT_LE(std::abs(p.z()), 2.0 + kExact);
      ASSERT_NEAR(t.k1, 1.0, kExact);
      ASSERT_NEAR(t.k2, 0.0, kExact);
      ASSERT_LT((t.normal - Vec3(p.x(), p.y(), 0)).norm(), kExact);
      ASSERT_NEAR(std::abs(t.d2.z()), 1.0, kExact);  // k2 = 0 along the axis
      ASSERT_TRUE(t.has_dcurv);
      for (double x : t.dcurv) ASSERT_NEAR(x, 0.0, kDerivative);
    }
  }
}

//! Cone part of cylinder-cone (45 degrees): normal (cos th, sin th, 1) / sqrt 2, k1 = cos45 / rho
//! along the parallel, k2 = 0 along the generator; C112 = dk1/ds along d2 = (1/2) / rho^2 x
//! (d2 . e_s) with e_s the generator pointing up; the other components vanish.
TEST(Truth, CylinderConeClosedForm) {
  const double c45 = std::sqrt(0.5);
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::slivers}) {
    const auto g = make(AnalyticSurface::cylinder_cone, tess, kVertices);
    int cone = 0, crease = 0;
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      const double rho = std::hypot(p.x(), p.y());
      const double th = std::atan2(p.y(), p.x());
      if (p.z() <= 0.0) {
        ASSERT_NEAR(rho, 1.0, kExact);
        ASSERT_NEAR(t.k1, 1.0, kExact);
        ASSERT_NEAR(t.k2, 0.0, kExact);
        if (std::abs(p.z()) < 1e-14) ++crease;
        continue;
      }
      ++cone;
      ASSERT_NEAR(rho + p.z(), 1.0, kExact);  // on the cone, apex at z = 1
      ASSERT_GE(rho, 0.2 - kExact);
      const Vec3 n = Vec3(std::cos(th), std::sin(th), 1.0) * c45;
      const Vec3 e_s = Vec3(-std::cos(th), -std::sin(th), 1.0) * c45;
      ASSERT_LT((t.normal - n).norm(), kExact);
      ASSERT_NEAR(t.k1, c45 / rho, kExact);
      ASSERT_NEAR(t.k2, 0.0, kExact);
      ASSERT_NEAR(std::abs(t.d2.dot(e_s)), 1.0, kExact);
      if (t.has_dcurv) {
        ASSERT_NEAR(t.dcurv[0], 0.0, kDerivative);
        ASSERT_NEAR(t.dcurv[1], 0.5 / (rho * rho) * t.d2.dot(e_s), kDerivative);
        ASSERT_NEAR(t.dcurv[2], 0.0, kDerivative);
        ASSERT_NEAR(t.dcurv[3], 0.0, kDerivative);
      }
    }
    EXPECT_GT(cone, kVertices / 10) << name_of(tess);
    EXPECT_GT(crease, 20) << name_of(tess) << ": the crease circle carries vertices";
  }
}

//! Helicoid (u cos v, u sin v, c v), c = 0.5: k1 = -k2 = c / (u^2 + c^2), normal
//! (c sin v, -c cos v, u) / sqrt(u^2 + c^2), principal directions at 45 degrees to the rulings;
//! k depends on u alone, so C111 = k'(u) (d1 . e_u), C112 = k'(u) (d2 . e_u), C122 = -C111,
//! C222 = -C112, k'(u) = -2 c u / (u^2 + c^2)^2.
TEST(Truth, HelicoidClosedForm) {
  const double c = 0.5;
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::slivers}) {
    const auto g = make(AnalyticSurface::helicoid, tess, kVertices);
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      const double pv = p.z() / c;
      ASSERT_LE(std::abs(pv), kPi + kExact);
      const double u = std::abs(std::cos(pv)) > 0.5 ? p.x() / std::cos(pv) : p.y() / std::sin(pv);
      ASSERT_LE(std::abs(u), 1.0 + kExact);
      const double q = u * u + c * c;
      ASSERT_NEAR(t.k1, c / q, kExact);
      ASSERT_NEAR(t.k2, -c / q, kExact);
      const Vec3 n = Vec3(c * std::sin(pv), -c * std::cos(pv), u) / std::sqrt(q);
      ASSERT_LT((t.normal - n).norm(), kExact);
      const Vec3 e_u(std::cos(pv), std::sin(pv), 0.0);
      ASSERT_NEAR(std::abs(t.d1.dot(e_u)), std::sqrt(0.5), kExact);
      const double dk = -2.0 * c * u / (q * q);
      ASSERT_TRUE(t.has_dcurv);
      ASSERT_NEAR(t.dcurv[0], dk * t.d1.dot(e_u), kDerivative);
      ASSERT_NEAR(t.dcurv[1], dk * t.d2.dot(e_u), kDerivative);
      ASSERT_NEAR(t.dcurv[2], -dk * t.d1.dot(e_u), kDerivative);
      ASSERT_NEAR(t.dcurv[3], -dk * t.d2.dot(e_u), kDerivative);
    }
  }
}

//! Ellipsoid: K = 1 / (a b c h^2)^2... in the classical form K = 1 / (a^2 b^2 c^2 h^4) and
//! H = (a^2 + b^2 + c^2 - |p|^2) / (2 a^2 b^2 c^2 h^3), h^2 = x^2/a^4 + y^2/b^4 + z^2/c^4
//! (convex positive); the principal directions diagonalise II(w1, w2) = w1^T diag(1/a^2, ...) w2 /
//! h.
TEST(Truth, EllipsoidClosedForm) {
  const Vec3 ax(1.5, 1.0, 0.75);
  const Vec3 inv2 = ax.cwiseProduct(ax).cwiseInverse();
  const double abc2 = std::pow(ax.prod(), 2);
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::mixed,
                    Tessellation::slivers}) {
    const auto g = make(AnalyticSurface::ellipsoid, tess, kVertices);
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      ASSERT_NEAR(p.cwiseQuotient(ax).squaredNorm(), 1.0, kExact);
      const double h = p.cwiseProduct(inv2).norm();
      ASSERT_NEAR(t.k1 * t.k2, 1.0 / (abc2 * std::pow(h, 4)), kExact);
      ASSERT_NEAR(0.5 * (t.k1 + t.k2),
                  (ax.squaredNorm() - p.squaredNorm()) / (2 * abc2 * h * h * h), kExact);
      ASSERT_LT((t.normal - p.cwiseProduct(inv2) / h).norm(), kExact);
      auto II = [&](const Vec3& a, const Vec3& b) { return a.dot(inv2.cwiseProduct(b)) / h; };
      ASSERT_NEAR(II(t.d1, t.d1), t.k1, kExact);
      ASSERT_NEAR(II(t.d2, t.d2), t.k2, kExact);
      ASSERT_NEAR(II(t.d1, t.d2), 0.0, kExact);
    }
  }
}

//! has_dcurv is false exactly within 0.05 of the four umbilics (x, 0, z) of the ellipsoid.
TEST(Truth, EllipsoidUmbilicNeighbourhoods) {
  const double a = 1.5, b = 1.0, c = 0.75;
  const double ux = a * std::sqrt((a * a - b * b) / (a * a - c * c));
  const double uz = c * std::sqrt((b * b - c * c) / (a * a - c * c));
  const auto g = make(AnalyticSurface::ellipsoid, Tessellation::irregular, 20000);
  int excluded = 0;
  double gap_at_umbilic = 1.0;  // k1 - k2 closest to the umbilics
  for (int v = 0; v < g.mesh.num_vertices(); ++v) {
    const Vec3& p = g.mesh.positions[v];
    double dist = 1e9;
    for (double sx : {-1.0, 1.0})
      for (double sz : {-1.0, 1.0}) dist = std::min(dist, (p - Vec3(sx * ux, 0, sz * uz)).norm());
    ASSERT_EQ(g.truth[v].has_dcurv, dist >= 0.05) << "distance to an umbilic " << dist;
    if (!g.truth[v].has_dcurv) {
      ++excluded;
      gap_at_umbilic = std::min(gap_at_umbilic, g.truth[v].k1 - g.truth[v].k2);
    }
  }
  EXPECT_GT(excluded, 4);
  EXPECT_LT(gap_at_umbilic, 0.05) << "the excluded points are close to umbilic";
}

//! Box: flat (k = 0, C = 0); a vertex on a side has that side's normal, on an edge or a corner
//! the normalised sum of the sides' normals.
TEST(Truth, BoxClosedForm) {
  const Vec3 half(1.0, 0.75, 0.5);
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::slivers}) {
    const auto g = make(AnalyticSurface::box, tess, kVertices);
    int edges = 0;
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      Vec3 n = Vec3::Zero();
      for (int i = 0; i < 3; ++i)
        if (std::abs(p[i]) == half[i]) n[i] = p[i] > 0 ? 1 : -1;
      ASSERT_GT(n.norm(), 0.0) << "vertex off the box";
      edges += n.squaredNorm() > 1.5;
      ASSERT_LT((t.normal - n.normalized()).norm(), kExact);
      ASSERT_EQ(t.k1, 0.0);
      ASSERT_EQ(t.k2, 0.0);
      for (double x : t.dcurv) ASSERT_EQ(x, 0.0);
      if (n.squaredNorm() > 1.5) {
        ASSERT_FALSE(t.has_dcurv);
      }
    }
    EXPECT_GT(edges, 12 * 10) << name_of(tess);
  }
}

//! Rounded box: with c the nearest point of the inner box, |p - c| = 0.25 and n = (p - c) / 0.25;
//! flat where one coordinate is outside the inner box, a cylinder about the remaining axis
//! (k1 = 4 across, k2 = 0 along the axis) where two are, a sphere (k = 4) where three are.
TEST(Truth, RoundedBoxClosedForm) {
  const double r = 0.25;
  const Vec3 inner = Vec3(1.0, 0.75, 0.5) - Vec3::Constant(r);
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::slivers}) {
    const auto g = make(AnalyticSurface::rounded_box, tess, kVertices);
    std::array<int, 4> pieces{};
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      const Vec3 c = p.cwiseMax(-inner).cwiseMin(inner);
      ASSERT_NEAR((p - c).norm(), r, kExact);
      ASSERT_LT((t.normal - (p - c) / r).norm(), kExact);
      int outside = 0, axis = 0;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(p[i]) > inner[i]) {
          ++outside;
        } else {
          axis = i;
        }
      }
      ++pieces[outside];
      const double k1 = outside >= 2 ? 1 / r : 0.0, k2 = outside == 3 ? 1 / r : 0.0;
      ASSERT_NEAR(t.k1, k1, kExact);
      ASSERT_NEAR(t.k2, k2, kExact);
      if (outside == 2) {
        ASSERT_NEAR(std::abs(t.d2[axis]), 1.0, kExact);
      }
      for (double x : t.dcurv) ASSERT_EQ(x, 0.0);
    }
    EXPECT_EQ(pieces[0], 0);
    EXPECT_GT(pieces[1], 0);
    EXPECT_GT(pieces[2], 0);
    EXPECT_GT(pieces[3], 0);
  }
}

struct Height {
  double f, fx, fy, fxx, fxy, fyy;
};
Height monkey(double x, double y) {
  return {x * x * x - 3 * x * y * y, 3 * x * x - 3 * y * y, -6 * x * y, 6 * x, -6 * y, -6 * x};
}
Height bump(double x, double y) {
  const double s2 = 0.0625, f = std::exp(-(x * x + y * y) / (2 * s2));
  return {f,
          -x / s2 * f,
          -y / s2 * f,
          (x * x / s2 - 1) / s2 * f,
          x * y / (s2 * s2) * f,
          (y * y / s2 - 1) / s2 * f};
}

//! Graphs: K = (fxx fyy - fxy^2) / W^4, H = -[(1 + fy^2) fxx - 2 fx fy fxy + (1 + fx^2) fyy] /
//! (2 W^3) (convex toward +z positive), normal (-fx, -fy, 1) / W, and II(w1, w2) =
//! -(w1_xy^T Hess w2_xy) / W diagonal in (d1, d2).
void check_graph(AnalyticSurface s, Height (*height)(double, double), double radius_limit) {
  for (auto tess : {Tessellation::regular, Tessellation::irregular, Tessellation::mixed,
                    Tessellation::slivers}) {
    if (tess == Tessellation::mixed && s != AnalyticSurface::monkey_saddle) continue;
    const auto g = make(s, tess, kVertices);
    double worst = 0.0, scale = 1.0;
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      if (radius_limit > 0) {
        ASSERT_LE(std::hypot(p.x(), p.y()), radius_limit + kExact);
      }
      const Height h = height(p.x(), p.y());
      ASSERT_NEAR(p.z(), h.f, kExact);
      const double W = std::sqrt(1 + h.fx * h.fx + h.fy * h.fy);
      const double K = (h.fxx * h.fyy - h.fxy * h.fxy) / std::pow(W, 4);
      const double H =
          -((1 + h.fy * h.fy) * h.fxx - 2 * h.fx * h.fy * h.fxy + (1 + h.fx * h.fx) * h.fyy) /
          (2 * W * W * W);
      auto II = [&](const Vec3& a, const Vec3& b) {
        return -(a.x() * (h.fxx * b.x() + h.fxy * b.y()) +
                 a.y() * (h.fxy * b.x() + h.fyy * b.y())) /
               W;
      };
      scale = std::max(scale, std::abs(t.k1) + std::abs(t.k2));
      worst =
          std::max({worst, std::abs(t.k1 * t.k2 - K), std::abs(0.5 * (t.k1 + t.k2) - H),
                    (t.normal - Vec3(-h.fx, -h.fy, 1) / W).norm(), std::abs(II(t.d1, t.d1) - t.k1),
                    std::abs(II(t.d2, t.d2) - t.k2), std::abs(II(t.d1, t.d2))});
    }
    EXPECT_LT(worst, kExact * scale * scale) << name_of(s) << "/" << name_of(tess);
  }
}

TEST(Truth, MonkeySaddleClosedForm) { check_graph(AnalyticSurface::monkey_saddle, monkey, 1.0); }
TEST(Truth, GaussianBumpClosedForm) {
  check_graph(AnalyticSurface::gaussian_bump, bump, -1.0);
  const auto g = make(AnalyticSurface::gaussian_bump, Tessellation::regular, 2601);  // 51 x 51
  for (int v = 0; v < g.mesh.num_vertices(); ++v)
    if (g.mesh.positions[v].head<2>().norm() < 1e-12) {
      EXPECT_NEAR(g.truth[v].k1, 16.0, kExact);  // 1 / s^2 on top
      EXPECT_NEAR(g.truth[v].k2, 16.0, kExact);
      return;
    }
  ADD_FAILURE() << "no vertex on the top of the bump";
}

//! The derivative tensor predicts the change of k1 and k2 along every mesh edge (p, q):
//! k(q) - k(p) = 1/2 (grad k(p) + grad k(q)) . (q - p) + O(|q - p|^3), with grad k1 = a d1 + b d2,
//! grad k2 = c d1 + d d2. Checked on every surface (edges with both ends has_dcurv), two
//! resolutions: the residual is small against the change and shrinks like h^2 relative to it.
constexpr double kEdgeResidualAt4k = 0.2;
constexpr double kEdgeResidualShrink = 0.4;  // h^2 predicts 0.25 for 4x the vertices
TEST(Truth, DerivativeTensorPredictsCurvatureChangeAlongEdges) {
  for (auto s : {AnalyticSurface::ellipsoid, AnalyticSurface::torus, AnalyticSurface::helicoid,
                 AnalyticSurface::monkey_saddle, AnalyticSurface::cylinder_cone,
                 AnalyticSurface::gaussian_bump}) {
    double ratio[2];
    const int sizes[2] = {4000, 16000};
    for (int r = 0; r < 2; ++r) {
      const auto g = make(s, Tessellation::regular, sizes[r]);
      double residual = 0.0, change = 0.0;  // sums of squares
      for (const auto& [p, q] : unique_edges(g.mesh)) {
        const auto &tp = g.truth[p], &tq = g.truth[q];
        if (!tp.has_dcurv || !tq.has_dcurv) continue;
        const Vec3 e = g.mesh.positions[q] - g.mesh.positions[p];
        const Vec3 g1p = tp.dcurv[0] * tp.d1 + tp.dcurv[1] * tp.d2;
        const Vec3 g1q = tq.dcurv[0] * tq.d1 + tq.dcurv[1] * tq.d2;
        const Vec3 g2p = tp.dcurv[2] * tp.d1 + tp.dcurv[3] * tp.d2;
        const Vec3 g2q = tq.dcurv[2] * tq.d1 + tq.dcurv[3] * tq.d2;
        const double r1 = tq.k1 - tp.k1 - 0.5 * (g1p + g1q).dot(e);
        const double r2 = tq.k2 - tp.k2 - 0.5 * (g2p + g2q).dot(e);
        residual += r1 * r1 + r2 * r2;
        change += std::pow(tq.k1 - tp.k1, 2) + std::pow(tq.k2 - tp.k2, 2);
      }
      ASSERT_GT(change, 0.0) << name_of(s);
      ratio[r] = std::sqrt(residual / change);
    }
    // A wrong tensor (a sign, a swapped component) leaves a residual of the order of the change
    // itself, at every resolution; the exact one leaves O((h / feature size)^2): below 0.2 at 4k
    // vertices even on the bump (feature size s = 0.25), and 4x smaller at 4x the vertices.
    EXPECT_LT(ratio[0], kEdgeResidualAt4k) << name_of(s);
    EXPECT_LT(ratio[1], kEdgeResidualShrink * ratio[0]) << name_of(s) << ": O(h^2) convergence";
    std::printf(
        "[ measure  ] %-14s rms residual / rms change of k along edges: %.2e (4k) %.2e (16k)\n",
        std::string(name_of(s)).c_str(), ratio[0], ratio[1]);
  }
}

}  // namespace
}  // namespace curv::test
