#pragma once
//! \file
//! Mesh connectivity from a Surface's face list: vertex -> faces, vertex -> neighbours, unique
//! edges with their faces, boundary and non-manifold flags (all but the first built on first
//! use). Works on any face soup, manifold or not: non-manifold configurations are reported, never
//! rewritten.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

namespace curv {

namespace detail {
struct TopologyAccess;  // libcurv-internal access (src/curv/core/topology_access.h)
}  // namespace detail

struct Edge {
  int v0 = -1, v1 = -1;  //!< v0 < v1
  int f0 = -1, f1 = -1;  //!< first two incident faces (-1 if absent)
  int face_count = 0;    //!< 1 boundary, 2 interior, > 2 non-manifold
};

//! Thread-safe: the const members may be called from any number of threads at once. The edge
//! structures (edges, vertex neighbours and edges, face edges: ~130 MB of the ~160 MB at 1M
//! vertices) and the boundary and non-manifold flags and counts are built on first use, so that
//! callers who need only the vertex -> face lists (the `rusinkiewicz` estimator, the vertex
//! normals) never pay for them; the first call that needs them builds them, the others wait. A
//! topology holds what it needs of the mesh's faces (one byte a face) and does not refer to the
//! Surface it was built from.
class CURV_API MeshTopology {
 public:
  //! \throw UsageError if `mesh` is not a mesh, InputError for a face index outside
  //! [0, num_vertices()) (a caller-built mesh; the readers refuse such files).
  explicit MeshTopology(const Surface& mesh);
  MeshTopology(const MeshTopology& other);
  //! A moved-from topology may only be assigned to or destroyed.
  MeshTopology(MeshTopology&& other) noexcept;
  MeshTopology& operator=(const MeshTopology& other);
  MeshTopology& operator=(MeshTopology&& other) noexcept;
  ~MeshTopology();

  int num_vertices() const { return static_cast<int>(vf_offset_.size()) - 1; }
  int num_edges() const { return flags().num_edges; }

  //! Faces incident to vertex v, in increasing face index.
  std::span<const int> vertex_faces(int v) const {
    return {vf_.data() + vf_offset_[v], vf_.data() + vf_offset_[v + 1]};
  }
  //! Vertices sharing an edge with v, in increasing index.
  std::span<const int> vertex_neighbors(int v) const {
    const EdgeData& e = edge_data();
    return {e.vv.data() + e.vv_offset[v], e.vv.data() + e.vv_offset[v + 1]};
  }
  //! Edge indices incident to v, parallel to vertex_neighbors(v).
  std::span<const int> vertex_edges(int v) const {
    const EdgeData& e = edge_data();
    return {e.ve.data() + e.vv_offset[v], e.ve.data() + e.vv_offset[v + 1]};
  }
  const std::vector<Edge>& edges() const { return edge_data().edges; }
  //! Index of the edge (a, b), or -1.
  int find_edge(int a, int b) const;
  //! The three edge indices of face f, edge i opposite corner i.
  const std::array<int, 3>& face_edges(int f) const { return edge_data().fe[f]; }

  bool is_referenced(int v) const { return vf_offset_[v + 1] > vf_offset_[v]; }
  bool is_boundary_vertex(int v) const { return flags().boundary_vertex[v] != 0; }
  //! A vertex whose incident faces do not form one edge-connected fan, or that touches a
  //! non-manifold edge.
  bool is_nonmanifold_vertex(int v) const { return flags().nonmanifold_vertex[v] != 0; }

  int num_boundary_edges() const { return flags().boundary_edges; }
  int num_nonmanifold_edges() const { return flags().nonmanifold_edges; }
  int num_nonmanifold_vertices() const { return flags().nonmanifold_vertices; }
  int num_unreferenced_vertices() const { return unreferenced_; }
  //! Faces whose three indices are not distinct.
  int num_degenerate_faces() const { return degenerate_faces_; }

 private:
  friend struct detail::TopologyAccess;
  //! Built on first use (edge_data()).
  struct EdgeData {
    std::vector<int> vv_offset, vv, ve;
    std::vector<Edge> edges;
    std::vector<std::array<int, 3>> fe;
  };
  //! Built with the edge structures, or before them from a transient copy of the edges (the
  //! reader's counts, detail::TopologyAccess::make_flags).
  struct Flags {
    std::vector<unsigned char> boundary_vertex, nonmanifold_vertex;
    int num_edges = 0, boundary_edges = 0, nonmanifold_edges = 0, nonmanifold_vertices = 0;
  };
  //! The lazily built parts and what guards them.
  struct Lazy {
    EdgeData edges;
    Flags flags;
    std::atomic<bool> edges_ready{false}, flags_ready{false};
    std::mutex mutex;  // held while building either
  };

  const EdgeData& edge_data() const {
    if (!lazy_->edges_ready.load(std::memory_order_acquire)) [[unlikely]]
      build_edge_data();
    return lazy_->edges;
  }
  const Flags& flags() const {
    if (!lazy_->flags_ready.load(std::memory_order_acquire)) [[unlikely]]
      build_edge_data();
    return lazy_->flags;
  }
  //! Builds the edge structures (and the flags, if not built yet), once.
  void build_edge_data() const;
  //! The flags and counts from the edges and the vertex -> edge lists (under the mutex).
  void set_flags(const std::vector<Edge>& edges, std::span<const int> ve_offset,
                 std::span<const int> ve) const;
  //! The faces again, from the vertex -> face lists and `corners_` (for the lazy builds).
  std::vector<std::array<int, 3>> faces() const;

  std::vector<int> vf_offset_, vf_;
  //! Per face: corner i is the ((corners_[f] >> 2 i) & 3)-th smallest of its distinct vertices.
  std::vector<unsigned char> corners_;
  int unreferenced_ = 0, degenerate_faces_ = 0;
  std::unique_ptr<Lazy> lazy_;
};
}  // namespace curv
