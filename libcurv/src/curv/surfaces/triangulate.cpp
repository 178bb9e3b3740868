#include "curv/surfaces/triangulate.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace curv::detail {

namespace {

//! Runs qhull on `coords` (dim x count, row-major per point); returns the triangles (point indices)
//! of the facets kept by `keep_upper_delaunay == false` filtering (Delaunay) or all (hull).
std::vector<std::array<int, 3>> run_qhull(std::vector<double>& coords, int dim, const char* flags,
                                          bool delaunay) {
  const int count = static_cast<int>(coords.size()) / dim;
  char* message = nullptr;
  std::size_t message_size = 0;
  FILE* err = open_memstream(&message, &message_size);  // qhull's messages, never printed
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, err);
  std::string command = flags;
  const int exitcode =
      qh_new_qhull(qh, dim, count, coords.data(), False, command.data(), nullptr, err);
  std::vector<std::array<int, 3>> triangles;
  if (exitcode == 0) {
    facetT* facet;
    vertexT *vertex, **vertexp;
    FORALLfacets {
      if (delaunay && facet->upperdelaunay) continue;
      std::array<int, 3> t{-1, -1, -1};
      int k = 0;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) t[k] = qh_pointid(qh, vertex->point);
        ++k;
      }
      if (k == 3) triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (err) std::fclose(err);
  std::string text = message ? std::string(message, message_size) : std::string();
  std::free(message);
  if (exitcode != 0)
    throw std::runtime_error("qhull failed (exit code " + std::to_string(exitcode) + "): " + text);
  return triangles;
}

}  // namespace

std::vector<Face> delaunay_2d(const std::vector<Vec2>& points, const PlaneDomain& domain) {
  const int n = static_cast<int>(points.size());
  if (n < 3) return {};
  Vec2 lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const bool px = domain.period_x > 0.0, py = domain.period_y > 0.0;
  const double ex = px ? domain.period_x : hi.x() - lo.x();
  const double ey = py ? domain.period_y : hi.y() - lo.y();
  const double spacing = std::sqrt(ex * ey / n);
  // Generous margins: a kept triangle's vertices are within a few spacings of the fundamental
  // domain, and its circumcircle holds no point of the true (infinite) periodic point set.
  const double mx = px ? std::min(0.5 * domain.period_x, 12.0 * spacing) : 0.0;
  const double my = py ? std::min(0.5 * domain.period_y, 12.0 * spacing) : 0.0;

  struct Copy {
    int orig, kx, ky;
  };
  std::vector<Copy> copies;
  std::vector<double> coords;
  copies.reserve(static_cast<std::size_t>(n));
  coords.reserve(2 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int kx = px ? -1 : 0; kx <= (px ? 1 : 0); ++kx)
      for (int ky = py ? -1 : 0; ky <= (py ? 1 : 0); ++ky) {
        const double x = points[i].x() + kx * domain.period_x;
        const double y = points[i].y() + ky * domain.period_y;
        if (kx != 0 && !(x >= domain.origin_x - mx && x < domain.origin_x + domain.period_x + mx))
          continue;
        if (ky != 0 && !(y >= domain.origin_y - my && y < domain.origin_y + domain.period_y + my))
          continue;
        copies.push_back({i, kx, ky});
        coords.push_back(x);
        coords.push_back(y);
      }
  const std::vector<double> kept_coords = coords;  // qhull may scale its input ("Qbb")
  const auto triangles = run_qhull(coords, 2, "qhull d Qt Qbb Qz", true);

  const double tiny = 1e-12 * spacing * spacing;
  std::vector<Face> faces;
  faces.reserve(triangles.size());
  for (auto t : triangles) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0) continue;
    if (t[0] >= static_cast<int>(copies.size()) || t[1] >= static_cast<int>(copies.size()) ||
        t[2] >= static_cast<int>(copies.size()))
      continue;  // the point at infinity of "Qz"
    const int kx = std::min({copies[t[0]].kx, copies[t[1]].kx, copies[t[2]].kx});
    const int ky = std::min({copies[t[0]].ky, copies[t[1]].ky, copies[t[2]].ky});
    if (kx != 0 || ky != 0) continue;
    auto at = [&](int c) { return Vec2(kept_coords[2 * c], kept_coords[2 * c + 1]); };
    const Vec2 a = at(t[0]), b = at(t[1]), c = at(t[2]);
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area2) <= tiny) continue;
    if (area2 < 0) std::swap(t[1], t[2]);
    faces.push_back({copies[t[0]].orig, copies[t[1]].orig, copies[t[2]].orig});
  }
  return faces;
}

std::vector<Face> convex_hull_3d(const std::vector<Vec3>& points) {
  std::vector<double> coords;
  coords.reserve(3 * points.size());
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  const auto triangles = run_qhull(coords, 3, "qhull Qt", false);
  std::vector<Face> faces;
  faces.reserve(triangles.size());
  for (auto t : triangles) {
    const Vec3 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(t[1], t[2]);
    faces.push_back({t[0], t[1], t[2]});
  }
  return faces;
}

std::vector<Face> grid_faces(int na, int nb, bool periodic_a, bool periodic_b) {
  std::vector<Face> faces;
  const int ca = periodic_a ? na : na - 1, cb = periodic_b ? nb : nb - 1;
  faces.reserve(2 * static_cast<std::size_t>(std::max(ca, 0)) *
                static_cast<std::size_t>(std::max(cb, 0)));
  auto node = [&](int i, int j) { return (i % na) + na * (j % nb); };
  for (int j = 0; j < cb; ++j)
    for (int i = 0; i < ca; ++i) {
      const int v00 = node(i, j), v10 = node(i + 1, j), v11 = node(i + 1, j + 1),
                v01 = node(i, j + 1);
      faces.push_back({v00, v10, v11});
      faces.push_back({v00, v11, v01});
    }
  return faces;
}

void zip_rings(const Ring& a, const Ring& b, std::vector<Face>& faces) {
  const int na = static_cast<int>(a.turns.size()), nb = static_cast<int>(b.turns.size());
  // Unwrapped angles: ring a from its vertex 0; ring b from its last vertex not after a's vertex 0.
  auto alpha = [&](int i) { return a.turns[i % na] + (i / na); };
  auto b_unwrapped = [&](int k) {  // any integer k
    const int m = ((k % nb) + nb) % nb;
    const int wraps = (k - m) / nb;
    return b.turns[m] + wraps;
  };
  int k0 = nb - 1;
  while (k0 >= 0 && b.turns[k0] > a.turns[0]) --k0;  // k0 = -1: b's last vertex minus a turn
  auto beta = [&](int k) { return b_unwrapped(k0 + k); };
  auto b_index = [&](int k) { return b.first + (((k0 + k) % nb) + nb) % nb; };
  auto a_index = [&](int i) { return a.first + i % na; };
  int i = 0, k = 0;
  while (i < na || k < nb) {
    if (k == nb || (i < na && alpha(i + 1) <= beta(k + 1))) {
      faces.push_back({a_index(i), a_index(i + 1), b_index(k)});
      ++i;
    } else {
      faces.push_back({a_index(i), b_index(k + 1), b_index(k)});
      ++k;
    }
  }
}

void pole_below(int pole, const Ring& b, std::vector<Face>& faces) {
  const int nb = static_cast<int>(b.turns.size());
  for (int k = 0; k < nb; ++k) faces.push_back({pole, b.first + (k + 1) % nb, b.first + k});
}

void pole_above(const Ring& a, int pole, std::vector<Face>& faces) {
  const int na = static_cast<int>(a.turns.size());
  for (int i = 0; i < na; ++i) faces.push_back({a.first + i, a.first + (i + 1) % na, pole});
}

std::vector<double> even_turns(int count, double offset) {
  std::vector<double> t(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) t[j] = (j + offset) / count;
  return t;
}

}  // namespace curv::detail
