#include "curv/surfaces/analytic.h"

#include "curv/core/curvature.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace curv::detail {

namespace {

constexpr double kPi = std::numbers::pi;

//! A point of a parametric surface X(u, v) with its first and second derivatives.
struct Derivs {
  Vec3 x, xu, xv, xuu, xuv, xvv;
};

//! Geometry from the fundamental forms. Every parametrisation here is right-handed: X_u x X_v
//! points outward. The second fundamental form in this project's sign (dn = S dp, convex
//! positive) is b_ij = -n . X_ij.
SurfacePoint from_derivs(const Derivs& d) {
  SurfacePoint sp;
  sp.position = d.x;
  const Vec3 n = d.xu.cross(d.xv).normalized();
  const double E = d.xu.dot(d.xu), F = d.xu.dot(d.xv), G = d.xv.dot(d.xv);
  const double L = -n.dot(d.xuu), M = -n.dot(d.xuv), N = -n.dot(d.xvv);
  const double det = E * G - F * F;
  const Vec3 e1 = d.xu.normalized();
  const Vec3 e2 = n.cross(e1);
  // Parameter-space coordinates of a tangent vector e: solve I c = (X_u . e, X_v . e).
  auto coef = [&](const Vec3& e) {
    const double p = d.xu.dot(e), r = d.xv.dot(e);
    return Eigen::Vector2d((G * p - F * r) / det, (E * r - F * p) / det);
  };
  const Eigen::Vector2d c1 = coef(e1), c2 = coef(e2);
  auto b = [&](const Eigen::Vector2d& s, const Eigen::Vector2d& t) {
    return s.x() * (L * t.x() + M * t.y()) + s.y() * (M * t.x() + N * t.y());
  };
  VertexCurvature vc;
  set_principal_from_tensor(b(c1, c1), b(c1, c2), b(c2, c2), e1, e2, n, vc);
  sp.normal = n;
  sp.k1 = vc.k1;
  sp.k2 = vc.k2;
  sp.d1 = vc.d1;
  sp.d2 = vc.d2;
  return sp;
}

class Parametric : public AnalyticModel {
 public:
  Vec3 position(const Param& q) const override { return derivs(q[0], q[1]).x; }
  SurfacePoint evaluate(const Param& q) const override { return from_derivs(derivs(q[0], q[1])); }
  double area_element(const Param& q) const override {
    const Derivs d = derivs(q[0], q[1]);
    return d.xu.cross(d.xv).norm();
  }
  //! The parameter line q + t c with X_u c_u + X_v c_v = tangent.
  Param step(const Param& q, const Vec3& tangent, double t) const override {
    const Derivs d = derivs(q[0], q[1]);
    const double E = d.xu.dot(d.xu), F = d.xu.dot(d.xv), G = d.xv.dot(d.xv);
    const double det = E * G - F * F;
    const double p = d.xu.dot(tangent), r = d.xv.dot(tangent);
    return Param(q[0] + t * (G * p - F * r) / det, q[1] + t * (E * r - F * p) / det, 0.0);
  }
  Param chart_offset(const Param& from, const Param& to) const override {
    const Eigen::Vector2d period = periods();
    Param d = to - from;
    for (int i = 0; i < 2; ++i)
      if (period[i] > 0.0) d[i] -= period[i] * std::round(d[i] / period[i]);
    return d;
  }

 protected:
  virtual Derivs derivs(double u, double v) const = 0;
  //! Periods of (u, v), 0 where the parameter is not periodic.
  virtual Eigen::Vector2d periods() const { return Eigen::Vector2d::Zero(); }
};

//! (p, t) -> ((R + r cos t) cos p, (R + r cos t) sin p, r sin t).
class Torus final : public Parametric {
 protected:
  Derivs derivs(double p, double t) const override {
    const double R = kTorusR, r = kTorusr;
    const double cp = std::cos(p), sp = std::sin(p), ct = std::cos(t), st = std::sin(t);
    const double w = R + r * ct;
    Derivs d;
    d.x = Vec3(w * cp, w * sp, r * st);
    d.xu = Vec3(-w * sp, w * cp, 0.0);
    d.xv = Vec3(-r * st * cp, -r * st * sp, r * ct);
    d.xuu = Vec3(-w * cp, -w * sp, 0.0);
    d.xuv = Vec3(r * st * sp, -r * st * cp, 0.0);
    d.xvv = Vec3(-r * ct * cp, -r * ct * sp, -r * st);
    return d;
  }
  Eigen::Vector2d periods() const override { return {2.0 * kPi, 2.0 * kPi}; }
};

//! (theta, z) -> (cos theta, sin theta, z), z in [-2, 2].
class Cylinder final : public Parametric {
 public:
  double boundary_distance(const Param& q) const override {
    return std::max(0.0, kCylinderHalfHeight - std::abs(q[1]));
  }

 protected:
  Derivs derivs(double th, double z) const override {
    const double c = std::cos(th), s = std::sin(th);
    Derivs d;
    d.x = Vec3(c, s, z);
    d.xu = Vec3(-s, c, 0.0);
    d.xv = Vec3(0.0, 0.0, 1.0);
    d.xuu = Vec3(-c, -s, 0.0);
    d.xuv = Vec3::Zero();
    d.xvv = Vec3::Zero();
    return d;
  }
  Eigen::Vector2d periods() const override { return {2.0 * kPi, 0.0}; }
};

//! (theta, s) -> (rho(s) cos theta, rho(s) sin theta, z(s)), s the profile's arc length:
//! the cylinder for s <= 0 (the crease circle s = 0 takes the cylinder's values), the cone above.
class CylinderCone final : public Parametric {
 public:
  double boundary_distance(const Param& q) const override {
    return std::max(0.0, std::min(q[1] - kConeSMin, kConeSMax - q[1]));
  }
  double crease_distance(const Param& q) const override { return std::abs(q[1]); }

 protected:
  Derivs derivs(double th, double s) const override {
    const double c = std::cos(th), sn = std::sin(th);
    double rho = 1.0, drho = 0.0, z = s, dz = 1.0;
    if (s > 0.0) {
      rho = cone_radius(s);
      drho = -kConeSinAlpha;
      dz = std::sqrt(1.0 - kConeSinAlpha * kConeSinAlpha);
      z = s * dz;
    }
    Derivs d;
    d.x = Vec3(rho * c, rho * sn, z);
    d.xu = Vec3(-rho * sn, rho * c, 0.0);
    d.xv = Vec3(drho * c, drho * sn, dz);
    d.xuu = Vec3(-rho * c, -rho * sn, 0.0);
    d.xuv = Vec3(-drho * sn, drho * c, 0.0);
    d.xvv = Vec3::Zero();  // straight profile lines
    return d;
  }
  Eigen::Vector2d periods() const override { return {2.0 * kPi, 0.0}; }
};

//! (u, v) -> (u cos v, u sin v, c v), u in [-1, 1], v in [-pi, pi]; normal X_u x X_v.
class Helicoid final : public Parametric {
 public:
  double boundary_distance(const Param& q) const override {
    // |X_u| = 1 and X_u . X_v = 0: the distance to the helices u = +-1 is 1 - |u|; the distance
    // to the rulings v = +-pi is at least c (pi - |v|) (their z differs by that much).
    return std::max(0.0, std::min(1.0 - std::abs(q[0]), kHelicoidPitch * (kPi - std::abs(q[1]))));
  }

 protected:
  Derivs derivs(double u, double v) const override {
    const double c = std::cos(v), s = std::sin(v);
    Derivs d;
    d.x = Vec3(u * c, u * s, kHelicoidPitch * v);
    d.xu = Vec3(c, s, 0.0);
    d.xv = Vec3(-u * s, u * c, kHelicoidPitch);
    d.xuu = Vec3::Zero();
    d.xuv = Vec3(-s, c, 0.0);
    d.xvv = Vec3(-u * c, -u * s, 0.0);
    return d;
  }
};

//! Height function value and derivatives up to order 2.
struct Height {
  double f, fx, fy, fxx, fxy, fyy;
};

//! Graph (x, y, f(x, y)); the outward side is +z.
class Graph : public Parametric {
 protected:
  virtual Height height(double x, double y) const = 0;
  Derivs derivs(double x, double y) const override {
    const Height h = height(x, y);
    Derivs d;
    d.x = Vec3(x, y, h.f);
    d.xu = Vec3(1.0, 0.0, h.fx);
    d.xv = Vec3(0.0, 1.0, h.fy);
    d.xuu = Vec3(0.0, 0.0, h.fxx);
    d.xuv = Vec3(0.0, 0.0, h.fxy);
    d.xvv = Vec3(0.0, 0.0, h.fyy);
    return d;
  }
};

//! z = x^3 - 3 x y^2 on the unit disc. The origin is a flat umbilic (k1 = -k2 = 6 rho nearby).
class MonkeySaddle final : public Graph {
 public:
  double boundary_distance(const Param& q) const override {
    return std::max(0.0, 1.0 - std::hypot(q[0], q[1]));  // the graph's distances are longer
  }
  bool derivative_defined(const Param& q) const override {
    return std::hypot(q[0], q[1]) >= kUmbilicRadius;
  }

 protected:
  Height height(double x, double y) const override {
    return {x * x * x - 3.0 * x * y * y,
            3.0 * x * x - 3.0 * y * y,
            -6.0 * x * y,
            6.0 * x,
            -6.0 * y,
            -6.0 * x};
  }
};

//! z = exp(-rho^2 / (2 s^2)) on [-1, 1]^2. The top is umbilic, but both principal curvatures are
//! smooth functions there (k1 the parallel's, k2 the meridian's), so the derivative is defined
//! everywhere (and zero at the top).
class GaussianBump final : public Graph {
 public:
  double boundary_distance(const Param& q) const override {
    return std::max(0.0, std::min(1.0 - std::abs(q[0]), 1.0 - std::abs(q[1])));
  }

 protected:
  Height height(double x, double y) const override {
    const double s2 = kBumpSigma * kBumpSigma;
    const double f = std::exp(-(x * x + y * y) / (2.0 * s2));
    return {f,
            -x / s2 * f,
            -y / s2 * f,
            (x * x / (s2 * s2) - 1.0 / s2) * f,
            x * y / (s2 * s2) * f,
            (y * y / (s2 * s2) - 1.0 / s2) * f};
  }
};

//! x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 as a level set; the parameter is the point itself.
class Ellipsoid final : public AnalyticModel {
 public:
  Ellipsoid(double a, double b, double c) : axes_(a, b, c) {
    if (a != b || b != c) {
      // Umbilics of a > b > c: in the xz plane at x = +-a sqrt((a^2 - b^2) / (a^2 - c^2)),
      // z = +-c sqrt((b^2 - c^2) / (a^2 - c^2)).
      const double x = a * std::sqrt((a * a - b * b) / (a * a - c * c));
      const double z = c * std::sqrt((b * b - c * c) / (a * a - c * c));
      umbilics_ = {Vec3(x, 0, z), Vec3(x, 0, -z), Vec3(-x, 0, z), Vec3(-x, 0, -z)};
      sphere_ = false;
    }
  }
  Vec3 position(const Param& q) const override { return q; }
  SurfacePoint evaluate(const Param& q) const override {
    const Vec3 h = (2.0 * axes_.cwiseProduct(axes_).cwiseInverse());  // Hessian diagonal
    const Vec3 g = h.cwiseProduct(q);                                 // gradient
    const double gn = g.norm();
    const Vec3 n = g / gn;
    Vec3 u, v;
    tangent_frame(n, u, v);
    auto form = [&](const Vec3& s, const Vec3& t) { return s.dot(h.cwiseProduct(t)) / gn; };
    VertexCurvature vc;
    set_principal_from_tensor(form(u, u), form(u, v), form(v, v), u, v, n, vc);
    SurfacePoint sp;
    sp.position = q;
    sp.normal = n;
    sp.k1 = vc.k1;
    sp.k2 = vc.k2;
    sp.d1 = vc.d1;
    sp.d2 = vc.d2;
    return sp;
  }
  //! Radial projection of q + t tangent back onto the surface (its differential is the identity on
  //! tangent vectors).
  Param step(const Param& q, const Vec3& tangent, double t) const override {
    return on_surface(q + t * tangent);
  }
  Param on_surface(const Param& q) const override {
    return q / std::sqrt(q.cwiseQuotient(axes_).squaredNorm());
  }
  bool derivative_defined(const Param& q) const override {
    for (const auto& p : umbilics_)
      if ((q - p).norm() < kUmbilicRadius) return false;
    return true;
  }
  bool zero_derivative() const override { return sphere_; }

 private:
  Vec3 axes_;
  std::vector<Vec3> umbilics_;
  bool sphere_ = true;
};

//! Axis-aligned box; the parameter is the point. Flat everywhere (C = 0); the edges are creases.
class Box final : public AnalyticModel {
 public:
  Vec3 position(const Param& q) const override { return q; }
  SurfacePoint evaluate(const Param& q) const override {
    Vec3 n = Vec3::Zero();  // mean of the normals of the sides the point lies on
    for (int i = 0; i < 3; ++i)
      if (std::abs(q[i]) >= kBoxHalf[i] * (1 - 1e-12)) n[i] = q[i] > 0 ? 1.0 : -1.0;
    n.normalize();
    SurfacePoint sp;
    sp.position = q;
    sp.normal = n;
    tangent_frame(n, sp.d1, sp.d2);
    return sp;
  }
  Param step(const Param& q, const Vec3& tangent, double t) const override {
    return q + t * tangent;
  }
  double crease_distance(const Param& q) const override {
    int on = 0;
    double d = kInfinity;
    for (int i = 0; i < 3; ++i) {
      const double gap = kBoxHalf[i] - std::abs(q[i]);
      if (gap <= kBoxHalf[i] * 1e-12)
        ++on;
      else
        d = std::min(d, gap);
    }
    return on >= 2 ? 0.0 : d;
  }
  bool zero_derivative() const override { return true; }
};

//! The box with rounded edges; the parameter is a point of the sharp box, moved onto the rounded
//! surface by round_box_point. Each piece has a parallel second fundamental form (C = 0).
class RoundedBox final : public AnalyticModel {
 public:
  Vec3 position(const Param& q) const override { return round_box_point(q); }
  SurfacePoint evaluate(const Param& q) const override {
    const Vec3 p = round_box_point(q);
    const Vec3 inner = kBoxHalf - Vec3::Constant(kRoundRadius);
    const Vec3 c = p.cwiseMax(-inner).cwiseMin(inner);
    const Vec3 n = (p - c).normalized();
    int clamped = 0, axis = 0;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(p[i]) > inner[i])
        ++clamped;
      else
        axis = i;
    }
    SurfacePoint sp;
    sp.position = p;
    sp.normal = n;
    if (clamped == 2) {  // quarter cylinder along `axis`: k1 = 1/radius across it
      sp.k1 = 1.0 / kRoundRadius;
      sp.d2 = Vec3::Unit(axis);
      sp.d1 = sp.d2.cross(n);
    } else {
      if (clamped == 3) sp.k1 = sp.k2 = 1.0 / kRoundRadius;
      tangent_frame(n, sp.d1, sp.d2);
    }
    return sp;
  }
  Param step(const Param& q, const Vec3& tangent, double t) const override {
    return q + t * tangent;
  }
  //! Distance along the surface to the nearest seam: across a cylinder or sphere piece
  //! radius x asin(|n_i|) to where n_i vanishes; along a flat side or a cylinder's axis the gap
  //! to the inner box.
  double crease_distance(const Param& q) const override {
    const Vec3 p = round_box_point(q);
    const Vec3 inner = kBoxHalf - Vec3::Constant(kRoundRadius);
    const Vec3 c = p.cwiseMax(-inner).cwiseMin(inner);
    const Vec3 n = (p - c).normalized();
    int clamped = 0;
    for (int i = 0; i < 3; ++i) clamped += std::abs(p[i]) > inner[i];
    double d = kInfinity;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(p[i]) > inner[i]) {
        if (clamped >= 2) d = std::min(d, kRoundRadius * std::asin(std::min(1.0, std::abs(n[i]))));
      } else {
        d = std::min(d, inner[i] - std::abs(p[i]));
      }
    }
    return d;
  }
  bool zero_derivative() const override { return true; }
};

}  // namespace

Vec3 round_box_point(const Vec3& q) {
  const Vec3 inner = kBoxHalf - Vec3::Constant(kRoundRadius);
  const Vec3 c = q.cwiseMax(-inner).cwiseMin(inner);
  return c + kRoundRadius * (q - c).normalized();
}

int rounded_box_piece(const Vec3& p) {
  const Vec3 inner = kBoxHalf - Vec3::Constant(kRoundRadius);
  int clamped = 0, free_axis = 0, side_axis = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(p[i]) > inner[i]) {
      ++clamped;
      side_axis = i;
    } else {
      free_axis = i;
    }
  }
  if (clamped <= 1) return 2 * side_axis + (p[side_axis] < 0 ? 1 : 0);  // (0: a point inside)
  if (clamped == 2) {
    const int a = free_axis, b = (a + 1) % 3, c = (a + 2) % 3;
    const int first = std::min(b, c), second = std::max(b, c);
    return 6 + 4 * a + 2 * (p[first] > 0 ? 1 : 0) + (p[second] > 0 ? 1 : 0);
  }
  return 18 + 4 * (p.x() > 0 ? 1 : 0) + 2 * (p.y() > 0 ? 1 : 0) + (p.z() > 0 ? 1 : 0);
}

double torus_conformal(double t) {
  const double R = kTorusR, r = kTorusr;
  const double k = std::sqrt(R * R - r * r);
  return 2.0 * r / k * std::atan(std::sqrt((R - r) / (R + r)) * std::tan(0.5 * t));
}

double torus_conformal_period() {
  return 2.0 * kPi * kTorusr / std::sqrt(kTorusR * kTorusR - kTorusr * kTorusr);
}

double cone_radius(double s) { return s <= 0.0 ? 1.0 : 1.0 - s * kConeSinAlpha; }

double cone_conformal(double s) {
  return s <= 0.0 ? s : -std::log(1.0 - s * kConeSinAlpha) / kConeSinAlpha;
}

std::unique_ptr<AnalyticModel> make_model(AnalyticSurface surface) {
  switch (surface) {
    case AnalyticSurface::sphere: return std::make_unique<Ellipsoid>(1.0, 1.0, 1.0);
    case AnalyticSurface::ellipsoid:
      return std::make_unique<Ellipsoid>(kEllipsoidA, kEllipsoidB, kEllipsoidC);
    case AnalyticSurface::torus: return std::make_unique<Torus>();
    case AnalyticSurface::cylinder: return std::make_unique<Cylinder>();
    case AnalyticSurface::helicoid: return std::make_unique<Helicoid>();
    case AnalyticSurface::monkey_saddle: return std::make_unique<MonkeySaddle>();
    case AnalyticSurface::cylinder_cone: return std::make_unique<CylinderCone>();
    case AnalyticSurface::gaussian_bump: return std::make_unique<GaussianBump>();
    case AnalyticSurface::box: return std::make_unique<Box>();
    case AnalyticSurface::rounded_box: return std::make_unique<RoundedBox>();
  }
  return nullptr;
}

TruthVertex truth_at(const AnalyticModel& model, const Param& q, bool want_derivative) {
  const SurfacePoint sp = model.evaluate(q);
  TruthVertex tv;
  tv.k1 = sp.k1;
  tv.k2 = sp.k2;
  tv.normal = sp.normal;
  tv.d1 = sp.d1;
  tv.d2 = sp.d2;
  if (model.zero_derivative()) {
    tv.has_dcurv = true;
  } else if (want_derivative && model.derivative_defined(q)) {
    // dk/ds along a unit tangent by the 5-point stencil (truncation ~ h^4, rounding ~ eps / h).
    const double h = kDerivativeStep;
    auto along = [&](const Vec3& dir) {
      std::array<SurfacePoint, 4> s;
      const std::array<double, 4> t{-2.0 * h, -h, h, 2.0 * h};
      for (int i = 0; i < 4; ++i) s[i] = model.evaluate(model.step(q, dir, t[i]));
      const double dk1 = (s[0].k1 - 8.0 * s[1].k1 + 8.0 * s[2].k1 - s[3].k1) / (12.0 * h);
      const double dk2 = (s[0].k2 - 8.0 * s[1].k2 + 8.0 * s[2].k2 - s[3].k2) / (12.0 * h);
      return std::array<double, 2>{dk1, dk2};
    };
    const auto g1 = along(sp.d1), g2 = along(sp.d2);
    // C111 = dk1 along d1, C112 = dk1 along d2, C122 = dk2 along d1, C222 = dk2 along d2.
    tv.dcurv = {g1[0], g2[0], g1[1], g2[1]};
    tv.has_dcurv = true;
  }
  return tv;
}

}  // namespace curv::detail
