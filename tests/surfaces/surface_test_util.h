#pragma once
// Helpers shared by the tests of curv/surfaces.
#include "curv/core/surface.h"
#include "curv/surfaces/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace curv::test {

inline constexpr double kPi = std::numbers::pi;

struct Combo {
  AnalyticSurface surface;
  Tessellation tessellation;
};

//! Every surface x tessellation that exists (slivers with its default fraction).
inline std::vector<Combo> all_combos() {
  std::vector<Combo> out;
  for (int s = 0; s <= static_cast<int>(AnalyticSurface::rounded_box); ++s) {
    const auto surface = static_cast<AnalyticSurface>(s);
    out.push_back({surface, Tessellation::regular});
    out.push_back({surface, Tessellation::irregular});
    out.push_back({surface, Tessellation::slivers});
    if (surface == AnalyticSurface::monkey_saddle || surface == AnalyticSurface::sphere ||
        surface == AnalyticSurface::ellipsoid)
      out.push_back({surface, Tessellation::mixed});
  }
  return out;
}

inline bool is_closed(AnalyticSurface s) {
  return s == AnalyticSurface::sphere || s == AnalyticSurface::ellipsoid ||
         s == AnalyticSurface::torus || s == AnalyticSurface::box ||
         s == AnalyticSurface::rounded_box;
}

inline std::string label(const Combo& c) {
  return std::string(name_of(c.surface)) + "/" + std::string(name_of(c.tessellation));
}

inline GeneratedSurface make(AnalyticSurface s, Tessellation t, int n, double noise = 0.0,
                             std::uint64_t seed = 1) {
  GenerateOptions o;
  o.surface = s;
  o.tessellation = t;
  o.vertices = n;
  o.noise = noise;
  o.seed = seed;
  return generate_surface(o);
}

//! The slivers tessellation with a given share of near-duplicates.
inline GeneratedSurface make_slivers(AnalyticSurface s, int n, double fraction, double noise = 0.0,
                                     std::uint64_t seed = 1) {
  GenerateOptions o;
  o.surface = s;
  o.tessellation = Tessellation::slivers;
  o.vertices = n;
  o.sliver_fraction = fraction;
  o.noise = noise;
  o.seed = seed;
  return generate_surface(o);
}

//! Twice-area vector of a face (cross product of two edges).
inline Vec3 face_cross(const Surface& m, const Face& f) {
  return (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]);
}

//! Longest edge / shortest altitude of a triangle (2/sqrt(3) for an equilateral one).
inline double aspect_ratio(const Surface& m, const Face& f) {
  const Vec3 &a = m.positions[f[0]], &b = m.positions[f[1]], &c = m.positions[f[2]];
  const double l2 = std::max({(a - b).squaredNorm(), (b - c).squaredNorm(), (c - a).squaredNorm()});
  return l2 / face_cross(m, f).norm();
}

//! Unique undirected edges (v0 < v1).
inline std::vector<std::pair<int, int>> unique_edges(const Surface& m) {
  std::vector<std::pair<int, int>> e;
  for (const auto& f : m.faces)
    for (int i = 0; i < 3; ++i)
      e.emplace_back(std::min(f[i], f[(i + 1) % 3]), std::max(f[i], f[(i + 1) % 3]));
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

//! Barycentric vertex areas (a third of each incident triangle).
inline std::vector<double> vertex_areas(const Surface& m) {
  std::vector<double> a(m.positions.size(), 0.0);
  for (const auto& f : m.faces) {
    const double t = face_cross(m, f).norm() / 6.0;
    for (int v : f) a[v] += t;
  }
  return a;
}

}  // namespace curv::test
