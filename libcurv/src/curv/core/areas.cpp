#include "curv/core/areas.h"

namespace curv {

std::vector<std::array<double, 3>> corner_areas(const Surface& mesh) {
  std::vector<std::array<double, 3>> corners(mesh.faces.size(), {0.0, 0.0, 0.0});
  for (size_t fi = 0; fi < mesh.faces.size(); ++fi) {
    const auto& f = mesh.faces[fi];
    // e[i] is the edge opposite corner i.
    const Vec3 e[3] = {mesh.positions[f[2]] - mesh.positions[f[1]],
                       mesh.positions[f[0]] - mesh.positions[f[2]],
                       mesh.positions[f[1]] - mesh.positions[f[0]]};
    const double area = 0.5 * e[0].cross(e[1]).norm();
    if (!(area > 0.0)) continue;
    const double l2[3] = {e[0].squaredNorm(), e[1].squaredNorm(), e[2].squaredNorm()};
    // Barycentric weights of the circumcentre; a non-positive one marks the obtuse corner.
    const double ew[3] = {l2[0] * (l2[1] + l2[2] - l2[0]), l2[1] * (l2[2] + l2[0] - l2[1]),
                          l2[2] * (l2[0] + l2[1] - l2[2])};
    auto& c = corners[fi];
    bool obtuse = false;
    for (int i = 0; i < 3; ++i) {
      if (ew[i] <= 0.0) {
        c[i] = 0.5 * area;
        c[(i + 1) % 3] = 0.25 * area;
        c[(i + 2) % 3] = 0.25 * area;
        obtuse = true;
        break;
      }
    }
    if (!obtuse) {
      // Voronoi area of corner i: (|e_j|^2 cot(angle_j) + |e_k|^2 cot(angle_k)) / 8, written with
      // the circumcentre's barycentric weights.
      const double scale = 0.5 * area / (ew[0] + ew[1] + ew[2]);
      for (int i = 0; i < 3; ++i) c[i] = scale * (ew[(i + 1) % 3] + ew[(i + 2) % 3]);
    }
  }
  return corners;
}

std::vector<double> vertex_areas(const Surface& mesh,
                                 const std::vector<std::array<double, 3>>& corners) {
  std::vector<double> areas(mesh.positions.size(), 0.0);
  for (size_t fi = 0; fi < mesh.faces.size(); ++fi)
    for (int i = 0; i < 3; ++i) areas[mesh.faces[fi][i]] += corners[fi][i];
  return areas;
}

}  // namespace curv
