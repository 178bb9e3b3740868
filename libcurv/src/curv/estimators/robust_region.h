#pragma once
// Private to the robust estimator (robust.cpp): the bounded Dijkstra of the operating region
// (neighborhoods/bounded_dijkstra.h, as GeodesicBall::gather) with the mesh's edge lengths
// computed once per call instead of once per relaxation. It returns exactly what GeodesicBall
// returns: the same vertices in the same order with the same distances (each edge length is the
// same expression, (p_w - p_v).norm(), evaluated once per directed edge of the adjacency lists).
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/neighborhoods/neighborhoods.h"

#include <vector>

namespace curv::detail {

//! Length of every directed edge, in the order of MeshTopology::vertex_neighbors (slot s of the
//! adjacency lists: s = &vertex_neighbors(v)[k] - &vertex_neighbors(0)[0]).
class EdgeLengths {
 public:
  //! Computed in parallel on `threads` threads (0: all cores).
  EdgeLengths(const Surface& mesh, const MeshTopology& topology, int threads);
  const double* of(int v) const {
    return len_.data() + (topology_->vertex_neighbors(v).data() - base_);
  }

 private:
  const MeshTopology* topology_;
  const int* base_;
  std::vector<double> len_;
};

//! Reusable workspace of the bounded Dijkstra; one per thread.
class RegionBall {
 public:
  explicit RegionBall(int num_vertices);
  //! As GeodesicBall::gather: all vertices within edge-path distance <= radius of `center`, the
  //! centre first, then by increasing distance (ties by index). Clears `out` first.
  void gather(const MeshTopology& topology, const EdgeLengths& lengths, int center, double radius,
              std::vector<Neighbor>& out);

 private:
  struct Entry {
    double d;
    int v;
  };
  std::vector<double> dist_;
  std::vector<int> touched_;
  std::vector<Entry> queue_;
};

}  // namespace curv::detail
