// Per-vertex view-dependent fields (kr_s, D) against closed forms on the torus, and rtsc's
// feature-size rule.
#include "curv/core/error.h"
#include "render/render_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace curv::test {
namespace {

using render::VertexView;

// Torus X(p, t) = ((R + r cos t) cos p, (R + r cos t) sin p, r sin t) and its derivatives.
struct TorusPoint {
  Vec3 x, xp, xt, xpp, xpt, xtt, n;
};
TorusPoint torus_at(double p, double t) {
  const double R = kTorusR, r = kTorusr, w = R + r * std::cos(t);
  const double cp = std::cos(p), sp = std::sin(p), ct = std::cos(t), st = std::sin(t);
  TorusPoint q;
  q.x = Vec3(w * cp, w * sp, r * st);
  q.xp = Vec3(-w * sp, w * cp, 0.0);
  q.xt = Vec3(-r * st * cp, -r * st * sp, r * ct);
  q.xpp = Vec3(-w * cp, -w * sp, 0.0);
  q.xpt = Vec3(r * st * sp, -r * st * cp, 0.0);
  q.xtt = Vec3(-r * ct * cp, -r * ct * sp, -r * st);
  q.n = Vec3(ct * cp, ct * sp, st);  // outward
  return q;
}

// Closed forms computed from the parametrisation alone (fundamental forms, no principal frame):
// the radial curvature kappa_n(w) = II(w, w) / I(w, w) for the unit projected view direction w,
// and its derivative along w with the camera fixed (central differences on the exact surface).
struct Closed {
  double kr_s, D, ndotv;
};
double radial_curvature(double p, double t, const Vec3& eye, Vec3* w_out = nullptr,
                        double* sin_theta = nullptr, double* ndotv = nullptr) {
  const TorusPoint q = torus_at(p, t);
  const Vec3 v = (eye - q.x).normalized();
  const Vec3 wt = v - v.dot(q.n) * q.n;
  const Vec3 w = wt.normalized();
  const double E = q.xp.squaredNorm(), G = q.xt.squaredNorm();  // F = 0
  const double L = -q.n.dot(q.xpp), M = -q.n.dot(q.xpt), N = -q.n.dot(q.xtt);
  const double dp = w.dot(q.xp) / E, dt = w.dot(q.xt) / G;
  if (w_out) *w_out = Vec3(dp, dt, 0.0);
  if (sin_theta) *sin_theta = wt.norm();
  if (ndotv) *ndotv = v.dot(q.n);
  return (L * dp * dp + 2 * M * dp * dt + N * dt * dt) / (E * dp * dp + G * dt * dt);
}
Closed closed_form(double p, double t, const Vec3& eye) {
  Vec3 dir;
  double st = 0, nv = 0;
  const double k = radial_curvature(p, t, eye, &dir, &st, &nv);
  // (dp, dt) moves along w at unit speed; 5-point stencil (truncation ~ h^4, rounding ~ eps / h).
  const double h = 2e-5;
  const auto at = [&](double s) { return radial_curvature(p + s * dir.x(), t + s * dir.y(), eye); };
  const double dk = (at(-2 * h) - 8 * at(-h) + 8 * at(h) - at(2 * h)) / (12 * h);
  return {k * st * st, st * dk, nv};
}

void params_of(const Vec3& x, double& p, double& t) {
  p = std::atan2(x.y(), x.x());
  t = std::atan2(x.z(), std::hypot(x.x(), x.y()) - kTorusR);
}

const Vec3 kEyes[] = {Vec3(3.0, -20.0, 9.0), Vec3(-5.0, 2.0, 3.5), Vec3(0.5, 0.3, 12.0)};

TEST(RenderFields, TruthTorusFieldsMatchClosedForms) {
  // Exact curvature, frames and derivative tensor (ground truth) through vertex_view(), against
  // the radial curvature of the parametrisation and its numerical derivative along w.
  const GeneratedSurface g = generate(AnalyticSurface::torus, 4000);
  constexpr double kKrTol = 1e-9;  // same quantity, two exact routes: rounding only
  constexpr double kDTol = 1e-7;   // 5-point differences with h = 2e-5
  int checked = 0;
  for (const Vec3& eye : kEyes) {
    for (size_t i = 0; i < g.truth.size(); ++i) {
      const TruthVertex& tv = g.truth[i];
      ASSERT_TRUE(tv.has_dcurv);
      VertexCurvature c;
      c.k1 = tv.k1, c.k2 = tv.k2, c.d1 = tv.d1, c.d2 = tv.d2, c.dcurv = tv.dcurv;
      const VertexView vv = render::vertex_view(g.mesh.positions[i], tv.normal, c, eye);
      double p, t;
      params_of(g.mesh.positions[i], p, t);
      const Closed cf = closed_form(p, t, eye);
      // Where the view is nearly along the normal w turns fast and differences lose accuracy.
      if (1.0 - cf.ndotv * cf.ndotv < 1e-4) continue;
      EXPECT_NEAR(vv.ndotv, cf.ndotv, 1e-12);
      EXPECT_NEAR(vv.kr, cf.kr_s, kKrTol) << "vertex " << i;
      EXPECT_NEAR(vv.D, cf.D, kDTol) << "vertex " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(RenderFields, TorusSeenAlongItsAxisHasConstantRadialCurvature) {
  // Seen along its axis, w is the tube direction d1 at every point and kr = k1 = 1 is constant
  // along it: D = 0 from the formula (C111 = 0, tau = 0) and from the closed form.
  const Vec3 eye(0.0, 0.0, 12.0);
  const Closed cf = closed_form(0.4, 1.1, eye);
  EXPECT_NEAR(cf.kr_s / (1.0 - cf.ndotv * cf.ndotv), 1.0, 1e-9);
  VertexCurvature c;
  const TorusPoint q = torus_at(0.4, 1.1);
  c.k1 = 1.0;
  c.k2 = std::cos(1.1) / (kTorusR + std::cos(1.1));
  c.d1 = q.xt.normalized();
  c.d2 = q.n.cross(c.d1);
  c.dcurv = {0.0, 0.0, -kTorusR * std::sin(1.1) / std::pow(kTorusR + std::cos(1.1), 2), 0.0};
  const VertexView vv = render::vertex_view(q.x, q.n, c, eye);
  EXPECT_NEAR(vv.D, cf.D, 1e-7);
  EXPECT_NEAR(vv.D, 0.0, 1e-12);  // along d1: C111 = 0 and tau = 0 (and indeed D_w kr = 0)
}

TEST(RenderFields, RusinkiewiczTorusFieldsNearTruth) {
  // The estimated kr_s and D against the truth on a clean 20K-vertex regular torus. Tolerances:
  // Rusinkiewicz's error at this resolution (k1 = 1 sets the scale of kr; the derivative
  // tensor's largest entry is 4/9): about twice the worst of the three views measured here
  // (kr: median 7e-5, p90 2.7e-4; D: median 1.6e-4, p90 7.5e-4).
  const GeneratedSurface g = generate(AnalyticSurface::torus, 20000);
  const Scene est = estimated_scene(g.mesh);
  constexpr double kKrMedianTol = 1.5e-4, kKrP90Tol = 5.5e-4;
  constexpr double kDMedianTol = 3.5e-4, kDP90Tol = 1.5e-3;
  for (const Vec3& eye : kEyes) {
    std::vector<double> ekr, ed;
    for (size_t i = 0; i < g.truth.size(); ++i) {
      const TruthVertex& tv = g.truth[i];
      VertexCurvature c;
      c.k1 = tv.k1, c.k2 = tv.k2, c.d1 = tv.d1, c.d2 = tv.d2, c.dcurv = tv.dcurv;
      const VertexView t = render::vertex_view(g.mesh.positions[i], tv.normal, c, eye);
      const VertexView e =
          render::vertex_view(g.mesh.positions[i], est.normals[i], est.field.vertices[i], eye);
      if (1.0 - t.ndotv * t.ndotv < 1e-4) continue;
      ekr.push_back(std::abs(e.kr - t.kr));
      ed.push_back(std::abs(e.D - t.D));
    }
    const auto pct = [](std::vector<double> v, double q) {
      const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1));
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
      return v[k];
    };
    EXPECT_LT(pct(ekr, 0.5), kKrMedianTol);
    EXPECT_LT(pct(ekr, 0.9), kKrP90Tol);
    EXPECT_LT(pct(ed, 0.5), kDMedianTol);
    EXPECT_LT(pct(ed, 0.9), kDP90Tol);
    std::printf("eye (%g,%g,%g): |dkr| median %.2e p90 %.2e, |dD| median %.2e p90 %.2e\n", eye.x(),
                eye.y(), eye.z(), pct(ekr, 0.5), pct(ekr, 0.9), pct(ed, 0.5), pct(ed, 0.9));
  }
}

TEST(RenderFields, ViewFieldsMarkUnusableVertices) {
  std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  std::vector<Vec3> nrm = {Vec3(0, 0, 1), Vec3::Zero(), Vec3(0, 0, 1)};
  CurvatureField f;
  f.vertices.resize(3);
  for (auto& v : f.vertices) v.d1 = Vec3(1, 0, 0), v.d2 = Vec3(0, 1, 0), v.k1 = 1, v.k2 = 1;
  f.vertices[2].status = VertexStatus::too_few_samples;
  const auto vf = render::view_fields(pos, nrm, f, Vec3(0.2, 0.1, 5.0), 1);
  EXPECT_EQ(vf.valid, (std::vector<std::uint8_t>{1, 0, 0}));
  EXPECT_GT(vf.ndotv[0], 0.98);
  EXPECT_EQ(vf.ndotv[1], 0.0);
  EXPECT_GT(vf.ndotv[2], 0.98);  // n.v needs only the normal
  EXPECT_THROW(render::view_fields(pos, {}, f, Vec3(0, 0, 5)), UsageError);
}

TEST(RenderFields, FeatureSizeFollowsRtscRule) {
  const render::BoundingSphere unit{Vec3::Zero(), 1.0};
  // Unit sphere: |k| = 1 everywhere: 0.01 / 1, below the cap 0.05.
  CurvatureField sphere;
  sphere.vertices.resize(1000);
  for (auto& v : sphere.vertices) v.k1 = v.k2 = 1.0;
  EXPECT_DOUBLE_EQ(render::feature_size(sphere, unit), 0.01);
  // Scale covariance: curvature / 10, radius x 10 -> fs x 10.
  for (auto& v : sphere.vertices) v.k1 = v.k2 = 0.1;
  EXPECT_NEAR(render::feature_size(sphere, {Vec3::Zero(), 10.0}), 0.1, 1e-15);
  // A plane (k = 0): the cap.
  CurvatureField plane;
  plane.vertices.resize(50);
  EXPECT_DOUBLE_EQ(render::feature_size(plane, {Vec3::Zero(), 2.0}), 0.1);
  // |k| = i / n over n = 2000 vertices: the sampled 10th percentile of 1000 values near 0.1.
  CurvatureField ramp;
  const int n = 2000;
  ramp.vertices.resize(n);
  for (int i = 0; i < n; ++i)
    ramp.vertices[i].k1 = ramp.vertices[i].k2 = -static_cast<double>(i) / n;
  // Recompute the rtsc sample by hand: LCG from 0, index = x mod n, 500 draws, two values each.
  std::vector<double> s;
  std::uint32_t x = 0;
  for (int i = 0; i < 500; ++i) {
    x = 1664525u * x + 1013904223u;
    s.push_back(static_cast<double>(x % n) / n);
    s.push_back(static_cast<double>(x % n) / n);
  }
  std::sort(s.begin(), s.end());
  EXPECT_DOUBLE_EQ(render::feature_size(ramp, {Vec3::Zero(), 100.0}), 0.01 / s[100]);
  EXPECT_NEAR(s[100], 0.1, 0.03);  // the sample is representative
  EXPECT_THROW(render::feature_size(ramp, {Vec3::Zero(), 0.0}), UsageError);
}

}  // namespace
}  // namespace curv::test
