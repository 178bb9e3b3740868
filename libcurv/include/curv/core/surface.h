#pragma once
//! \file
//! The surface types every estimator takes: a triangle mesh or a point cloud, held in plain
//! arrays (no OpenMesh in public headers), in double precision.
#include "curv/export.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace curv {

using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;  //!< vertex indices, counter-clockwise seen from outside

enum class SurfaceKind : std::uint8_t { mesh, point_cloud };

//! A triangle mesh or a point cloud. Vertex i is the i-th vertex (or point) of the input file;
//! polygons of the file are fan-triangulated and `face_source[t]` names the input face that
//! triangle t came from, so per-face outputs (segmentation labels) can be written in input order.
//! The input faces are numbered in file order: each polygon is one, and so is each triangle of a
//! PLY triangle strip (the strips' degenerate glue triangles are dropped, not numbered).
struct Surface {
  SurfaceKind kind = SurfaceKind::mesh;
  std::vector<Vec3> positions;
  std::vector<Face> faces;       //!< empty for point clouds
  std::vector<Vec3> normals;     //!< normals given by the input, or empty
  std::vector<int> face_source;  //!< triangle -> index of its input face (size == faces.size())
  int input_face_count = 0;      //!< number of input faces (== faces.size() if all triangles)
  std::string source;            //!< file it was read from, for messages ("" if generated)

  bool is_mesh() const { return kind == SurfaceKind::mesh; }
  bool has_normals() const { return !normals.empty(); }
  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_faces() const { return static_cast<int>(faces.size()); }
};

//! Sets face_source to the identity and input_face_count to the face count (for generated meshes).
CURV_API void set_identity_face_source(Surface& surface);

//! Axis-aligned bounding box diagonal length (0 for fewer than two distinct points).
CURV_API double bounding_box_diagonal(const std::vector<Vec3>& positions);

//! Median length of the mesh's unique edges (0 when there are no faces).
CURV_API double median_edge_length(const Surface& mesh);

//! Mean length of the mesh's unique edges (0 when there are no faces).
CURV_API double mean_edge_length(const Surface& mesh);

}  // namespace curv
