#include "curv/core/make_surface.h"

#include "curv/core/fan_triangulation.h"
#include "curv/core/validate.h"

#include <string>
#include <utility>

namespace curv {

namespace {

std::string vec_text(const Vec3& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
         ")";
}

}  // namespace

void detail::check_face_indices(const Surface& mesh) {
  const int n = mesh.num_vertices();
  for (size_t t = 0; t < mesh.faces.size(); ++t)
    for (int v : mesh.faces[t])
      if (v < 0 || v >= n)
        throw InputError("face " + std::to_string(t) + ": vertex index " + std::to_string(v) +
                         " out of range (" + std::to_string(n) + " vertices)");
}

void validate_surface(const Surface& s) {
  const int n = s.num_vertices();
  for (int i = 0; i < n; ++i)
    if (!s.positions[i].allFinite())
      throw InputError("vertex " + std::to_string(i) + ": position is not finite " +
                       vec_text(s.positions[i]));
  if (!s.normals.empty()) {
    if (s.normals.size() != s.positions.size())
      throw InputError(std::to_string(s.normals.size()) + " normals for " + std::to_string(n) +
                       " vertices");
    for (int i = 0; i < n; ++i)
      if (!s.normals[i].allFinite())
        throw InputError("vertex " + std::to_string(i) + ": normal is not finite " +
                         vec_text(s.normals[i]));
  }
  if (!s.is_mesh()) {
    if (!s.faces.empty())
      throw InputError("a point cloud with " + std::to_string(s.faces.size()) + " faces");
    return;
  }
  detail::check_face_indices(s);
  if (!s.face_source.empty()) {
    if (s.face_source.size() != s.faces.size())
      throw InputError(std::to_string(s.face_source.size()) + " face sources for " +
                       std::to_string(s.faces.size()) + " faces");
    for (size_t t = 0; t < s.face_source.size(); ++t) {
      const int p = s.face_source[t];
      if (p < 0 || (s.input_face_count > 0 && p >= s.input_face_count))
        throw InputError("face " + std::to_string(t) + ": source polygon " + std::to_string(p) +
                         " out of range (" + std::to_string(s.input_face_count) + " polygons)");
    }
  }
}

Surface make_mesh(std::vector<Vec3> positions, std::vector<Face> faces) {
  Surface s;
  s.kind = SurfaceKind::mesh;
  s.positions = std::move(positions);
  s.faces = std::move(faces);
  set_identity_face_source(s);
  validate_surface(s);
  return s;
}

Surface make_mesh(std::vector<Vec3> positions, const std::vector<std::vector<int>>& polygons) {
  Surface s;
  s.kind = SurfaceKind::mesh;
  s.positions = std::move(positions);
  for (size_t p = 0; p < polygons.size(); ++p) {
    const auto& c = polygons[p];
    if (c.size() < 3)
      throw InputError("polygon " + std::to_string(p) + ": " + std::to_string(c.size()) +
                       " corners (at least 3 needed)");
    detail::add_polygon(s, c.data(), c.size(), static_cast<int>(p));
  }
  s.input_face_count = static_cast<int>(polygons.size());
  validate_surface(s);
  return s;
}

Surface make_point_cloud(std::vector<Vec3> positions, std::vector<Vec3> normals) {
  Surface s;
  s.kind = SurfaceKind::point_cloud;
  s.positions = std::move(positions);
  s.normals = std::move(normals);
  validate_surface(s);
  return s;
}

}  // namespace curv
