#pragma once
//! \file
//! Neighbourhood gathering, apart from fitting, so every estimator serves meshes and point
//! clouds alike: rings and bounded geodesic (Dijkstra) balls on meshes, k-nearest neighbours and
//! radius queries on points (nanoflann kd-tree).
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/export.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace curv {

//! A neighbour and its distance from the centre.
struct Neighbor {
  int index;
  double distance;
};

//! Reusable workspace for bounded Dijkstra along mesh edges; one per thread. Queries cost
//! O(k log k) in the number k of vertices reached (a sorted array for the small frontiers of a
//! few edge lengths, a binary heap beyond), with no per-query allocation once warm (the
//! internal arrays and `out` keep their capacity; only the entries a query touched are reset).
class CURV_API GeodesicBall {
 public:
  //! \throw UsageError if num_vertices < 0.
  explicit GeodesicBall(int num_vertices);
  //! All vertices within edge-path distance <= radius of `center` (edge lengths are Euclidean
  //! lengths of mesh edges), centre first (distance 0), then in order of increasing distance
  //! (ties by index). Clears `out` first. Only vertices connected to the centre are reached.
  //! `max_work` > 0 bounds the work: the search stops before the vertex whose edges would take
  //! the edges relaxed from vertices other than the centre past it (a hub of a fan-triangulated
  //! polygon), and `out` is then every vertex nearer than that vertex. Returns that vertex's
  //! distance, or +infinity when the whole radius was searched.
  //! \throw UsageError if the mesh or topology size differs from the workspace's, `center` is out
  //! of range, or radius is negative or NaN.
  double gather(const Surface& mesh, const MeshTopology& topology, int center, double radius,
                std::vector<Neighbor>& out, std::size_t max_work = 0);

 private:
  struct Entry {
    double d;
    int v;
  };
  std::vector<double> dist_;
  std::vector<int> touched_;
  std::vector<Entry> queue_;
};

//! Vertices within `rings` edge hops of `center` (centre excluded), in increasing index.
//! `scratch_mark` must hold only zeros (or be empty: it is grown with zeros to the vertex count);
//! it is left all zero, so one scratch array serves many calls. \throw UsageError if `center` is
//! out of range or rings < 0. `max_points` > 0 stops the search once that many are found (the
//! rings nearest in hops first): a hub of valence n would otherwise make every 2-ring around it
//! cost O(n). Returns whether the cap left out a vertex of the rings.
CURV_API bool k_ring(const MeshTopology& topology, int center, int rings, std::vector<int>& out,
                     std::vector<int>& scratch_mark, std::size_t max_points = 0);

//! A kd-tree (nanoflann) over a fixed point set (the positions are copied). Queries are const and
//! safe to run concurrently from several threads. Results are deterministic: the k nearest are
//! the first k by (squared distance, index), whatever the tree's traversal order (exact ties are
//! decided by index whenever the squared distances are computed exactly, e.g. on integer grids).
class CURV_API PointIndex {
 public:
  explicit PointIndex(const std::vector<Vec3>& points);
  ~PointIndex();
  PointIndex(PointIndex&&) noexcept;
  PointIndex& operator=(PointIndex&&) noexcept;

  //! The k nearest points to points[i] other than i itself, by increasing distance (ties by
  //! index). Fewer when the set is smaller.
  //! \throw UsageError if i is out of range.
  void knn_of(int i, int k, std::vector<Neighbor>& out) const;
  //! The k nearest points to q (a point at q itself included), by increasing distance (ties by
  //! index). Fewer when the set is smaller; none when k <= 0.
  void knn(const Vec3& q, int k, std::vector<Neighbor>& out) const;
  //! All points within Euclidean distance <= radius of q (inclusive: squared distance <=
  //! radius^2), by increasing distance (ties by index). Distances are true (not squared)
  //! distances. Empty for a negative or NaN radius.
  void radius(const Vec3& q, double radius, std::vector<Neighbor>& out) const;

  //! Number of points.
  int size() const;
  //! The stored copy of point i.
  const Vec3& point(int i) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Mean distance from each point to its 6 nearest other points (the paper's scale of the operating
//! region). Meshes and clouds alike use Euclidean distance on positions. Entry i is for point i of
//! the index, for i < num_points; 0 for a point with no other point. Runs in parallel (OpenMP),
//! results independent of the thread count.
//! \throw UsageError if num_points is negative or exceeds index.size(), or k <= 0.
CURV_API std::vector<double> mean_knn_distance(const PointIndex& index, int num_points, int k = 6);

}  // namespace curv
