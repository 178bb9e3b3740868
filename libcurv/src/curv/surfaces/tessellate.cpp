// Tessellations of the analytic surfaces: regular grids and rings, random Delaunay meshes and the
// "mixed" polar grids (slivers.cpp adds the near-duplicates of "slivers"). Everything is built in
// the surfaces' parameter domains.
#include "curv/surfaces/tessellate.h"

#include "curv/core/error.h"
#include "curv/surfaces/triangulate.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>

namespace curv::detail {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

//! Random interior points keep this fraction of the boundary spacing away from boundaries and
//! creases (which carry their own evenly spaced points), so no sliver hugs a border.
constexpr double kBorderClearance = 0.3;

int round_int(double x) { return static_cast<int>(std::lround(x)); }

//! (na, nb) with na * nb close to n and nb / na close to `ratio`; nb even when asked.
std::pair<int, int> grid_shape(int n, double ratio, int min_a, int min_b, bool even_b) {
  const int b0 = std::max(min_b, round_int(std::sqrt(n * ratio)));
  std::pair<int, int> best{0, 0};
  long best_err = -1;
  double best_shape = 0.0;
  for (int b = std::max(min_b, b0 - 6); b <= b0 + 6; ++b) {
    if (even_b && b % 2 != 0) continue;
    const int a = std::max(min_a, round_int(static_cast<double>(n) / b));
    const long err = std::labs(static_cast<long>(a) * b - n);
    const double shape = std::abs(std::log(static_cast<double>(b) / a / ratio));
    if (best_err < 0 || err < best_err || (err == best_err && shape < best_shape)) {
      best = {a, b};
      best_err = err;
      best_shape = shape;
    }
  }
  return best;
}

//! Area of the part of the parameter box [a0, a1] x [b0, b1] where `inside`, by the midpoint rule.
double param_area(const AnalyticModel& m, double a0, double a1, double b0, double b1,
                  const std::function<bool(double, double)>& inside) {
  constexpr int kSteps = 400;
  const double da = (a1 - a0) / kSteps, db = (b1 - b0) / kSteps;
  double area = 0.0;
  for (int j = 0; j < kSteps; ++j)
    for (int i = 0; i < kSteps; ++i) {
      const double a = a0 + (i + 0.5) * da, b = b0 + (j + 0.5) * db;
      if (inside(a, b)) area += m.area_element(Param(a, b, 0.0));
    }
  return area * da * db;
}

//! `count` points on the curve tau in [0, 1) -> parameter, equally spaced in 3D arc length, the
//! first at tau = 0 (the end tau = 1 is not included: the next curve or the start takes it).
std::vector<Param> curve_points(const AnalyticModel& m, const std::function<Param(double)>& curve,
                                int count) {
  constexpr int kSegments = 4096;
  std::vector<double> cumulative(kSegments + 1, 0.0);
  Vec3 prev = m.position(curve(0.0));
  for (int i = 1; i <= kSegments; ++i) {
    const Vec3 p = m.position(curve(static_cast<double>(i) / kSegments));
    cumulative[i] = cumulative[i - 1] + (p - prev).norm();
    prev = p;
  }
  std::vector<Param> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double target = cumulative.back() * k / count;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), target);
    const int i = std::clamp(static_cast<int>(it - cumulative.begin()) - 1, 0, kSegments - 1);
    const double seg = cumulative[i + 1] - cumulative[i];
    const double f = seg > 0 ? (target - cumulative[i]) / seg : 0.0;
    out.push_back(curve((i + f) / kSegments));
  }
  return out;
}

double curve_length(const AnalyticModel& m, const std::function<Param(double)>& curve) {
  constexpr int kSegments = 4096;
  double length = 0.0;
  Vec3 prev = m.position(curve(0.0));
  for (int i = 1; i <= kSegments; ++i) {
    const Vec3 p = m.position(curve(static_cast<double>(i) / kSegments));
    length += (p - prev).norm();
    prev = p;
  }
  return length;
}

//! Random parameters in the box, uniform by surface area (rejection against `density_max`),
//! inside the domain and at least `clearance` from boundaries and creases.
std::vector<Param> sample_by_area(const AnalyticModel& m, Rng& rng, int count, double a0, double a1,
                                  double b0, double b1, double density_max,
                                  const std::function<bool(double, double)>& inside,
                                  double clearance) {
  std::vector<Param> out;
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  while (static_cast<int>(out.size()) < count) {
    const Param q(rng.uniform(a0, a1), rng.uniform(b0, b1), 0.0);
    const double accept = rng.uniform() * density_max;
    if (!inside(q[0], q[1]) || accept >= m.area_element(q)) continue;
    if (m.boundary_distance(q) < clearance || m.crease_distance(q) < clearance) continue;
    out.push_back(q);
  }
  return out;
}

void flip_all(std::vector<Face>& faces) {
  for (auto& f : faces) std::swap(f[1], f[2]);
}

// ---- rings ---------------------------------------------------------------------------------

//! A stack of rings from bottom to top, optional poles; vertices as (turn, height) pairs.
struct RingStack {
  std::vector<std::pair<double, double>> nodes;  // (turn, height)
  std::vector<Face> faces;
};

//! heights[i], turns[i] per ring; a pole below the first ring at `pole_low` and one above the
//! last at `pole_high` when `poles`.
RingStack build_rings(const std::vector<double>& heights,
                      const std::vector<std::vector<double>>& turns, bool pole_low_on,
                      double pole_low, bool pole_high_on, double pole_high) {
  RingStack rs;
  int low = -1;
  if (pole_low_on) {
    low = 0;
    rs.nodes.emplace_back(0.0, pole_low);
  }
  std::vector<Ring> rings(heights.size());
  for (std::size_t i = 0; i < heights.size(); ++i) {
    rings[i].first = static_cast<int>(rs.nodes.size());
    rings[i].turns = turns[i];
    for (double t : turns[i]) rs.nodes.emplace_back(t, heights[i]);
  }
  if (pole_low_on) pole_below(low, rings.front(), rs.faces);
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) zip_rings(rings[i], rings[i + 1], rs.faces);
  if (pole_high_on) {
    const int high = static_cast<int>(rs.nodes.size());
    rs.nodes.emplace_back(0.0, pole_high);
    pole_above(rings.back(), high, rs.faces);
  }
  return rs;
}

//! Monotone warp of [0, 1) onto itself: uneven angular spacing of the mixed tessellation.
double warp(double x) { return x + 0.4 * std::sin(4.0 * kPi * x) / (4.0 * kPi); }

Param sphere_param(AnalyticSurface s, double turn, double psi) {
  // psi = polar angle from the south pole: (theta, psi) is right-handed (X_theta x X_psi outward).
  const double th = kTwoPi * turn;
  Vec3 p(std::sin(psi) * std::cos(th), std::sin(psi) * std::sin(th), -std::cos(psi));
  if (psi <= 0.0) p = Vec3(0, 0, -1);
  if (psi >= kPi) p = Vec3(0, 0, 1);
  if (s == AnalyticSurface::ellipsoid)
    p = p.cwiseProduct(Vec3(kEllipsoidA, kEllipsoidB, kEllipsoidC));
  return p;
}

//! The ring count (within 3 of `m0`, at least 1) and the density factor kappa = 1 + k
//! `kappa_step` (|k| <= 20) whose vertex total `total(rings, kappa)` is nearest `n`; among equal
//! totals the kappa nearest 1, then the fewest rings.
struct RingFit {
  int rings = 1;
  double kappa = 1.0;
};
template <class Total>
RingFit fit_rings(int m0, int n, double kappa_step, Total total) {
  RingFit best;
  long best_err = -1;
  for (int m = std::max(1, m0 - 3); m <= m0 + 3; ++m)
    for (int ik = -20; ik <= 20; ++ik) {
      const double kappa = 1.0 + kappa_step * ik;
      const long err = std::labs(total(m, kappa) - n);
      if (best_err < 0 || err < best_err ||
          (err == best_err && std::abs(kappa - 1.0) < std::abs(best.kappa - 1.0))) {
        best_err = err;
        best = {m, kappa};
      }
    }
  return best;
}

ParamMesh from_sphere_rings(AnalyticSurface s, const RingStack& rs) {
  ParamMesh pm;
  for (const auto& [turn, psi] : rs.nodes) pm.params.push_back(sphere_param(s, turn, psi));
  pm.faces = rs.faces;
  return pm;
}

//! Latitude rings equally spaced in polar angle, vertex counts proportional to the circumference
//! (about 6 at the first ring), alternate rings offset by half a step; single pole vertices.
ParamMesh sphere_regular(AnalyticSurface s, int n) {
  auto count = [](int m, int i, double kappa) {
    return std::max(3, round_int(2.0 * kappa * (m + 1) * std::sin(kPi * i / (m + 1))));
  };
  const int m0 = std::max(1, round_int(std::sqrt(n * kPi / 4.0) - 1.0));
  const RingFit fit = fit_rings(m0, n, 0.005, [&](int m, double kappa) {
    long total = 2;
    for (int i = 1; i <= m; ++i) total += count(m, i, kappa);
    return total;
  });
  std::vector<double> heights;
  std::vector<std::vector<double>> turns;
  for (int i = 1; i <= fit.rings; ++i) {
    heights.push_back(kPi * i / (fit.rings + 1));
    turns.push_back(even_turns(count(fit.rings, i, fit.kappa), 0.5 * (i % 2)));
  }
  return from_sphere_rings(s, build_rings(heights, turns, true, 0.0, true, kPi));
}

//! UV grid: equally spaced latitudes, the same count of longitudes on every ring (about twice the
//! ring count), aligned: polar slivers with aspect ratio about (count / 2 pi).
ParamMesh sphere_mixed(AnalyticSurface s, int n) {
  const int m0 = std::max(1, round_int(std::sqrt(n / 2.0)));
  int best_m = 1, best_lon = 3;
  long best_err = -1;
  for (int m = std::max(1, m0 - 3); m <= m0 + 3; ++m)
    for (int lon = std::max(3, round_int(1.8 * m)); lon <= std::max(3, round_int(2.2 * m)); ++lon) {
      const long err = std::labs(2L + static_cast<long>(m) * lon - n);
      if (best_err < 0 || err < best_err) {
        best_err = err;
        best_m = m;
        best_lon = lon;
      }
    }
  std::vector<double> heights;
  std::vector<std::vector<double>> turns;
  for (int i = 1; i <= best_m; ++i) {
    heights.push_back(kPi * i / (best_m + 1));
    turns.push_back(even_turns(best_lon, 0.0));
  }
  return from_sphere_rings(s, build_rings(heights, turns, true, 0.0, true, kPi));
}

ParamMesh from_disc_rings(const RingStack& rs) {
  ParamMesh pm;
  for (const auto& [turn, rho] : rs.nodes)
    pm.params.emplace_back(rho * std::cos(kTwoPi * turn), rho * std::sin(kTwoPi * turn), 0.0);
  pm.faces = rs.faces;
  flip_all(pm.faces);  // (angle, radius) is left-handed in the xy plane
  return pm;
}

//! Unit disc: a centre vertex and rings equally spaced in radius, counts ~ 6 i.
ParamMesh disc_regular(int n) {
  auto count = [](int i, double kappa) { return std::max(3, round_int(kappa * kTwoPi * i)); };
  const int m0 = std::max(1, round_int(std::sqrt(n / kPi)));
  const RingFit fit = fit_rings(m0, n, 0.005, [&](int m, double kappa) {
    long total = 1;
    for (int i = 1; i <= m; ++i) total += count(i, kappa);
    return total;
  });
  std::vector<double> heights;
  std::vector<std::vector<double>> turns;
  for (int i = 1; i <= fit.rings; ++i) {
    heights.push_back(static_cast<double>(i) / fit.rings);
    turns.push_back(even_turns(count(i, fit.kappa), 0.5 * (i % 2)));
  }
  return from_disc_rings(build_rings(heights, turns, true, 0.0, false, 0.0));
}

//! The mixed polar grid of the monkey saddle (paper Fig. 4b): rings graded in radius
//! (rho_i = 0.3 x + 0.7 x^2, x = i / m); inside rho = 0.6 every ring has the same count na,
//! aligned (polar slivers of aspect ~ na / 2 pi at the centre); outside, 1.5 na vertices per ring,
//! unevenly spaced in angle and offset on alternate rings.
ParamMesh disc_mixed(int n) {
  auto radius = [](double x) { return 0.3 * x + 0.7 * x * x; };
  auto layout = [&](int m, int na, std::vector<double>* heights,
                    std::vector<std::vector<double>>* turns) {
    long total = 1;
    for (int i = 1; i <= m; ++i) {
      const double rho = radius(static_cast<double>(i) / m);
      const bool inner = rho <= 0.6;
      const int count = inner ? na : round_int(1.5 * na);
      total += count;
      if (heights) {
        heights->push_back(rho);
        std::vector<double> t = even_turns(count, inner ? 0.0 : 0.5 * (i % 2));
        if (!inner)
          for (double& x : t) x = warp(x);
        turns->push_back(std::move(t));
      }
    }
    return total;
  };
  const int m0 = std::max(2, round_int(std::sqrt(n / 5.0)));
  int best_m = m0, best_na = 4 * m0;
  long best_err = -1;
  for (int m = std::max(2, m0 - 3); m <= m0 + 3; ++m)
    for (int na = std::max(3, round_int(3.5 * m)); na <= std::max(3, round_int(4.5 * m)); ++na) {
      const long err = std::labs(layout(m, na, nullptr, nullptr) - n);
      if (best_err < 0 || err < best_err) {
        best_err = err;
        best_m = m;
        best_na = na;
      }
    }
  std::vector<double> heights;
  std::vector<std::vector<double>> turns;
  layout(best_m, best_na, &heights, &turns);
  return from_disc_rings(build_rings(heights, turns, true, 0.0, false, 0.0));
}

//! Cylinder-cone rings: spacing d along the profile, the crease ring at s = 0 included, counts
//! proportional to the radius, alternate rings offset.
ParamMesh cylinder_cone_regular(int n) {
  auto layout = [&](int nc, double kappa, std::vector<double>* heights,
                    std::vector<std::vector<double>>* turns) {
    const double d = -kConeSMin / nc;
    const int nk = std::max(1, round_int(kConeSMax / d));
    long total = 0;
    int ring = 0;
    auto add = [&](double s) {
      const int count = std::max(3, round_int(kappa * kTwoPi * cone_radius(s) / d));
      total += count;
      if (heights) {
        heights->push_back(s);
        turns->push_back(even_turns(count, 0.5 * (ring % 2)));
      }
      ++ring;
    };
    for (int i = 0; i <= nc; ++i) add(kConeSMin + i * d);  // i = nc: the crease s = 0
    for (int j = 1; j <= nk; ++j) add(kConeSMax * j / nk);
    return total;
  };
  const double area = 2.0 * kPi * -kConeSMin + kPi * (1.0 + kConeTopRadius) * kConeSMax;
  const int nc0 = std::max(1, round_int(-kConeSMin / std::sqrt(area * 0.866 / n)));
  const RingFit fit = fit_rings(
      nc0, n, 0.01, [&](int nc, double kappa) { return layout(nc, kappa, nullptr, nullptr); });
  std::vector<double> heights;
  std::vector<std::vector<double>> turns;
  layout(fit.rings, fit.kappa, &heights, &turns);
  const RingStack rs = build_rings(heights, turns, false, 0.0, false, 0.0);
  ParamMesh pm;
  for (const auto& [turn, s] : rs.nodes) pm.params.emplace_back(kTwoPi * turn, s, 0.0);
  pm.faces = rs.faces;
  return pm;
}

// ---- regular grids -------------------------------------------------------------------------

ParamMesh grid_mesh(int na, int nb, bool pa, bool pb, const std::function<Param(int, int)>& node) {
  ParamMesh pm;
  pm.params.reserve(static_cast<std::size_t>(na) * static_cast<std::size_t>(nb));
  for (int j = 0; j < nb; ++j)
    for (int i = 0; i < na; ++i) pm.params.push_back(node(i, j));
  pm.faces = grid_faces(na, nb, pa, pb);
  return pm;
}

ParamMesh box_regular(int n, bool rounded);
ParamMesh box_irregular(const AnalyticModel& model, int n, bool rounded, Rng& rng);

ParamMesh regular(const AnalyticModel& model, AnalyticSurface s, int n) {
  switch (s) {
    case AnalyticSurface::sphere:
    case AnalyticSurface::ellipsoid: return sphere_regular(s, n);
    case AnalyticSurface::torus: {
      // (p, t) grid, both periodic; t = 0 (outer equator) and t = pi (inner) are grid lines.
      // Named ints, not a structured binding: the lambdas capture them (clang 14, the fuzz
      // build's compiler, cannot capture a structured binding).
      const std::pair<int, int> shape = grid_shape(n, kTorusr / kTorusR, 3, 4, true);
      const int np = shape.first, nt = shape.second;
      return grid_mesh(np, nt, true, true,
                       [&](int i, int j) { return Param(kTwoPi * i / np, kTwoPi * j / nt, 0.0); });
    }
    case AnalyticSurface::cylinder: {
      const double ratio = 2.0 * kCylinderHalfHeight / kTwoPi;
      const std::pair<int, int> shape = grid_shape(n, ratio, 3, 2, false);
      const int na = shape.first, nb = shape.second;
      return grid_mesh(na, nb, true, false, [&](int i, int j) {
        return Param(kTwoPi * i / na,
                     -kCylinderHalfHeight + 2.0 * kCylinderHalfHeight * j / (nb - 1), 0.0);
      });
    }
    case AnalyticSurface::helicoid: {
      // nu x nv grid; the v spacing matches the u spacing at the mean |X_v| over u.
      double mean_speed = 0.0;
      for (int i = 0; i < 1000; ++i) {
        const double u = -1.0 + (i + 0.5) / 500.0;
        mean_speed += std::sqrt(u * u + kHelicoidPitch * kHelicoidPitch) / 1000.0;
      }
      const double ratio = kTwoPi * mean_speed / 2.0;
      const std::pair<int, int> shape = grid_shape(n, ratio, 2, 2, false);
      const int nu = shape.first, nv = shape.second;
      return grid_mesh(nu, nv, false, false, [&](int i, int j) {
        return Param(-1.0 + 2.0 * i / (nu - 1), -kPi + kTwoPi * j / (nv - 1), 0.0);
      });
    }
    case AnalyticSurface::monkey_saddle: return disc_regular(n);
    case AnalyticSurface::cylinder_cone: return cylinder_cone_regular(n);
    case AnalyticSurface::box:
    case AnalyticSurface::rounded_box: return box_regular(n, s == AnalyticSurface::rounded_box);
    case AnalyticSurface::gaussian_bump: {
      const std::pair<int, int> shape = grid_shape(n, 1.0, 2, 2, false);
      const int na = shape.first, nb = shape.second;
      return grid_mesh(na, nb, false, false, [&](int i, int j) {
        return Param(-1.0 + 2.0 * i / (na - 1), -1.0 + 2.0 * j / (nb - 1), 0.0);
      });
    }
  }
  (void)model;
  return {};
}

// ---- irregular (random points, Delaunay) -----------------------------------------------------

void append(std::vector<Param>& to, const std::vector<Param>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

//! Triangulates params[first..] (all indices listed in `ids`) in Delaunay coordinates `coord`.
void delaunay_part(const std::vector<Param>& params, const std::vector<int>& ids,
                   const std::function<Vec2(const Param&)>& coord, const PlaneDomain& domain,
                   std::vector<Face>& faces) {
  std::vector<Vec2> pts;
  pts.reserve(ids.size());
  for (int id : ids) pts.push_back(coord(params[id]));
  for (const auto& f : delaunay_2d(pts, domain)) faces.push_back({ids[f[0]], ids[f[1]], ids[f[2]]});
}

std::vector<int> iota_ids(int first, int count) {
  std::vector<int> ids(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) ids[i] = first + i;
  return ids;
}

//! Wraps x into [origin, origin + period).
double wrap(double x, double origin, double period) {
  double y = x - period * std::floor((x - origin) / period);
  if (y >= origin + period) y -= period;
  if (y < origin) y = origin;
  return y;
}

// Sphere and ellipsoid.
ParamMesh sphere_irregular(AnalyticSurface s, int n, Rng& rng) {
  ParamMesh pm;
  // Uniform by area: uniform directions, mapped by the axes with rejection against the area
  // ratio |(bc x, ac y, ab z)| / max; the convex hull is the (sphere's) Delaunay triangulation.
  const Vec3 axes = s == AnalyticSurface::ellipsoid ? Vec3(kEllipsoidA, kEllipsoidB, kEllipsoidC)
                                                    : Vec3(1.0, 1.0, 1.0);
  const Vec3 w(axes.y() * axes.z(), axes.x() * axes.z(), axes.x() * axes.y());
  const double wmax = w.maxCoeff();
  while (static_cast<int>(pm.params.size()) < n) {
    const Vec3 d = rng.unit_direction();
    if (s == AnalyticSurface::ellipsoid && rng.uniform() * wmax >= w.cwiseProduct(d).norm())
      continue;
    pm.params.push_back(d.cwiseProduct(axes));
  }
  pm.faces = convex_hull_3d(pm.params);
  return pm;
}

ParamMesh torus_irregular(int n, Rng& rng) {
  ParamMesh pm;
  // Uniform by area (density R + r cos t), Delaunay in the conformal coordinates (p, w(t)),
  // periodic in both.
  const double period = torus_conformal_period();
  while (static_cast<int>(pm.params.size()) < n) {
    const double p = rng.uniform(0.0, kTwoPi), t = rng.uniform(-kPi, kPi);
    if (rng.uniform() * (kTorusR + kTorusr) >= kTorusR + kTorusr * std::cos(t)) continue;
    pm.params.emplace_back(p, t, 0.0);
  }
  PlaneDomain dom{kTwoPi, 0.0, period, -0.5 * period};
  delaunay_part(
      pm.params, iota_ids(0, n),
      [&](const Param& q) {
        return Vec2(q[0], wrap(torus_conformal(q[1]), -0.5 * period, period));
      },
      dom, pm.faces);
  return pm;
}

ParamMesh cylinder_irregular(const AnalyticModel& model, int n, Rng& rng) {
  ParamMesh pm;
  auto everywhere = [](double, double) { return true; };
  const double h = kCylinderHalfHeight;
  const double area = kTwoPi * 2.0 * h;
  const double spacing = std::sqrt(area / n);
  const int ring = std::max(3, round_int(kTwoPi / spacing));
  for (int k = 0; k < 2; ++k)
    for (double t : even_turns(ring, 0.5 * k)) pm.params.emplace_back(kTwoPi * t, k ? h : -h, 0.0);
  append(pm.params, sample_by_area(model, rng, n - 2 * ring, 0.0, kTwoPi, -h, h, 1.0, everywhere,
                                   kBorderClearance * spacing));
  delaunay_part(
      pm.params, iota_ids(0, static_cast<int>(pm.params.size())),
      [](const Param& q) { return Vec2(q[0], q[1]); }, PlaneDomain{kTwoPi, 0.0, 0.0, 0.0},
      pm.faces);
  return pm;
}

ParamMesh cylinder_cone_irregular(const AnalyticModel& model, int n, Rng& rng) {
  ParamMesh pm;
  auto everywhere = [](double, double) { return true; };
  // Two Delaunay parts sharing the crease ring, so no triangle crosses the crease: the
  // cylinder in (theta, s), the cone in its conformal coordinates (theta, w(s)).
  const double area = 2.0 * kPi * -kConeSMin + kPi * (1.0 + kConeTopRadius) * kConeSMax;
  const double spacing = std::sqrt(area / n);
  const int ring = std::max(3, round_int(kTwoPi / spacing));
  const int top = std::max(3, round_int(kTwoPi * kConeTopRadius / spacing));
  std::vector<int> lower, upper;
  auto add_ring = [&](int count, double offset, double s_ring, bool lo, bool up) {
    for (double t : even_turns(count, offset)) {
      if (lo) lower.push_back(static_cast<int>(pm.params.size()));
      if (up) upper.push_back(static_cast<int>(pm.params.size()));
      pm.params.emplace_back(kTwoPi * t, s_ring, 0.0);
    }
  };
  add_ring(ring, 0.0, kConeSMin, true, false);
  add_ring(ring, 0.5, 0.0, true, true);
  add_ring(top, 0.0, kConeSMax, false, true);
  const int fixed = static_cast<int>(pm.params.size());
  append(pm.params, sample_by_area(model, rng, n - fixed, 0.0, kTwoPi, kConeSMin, kConeSMax, 1.0,
                                   everywhere, kBorderClearance * spacing));
  for (int i = fixed; i < static_cast<int>(pm.params.size()); ++i)
    (pm.params[i][1] < 0.0 ? lower : upper).push_back(i);
  const PlaneDomain dom{kTwoPi, 0.0, 0.0, 0.0};
  delaunay_part(
      pm.params, lower, [](const Param& q) { return Vec2(q[0], q[1]); }, dom, pm.faces);
  delaunay_part(
      pm.params, upper, [](const Param& q) { return Vec2(q[0], cone_conformal(q[1])); }, dom,
      pm.faces);
  return pm;
}

ParamMesh helicoid_irregular(const AnalyticModel& model, int n, Rng& rng) {
  ParamMesh pm;
  auto everywhere = [](double, double) { return true; };
  // Delaunay in the conformal coordinates (asinh(u / c), v); boundary points evenly spaced in
  // arc length on the four sides (each side has constant speed).
  const double c = kHelicoidPitch;
  const double area = param_area(model, -1.0, 1.0, -kPi, kPi, everywhere);
  const double spacing = std::sqrt(area / n);
  auto side = [&](Param from, Param to) {
    const double len = (model.position(from) - model.position(to)).norm();  // rulings
    const double arc = from[0] == to[0] ? kTwoPi * std::sqrt(from[0] * from[0] + c * c) : len;
    const int count = std::max(1, round_int(arc / spacing));
    for (int k = 0; k < count; ++k) pm.params.push_back(from + (to - from) * k / count);
  };
  side(Param(-1, -kPi, 0), Param(1, -kPi, 0));
  side(Param(1, -kPi, 0), Param(1, kPi, 0));
  side(Param(1, kPi, 0), Param(-1, kPi, 0));
  side(Param(-1, kPi, 0), Param(-1, -kPi, 0));
  append(pm.params,
         sample_by_area(model, rng, n - static_cast<int>(pm.params.size()), -1.0, 1.0, -kPi, kPi,
                        std::sqrt(1.0 + c * c), everywhere, kBorderClearance * spacing));
  delaunay_part(
      pm.params, iota_ids(0, static_cast<int>(pm.params.size())),
      [&](const Param& q) { return Vec2(std::asinh(q[0] / c), q[1]); }, PlaneDomain{}, pm.faces);
  return pm;
}

// The monkey saddle (on the unit disc) and the Gaussian bump (on the square).
ParamMesh graph_irregular(const AnalyticModel& model, AnalyticSurface s, int n, Rng& rng) {
  ParamMesh pm;
  auto everywhere = [](double, double) { return true; };
  const bool disc = s == AnalyticSurface::monkey_saddle;
  const std::function<bool(double, double)> inside =
      disc ? std::function<bool(double, double)>(
                 [](double x, double y) { return x * x + y * y < 1.0; })
           : std::function<bool(double, double)>(everywhere);
  const double area = param_area(model, -1.0, 1.0, -1.0, 1.0, inside);
  const double spacing = std::sqrt(area / n);
  double density_max = 0.0;  // max |X_x x X_y| on a fine grid, with a safety factor
  for (int j = 0; j <= 200; ++j)
    for (int i = 0; i <= 200; ++i) {
      const double x = -1.0 + i / 100.0, y = -1.0 + j / 100.0;
      if (disc && x * x + y * y > 1.0) continue;
      density_max = std::max(density_max, model.area_element(Param(x, y, 0)));
    }
  density_max *= 1.05;
  if (disc) {
    const auto circle = [](double tau) {
      return Param(std::cos(kTwoPi * tau), std::sin(kTwoPi * tau), 0.0);
    };
    const int count = std::max(3, round_int(curve_length(model, circle) / spacing));
    append(pm.params, curve_points(model, circle, count));
  } else {
    const Param corners[4] = {Param(-1, -1, 0), Param(1, -1, 0), Param(1, 1, 0), Param(-1, 1, 0)};
    for (int e = 0; e < 4; ++e) {
      const Param a = corners[e], b = corners[(e + 1) % 4];
      const auto edge = [a, b](double tau) -> Param { return a + (b - a) * tau; };
      const int count = std::max(1, round_int(curve_length(model, edge) / spacing));
      append(pm.params, curve_points(model, edge, count));
    }
  }
  append(pm.params, sample_by_area(model, rng, n - static_cast<int>(pm.params.size()), -1.0, 1.0,
                                   -1.0, 1.0, density_max, inside, kBorderClearance * spacing));
  delaunay_part(
      pm.params, iota_ids(0, static_cast<int>(pm.params.size())),
      [](const Param& q) { return Vec2(q[0], q[1]); }, PlaneDomain{}, pm.faces);
  return pm;
}

ParamMesh irregular(const AnalyticModel& model, AnalyticSurface s, int n, Rng& rng) {
  switch (s) {
    case AnalyticSurface::box:
    case AnalyticSurface::rounded_box:
      return box_irregular(model, n, s == AnalyticSurface::rounded_box, rng);
    case AnalyticSurface::sphere:
    case AnalyticSurface::ellipsoid: return sphere_irregular(s, n, rng);
    case AnalyticSurface::torus: return torus_irregular(n, rng);
    case AnalyticSurface::cylinder: return cylinder_irregular(model, n, rng);
    case AnalyticSurface::cylinder_cone: return cylinder_cone_irregular(model, n, rng);
    case AnalyticSurface::helicoid: return helicoid_irregular(model, n, rng);
    case AnalyticSurface::monkey_saddle:
    case AnalyticSurface::gaussian_bump: return graph_irregular(model, s, n, rng);
  }
  return {};
}

// ---- box and rounded box ------------------------------------------------------------------

//! Sides of the box: normal axis a and sign s, in-plane axes (u, v) with e_u x e_v = s e_a, so
//! counter-clockwise in (u, v) is counter-clockwise seen from outside. Index = region id.
struct Side {
  int a;
  double s;
  int u, v;
};
constexpr Side kSides[6] = {{0, 1, 1, 2},  {0, -1, 2, 1}, {1, 1, 2, 0},
                            {1, -1, 0, 2}, {2, 1, 0, 1},  {2, -1, 1, 0}};

double box_area() {
  return 8.0 *
         (kBoxHalf.x() * kBoxHalf.y() + kBoxHalf.y() * kBoxHalf.z() + kBoxHalf.x() * kBoxHalf.z());
}

//! Area of the rounded box: flat sides, 12 quarter cylinders, 8 sphere octants.
double rounded_box_area() {
  const Vec3 in = kBoxHalf - Vec3::Constant(kRoundRadius);
  const double r = kRoundRadius;
  return 8.0 * (in.x() * in.y() + in.y() * in.z() + in.x() * in.z()) +
         2.0 * kPi * r * 2.0 * (in.x() + in.y() + in.z()) + 4.0 * kPi * r * r;
}

//! Node coordinates along one axis of half extent e: uniform with `flat` cells on the box; on the
//! rounded box `flat` cells over the inner part and `strip` cells over each strip of width r,
//! placed at equal angles of the rounded edge (q = inner + r tan(theta)), so the seams are node
//! lines and the cylinders are evenly divided. Ends exact.
std::vector<double> axis_nodes(double e, bool rounded, int flat, int strip) {
  std::vector<double> nodes;
  if (!rounded) {
    for (int k = 0; k <= flat; ++k)
      nodes.push_back(k == 0 ? -e : k == flat ? e : -e + 2.0 * e * k / flat);
    return nodes;
  }
  const double inner = e - kRoundRadius;
  for (int k = strip; k > 0; --k)
    nodes.push_back(k == strip ? -e : -inner - kRoundRadius * std::tan(0.25 * kPi * k / strip));
  for (int k = 0; k <= flat; ++k) nodes.push_back(-inner + 2.0 * inner * k / flat);
  for (int k = 1; k <= strip; ++k)
    nodes.push_back(k == strip ? e : inner + kRoundRadius * std::tan(0.25 * kPi * k / strip));
  return nodes;
}

//! A lattice on every side (nodes shared along the edges), spacing about equal everywhere on the
//! surface. On the rounded box every triangle lies within one piece.
ParamMesh box_regular(int n, bool rounded) {
  auto layout = [&](double h) {
    std::array<std::vector<double>, 3> nodes;
    const int strip = std::max(1, round_int(0.5 * kPi * kRoundRadius / 2.0 / h));
    for (int i = 0; i < 3; ++i) {
      const double flat_length = 2.0 * (rounded ? kBoxHalf[i] - kRoundRadius : kBoxHalf[i]);
      nodes[i] = axis_nodes(kBoxHalf[i], rounded, std::max(1, round_int(flat_length / h)), strip);
    }
    return nodes;
  };
  auto count = [](const std::array<std::vector<double>, 3>& nodes) {
    long all = 1, inside = 1;
    for (const auto& a : nodes) {
      all *= static_cast<long>(a.size());
      inside *= static_cast<long>(a.size()) - 2;
    }
    return all - inside;
  };
  const double h0 = std::sqrt((rounded ? rounded_box_area() : box_area()) / n);
  auto best = layout(h0);
  for (int k = -150; k <= 150; ++k) {
    const auto nodes = layout(h0 * (1.0 + 0.002 * k));
    if (std::labs(count(nodes) - n) < std::labs(count(best) - n)) best = nodes;
  }
  ParamMesh pm;
  std::map<std::array<int, 3>, int> index;
  auto node = [&](const std::array<int, 3>& key) {
    const auto [it, inserted] = index.emplace(key, static_cast<int>(pm.params.size()));
    if (inserted) pm.params.emplace_back(best[0][key[0]], best[1][key[1]], best[2][key[2]]);
    return it->second;
  };
  for (int side = 0; side < 6; ++side) {
    const Side& sd = kSides[side];
    const int nu = static_cast<int>(best[sd.u].size()), nv = static_cast<int>(best[sd.v].size());
    auto at = [&](int iu, int iv) {
      std::array<int, 3> key{};
      key[sd.a] = sd.s > 0 ? static_cast<int>(best[sd.a].size()) - 1 : 0;
      key[sd.u] = iu;
      key[sd.v] = iv;
      return node(key);
    };
    for (int iv = 0; iv + 1 < nv; ++iv)
      for (int iu = 0; iu + 1 < nu; ++iu) {
        const int v00 = at(iu, iv), v10 = at(iu + 1, iv), v11 = at(iu + 1, iv + 1),
                  v01 = at(iu, iv + 1);
        pm.faces.push_back({v00, v10, v11});
        pm.faces.push_back({v00, v11, v01});
        pm.face_region.push_back(side);
        pm.face_region.push_back(side);
      }
  }
  return pm;
}

//! Random points uniform by surface area, Delaunay per cell: the sides of the box, and on the
//! rounded box each side cut along the seams into 9 cells (flat centre, strips, corner squares),
//! so no triangle crosses a crease or a seam. The edges and seams carry points evenly spaced in
//! arc length; random points keep 0.3 spacings away from them.
ParamMesh box_irregular(const AnalyticModel& model, int n, bool rounded, Rng& rng) {
  const double spacing = std::sqrt((rounded ? rounded_box_area() : box_area()) / n);
  std::array<std::vector<double>, 3> breaks;
  for (int i = 0; i < 3; ++i) {
    const double e = kBoxHalf[i], in = e - kRoundRadius;
    breaks[i] = rounded ? std::vector<double>{-e, -in, in, e} : std::vector<double>{-e, e};
  }
  ParamMesh pm;
  std::map<std::array<double, 3>, int> index;
  auto add = [&](const Param& q) {
    const auto [it, inserted] =
        index.emplace(std::array<double, 3>{q[0], q[1], q[2]}, static_cast<int>(pm.params.size()));
    if (inserted) pm.params.push_back(q);
  };
  // Lines of constant (u or v) break on each side, between consecutive breaks of the other axis.
  for (const Side& sd : kSides)
    for (int dir = 0; dir < 2; ++dir) {
      const int along = dir == 0 ? sd.u : sd.v, across = dir == 0 ? sd.v : sd.u;
      for (double b : breaks[across])
        for (std::size_t k = 0; k + 1 < breaks[along].size(); ++k) {
          Param from, to;
          from[sd.a] = to[sd.a] = sd.s * kBoxHalf[sd.a];
          from[across] = to[across] = b;
          from[along] = breaks[along][k];
          to[along] = breaks[along][k + 1];
          // The fixed coordinates stay exact: (to - from) is 0 there.
          const auto segment = [from, to](double tau) -> Param { return from + (to - from) * tau; };
          const int count = std::max(1, round_int(curve_length(model, segment) / spacing));
          for (const Param& q : curve_points(model, segment, count)) add(q);
          add(to);
        }
    }
  const int fixed = static_cast<int>(pm.params.size());
  // Interior points: a side by its parameter area, a point on it uniform, accepted with the area
  // element of the rounded surface (numerical Jacobian of round_box_point; 1 on the box).
  const double clearance = kBorderClearance * spacing;
  std::array<double, 6> cumulative{};
  double total = 0.0;
  for (int side = 0; side < 6; ++side) {
    total += 4.0 * kBoxHalf[kSides[side].u] * kBoxHalf[kSides[side].v];
    cumulative[side] = total;
  }
  std::vector<int> side_of(static_cast<std::size_t>(fixed), -1);
  while (static_cast<int>(pm.params.size()) < n) {
    const double pick = rng.uniform() * total;
    int side = 0;
    while (side < 5 && pick >= cumulative[side]) ++side;
    const Side& sd = kSides[side];
    Param q;
    q[sd.a] = sd.s * kBoxHalf[sd.a];
    q[sd.u] = rng.uniform(-kBoxHalf[sd.u], kBoxHalf[sd.u]);
    q[sd.v] = rng.uniform(-kBoxHalf[sd.v], kBoxHalf[sd.v]);
    const double accept = rng.uniform();
    bool near = false;
    for (int axis : {sd.u, sd.v})
      for (double b : breaks[axis]) near = near || std::abs(q[axis] - b) < clearance;
    if (near) continue;
    if (rounded) {
      constexpr double eps = 1e-6;
      Param du = Param::Zero(), dv = Param::Zero();
      du[sd.u] = eps;
      dv[sd.v] = eps;
      const Vec3 pu = (model.position(q + du) - model.position(q - du)) / (2 * eps);
      const Vec3 pv = (model.position(q + dv) - model.position(q - dv)) / (2 * eps);
      if (accept >= pu.cross(pv).norm()) continue;
    }
    pm.params.push_back(q);
    side_of.push_back(side);
  }
  // Delaunay per cell of each side, with the boundary points on the cell's closed rectangle.
  for (int side = 0; side < 6; ++side) {
    const Side& sd = kSides[side];
    const double plane = sd.s * kBoxHalf[sd.a];
    for (std::size_t i = 0; i + 1 < breaks[sd.u].size(); ++i)
      for (std::size_t j = 0; j + 1 < breaks[sd.v].size(); ++j) {
        const double u0 = breaks[sd.u][i], u1 = breaks[sd.u][i + 1];
        const double v0 = breaks[sd.v][j], v1 = breaks[sd.v][j + 1];
        std::vector<int> ids;
        for (int id = 0; id < static_cast<int>(pm.params.size()); ++id) {
          const Param& q = pm.params[id];
          if (id >= fixed ? side_of[id] != side : q[sd.a] != plane) continue;
          if (q[sd.u] >= u0 && q[sd.u] <= u1 && q[sd.v] >= v0 && q[sd.v] <= v1) ids.push_back(id);
        }
        delaunay_part(
            pm.params, ids, [&](const Param& q) { return Vec2(q[sd.u], q[sd.v]); }, PlaneDomain{},
            pm.faces);
        pm.face_region.resize(pm.faces.size(), side);
      }
  }
  return pm;
}

}  // namespace

ParamMesh tessellate(const AnalyticModel& model, AnalyticSurface surface, Tessellation tessellation,
                     int vertices, double sliver_fraction, Rng& rng) {
  switch (tessellation) {
    case Tessellation::regular: return regular(model, surface, vertices);
    case Tessellation::irregular: return irregular(model, surface, vertices, rng);
    case Tessellation::slivers: {
      const int count = round_int(sliver_fraction * vertices);
      ParamMesh pm = irregular(model, surface, vertices - count, rng);
      insert_slivers(model, pm, count, rng);
      return pm;
    }
    case Tessellation::mixed:
      if (surface == AnalyticSurface::monkey_saddle) return disc_mixed(vertices);
      if (surface == AnalyticSurface::sphere || surface == AnalyticSurface::ellipsoid)
        return sphere_mixed(surface, vertices);
      throw UsageError(
          "generate_surface: the mixed tessellation exists for monkey-saddle, sphere "
          "and ellipsoid only, not for " +
          std::string(name_of(surface)));
  }
  throw UsageError("generate_surface: unknown tessellation");
}

}  // namespace curv::detail
