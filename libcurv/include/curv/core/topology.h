#pragma once
//! \file
//! Mesh connectivity built once from a Surface's face list: vertex -> faces, vertex ->
//! neighbours, unique edges with their faces, boundary and non-manifold flags. Works on any face
//! soup, manifold or not: non-manifold configurations are reported, never rewritten.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <span>
#include <vector>

namespace curv {

struct Edge {
  int v0 = -1, v1 = -1;  //!< v0 < v1
  int f0 = -1, f1 = -1;  //!< first two incident faces (-1 if absent)
  int face_count = 0;    //!< 1 boundary, 2 interior, > 2 non-manifold
};

class CURV_API MeshTopology {
 public:
  //! What is kept after construction. `vertex_faces` keeps the vertex -> face lists, the vertex
  //! flags and the counts (all computed as with `all`) and frees the edge structures (edges,
  //! vertex neighbours and edges, face edges: ~130 MB of the ~160 MB at 1M vertices), for callers
  //! that need no more, such as `rusinkiewicz` and the vertex normals.
  enum class Keep { all, vertex_faces };

  //! \throw UsageError if `mesh` is not a mesh.
  explicit MeshTopology(const Surface& mesh, Keep keep = Keep::all);

  int num_vertices() const { return static_cast<int>(vf_offset_.size()) - 1; }
  int num_edges() const { return num_edges_; }
  //! False when built with Keep::vertex_faces: then edges(), vertex_neighbors(), vertex_edges(),
  //! find_edge() and face_edges() must not be called.
  bool has_edges() const { return has_edges_; }

  //! Faces incident to vertex v, in increasing face index.
  std::span<const int> vertex_faces(int v) const {
    return {vf_.data() + vf_offset_[v], vf_.data() + vf_offset_[v + 1]};
  }
  //! Vertices sharing an edge with v, in increasing index.
  std::span<const int> vertex_neighbors(int v) const {
    return {vv_.data() + vv_offset_[v], vv_.data() + vv_offset_[v + 1]};
  }
  //! Edge indices incident to v, parallel to vertex_neighbors(v).
  std::span<const int> vertex_edges(int v) const {
    return {ve_.data() + vv_offset_[v], ve_.data() + vv_offset_[v + 1]};
  }
  const std::vector<Edge>& edges() const { return edges_; }
  //! Index of the edge (a, b), or -1.
  int find_edge(int a, int b) const;
  //! The three edge indices of face f, edge i opposite corner i.
  const std::array<int, 3>& face_edges(int f) const { return fe_[f]; }

  bool is_referenced(int v) const { return vf_offset_[v + 1] > vf_offset_[v]; }
  bool is_boundary_vertex(int v) const { return boundary_vertex_[v] != 0; }
  //! A vertex whose incident faces do not form one edge-connected fan, or that touches a
  //! non-manifold edge.
  bool is_nonmanifold_vertex(int v) const { return nonmanifold_vertex_[v] != 0; }

  int num_boundary_edges() const { return boundary_edges_; }
  int num_nonmanifold_edges() const { return nonmanifold_edges_; }
  int num_nonmanifold_vertices() const { return nonmanifold_vertices_; }
  int num_unreferenced_vertices() const { return unreferenced_; }
  //! Faces whose three indices are not distinct.
  int num_degenerate_faces() const { return degenerate_faces_; }

 private:
  std::vector<int> vf_offset_, vf_;
  std::vector<int> vv_offset_, vv_, ve_;
  std::vector<Edge> edges_;
  std::vector<std::array<int, 3>> fe_;
  std::vector<unsigned char> boundary_vertex_, nonmanifold_vertex_;
  int num_edges_ = 0;
  bool has_edges_ = true;
  int boundary_edges_ = 0, nonmanifold_edges_ = 0, nonmanifold_vertices_ = 0, unreferenced_ = 0,
      degenerate_faces_ = 0;
};

}  // namespace curv
