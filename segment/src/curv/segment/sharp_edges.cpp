#include "curv/segment/sharp_edges.h"

#include "curv/core/error.h"
#include "curv/core/union_find.h"
#include "curv/normals/normals.h"

#include <cmath>
#include <numbers>

namespace curv::segment {

std::vector<unsigned char> detect_sharp_edges(const Surface& mesh, const MeshTopology& topology,
                                              const SharpEdgeOptions& options) {
  if (topology.num_vertices() != mesh.num_vertices())
    throw UsageError("detect_sharp_edges: the topology does not describe this mesh");
  if (!std::isfinite(options.angle_degrees) || options.angle_degrees < 0.0)
    throw UsageError("detect_sharp_edges: the sharp angle must be finite and >= 0 degrees");
  const auto& edges = topology.edges();
  const int ne = topology.num_edges();
  std::vector<unsigned char> sharp(ne, 0);
  const std::vector<Vec3> normals = face_normals(mesh);
  const bool angle_test = options.angle_degrees < 180.0;
  const double cos_limit = std::cos(options.angle_degrees * std::numbers::pi / 180.0);
  const bool has_source = mesh.face_source.size() == mesh.faces.size();

  // Wing normals: the area-weighted normal of a face and its other two edge neighbours.
  std::vector<double> area(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& fv = mesh.faces[f];
    area[f] = 0.5 * (mesh.positions[fv[1]] - mesh.positions[fv[0]])
                        .cross(mesh.positions[fv[2]] - mesh.positions[fv[0]])
                        .norm();
  }
  auto wing = [&](int f, int e_skip) {
    Vec3 n = area[f] * normals[f];
    for (int i = 0; i < 3; ++i) {
      const int e = topology.face_edges(f)[i];
      if (e < 0 || e == e_skip) continue;
      const Edge& ed = edges[e];
      if (ed.face_count != 2) continue;
      const int o = ed.f0 == f ? ed.f1 : ed.f0;
      n += area[o] * normals[o];
    }
    const double len = n.norm();
    return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
  };

  std::vector<unsigned char> by_angle(ne, 0);
  for (int e = 0; e < ne; ++e) {
    const Edge& ed = edges[e];
    if (ed.face_count != 2) {
      sharp[e] = 1;
      continue;
    }
    if (has_source && mesh.face_source[ed.f0] == mesh.face_source[ed.f1]) continue;
    if (!angle_test) continue;
    const Vec3& n0 = normals[ed.f0];
    const Vec3& n1 = normals[ed.f1];
    if (n0.squaredNorm() == 0.0 || n1.squaredNorm() == 0.0) continue;
    if (n0.dot(n1) >= cos_limit) continue;
    // Confirmed by the wings, so a noisy sliver does not make a crease.
    const Vec3 w0 = wing(ed.f0, e), w1 = wing(ed.f1, e);
    if (w0.squaredNorm() > 0.0 && w1.squaredNorm() > 0.0 && w0.dot(w1) >= cos_limit) continue;
    by_angle[e] = 1;
  }

  // Feature lines: components of angle-sharp edges through shared vertices.
  const int nv = mesh.num_vertices();
  curv::detail::UnionFind lines(nv);
  for (int e = 0; e < ne; ++e)
    if (by_angle[e]) lines.unite(edges[e].v0, edges[e].v1);
  std::vector<int> line_edges(nv, 0);
  for (int e = 0; e < ne; ++e)
    if (by_angle[e]) ++line_edges[lines.find(edges[e].v0)];
  for (int e = 0; e < ne; ++e)
    if (by_angle[e] && line_edges[lines.find(edges[e].v0)] >= options.min_line_edges) sharp[e] = 1;
  return sharp;
}

}  // namespace curv::segment
