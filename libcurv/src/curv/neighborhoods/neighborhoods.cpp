#include "curv/neighborhoods/neighborhoods.h"
#include "curv/neighborhoods/bounded_dijkstra.h"
#include "curv/neighborhoods/radius_set.h"

#include "curv/core/error.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace curv {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool by_distance_then_index(const Neighbor& a, const Neighbor& b) {
  return a.distance != b.distance ? a.distance < b.distance : a.index < b.index;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// GeodesicBall

GeodesicBall::GeodesicBall(int num_vertices) {
  if (num_vertices < 0) throw UsageError("GeodesicBall: negative vertex count");
  dist_.assign(static_cast<size_t>(num_vertices), kInf);
  touched_.reserve(64);
  queue_.reserve(256);
}

double GeodesicBall::gather(const Surface& mesh, const MeshTopology& topology, int center,
                            double radius, std::vector<Neighbor>& out, std::size_t max_work) {
  out.clear();
  const int nv = static_cast<int>(dist_.size());
  if (topology.num_vertices() != nv || mesh.num_vertices() != nv)
    throw UsageError("GeodesicBall: workspace built for " + std::to_string(nv) +
                     " vertices, mesh has " + std::to_string(mesh.num_vertices()));
  if (center < 0 || center >= nv)
    throw UsageError("GeodesicBall: centre " + std::to_string(center) + " out of range");
  if (!(radius >= 0.0)) throw UsageError("GeodesicBall: radius must be >= 0");

  const auto& pos = mesh.positions;
  return detail::bounded_dijkstra(
      topology, center, radius,
      [&](int v, std::size_t k) { return (pos[topology.vertex_neighbors(v)[k]] - pos[v]).norm(); },
      dist_, touched_, queue_, out, max_work);
}

// ---------------------------------------------------------------------------------------------
// k_ring

bool k_ring(const MeshTopology& topology, int center, int rings, std::vector<int>& out,
            std::vector<int>& scratch_mark, std::size_t max_points) {
  const std::size_t cap = max_points > 0 ? max_points : std::numeric_limits<std::size_t>::max();
  out.clear();
  const int nv = topology.num_vertices();
  if (center < 0 || center >= nv)
    throw UsageError("k_ring: centre " + std::to_string(center) + " out of range");
  if (rings < 0) throw UsageError("k_ring: negative ring count");
  if (static_cast<int>(scratch_mark.size()) < nv) scratch_mark.resize(nv, 0);

  // Breadth-first, one ring at a time; `out` doubles as the queue. `cut`: a vertex of the rings
  // was left out at the cap.
  bool cut = false;
  const auto visit = [&](int w) {
    if (scratch_mark[w]) return true;
    if (out.size() >= cap) {
      cut = true;
      return false;
    }
    scratch_mark[w] = 1;
    out.push_back(w);
    return true;
  };
  scratch_mark[center] = 1;
  size_t ring_begin = 0;
  for (int r = 0; r < rings && !cut; ++r) {
    const size_t ring_end = out.size();
    if (r == 0) {
      for (int w : topology.vertex_neighbors(center))
        if (!visit(w)) break;
    } else {
      for (size_t i = ring_begin; i < ring_end && !cut; ++i)
        for (int w : topology.vertex_neighbors(out[i]))
          if (!visit(w)) break;
    }
    if (out.size() == ring_end) break;  // nothing new: the component is exhausted
    ring_begin = ring_end;
  }
  scratch_mark[center] = 0;
  for (int v : out) scratch_mark[v] = 0;
  std::sort(out.begin(), out.end());
  return cut;
}

// ---------------------------------------------------------------------------------------------
// PointIndex

namespace {

// nanoflann dataset adaptor over a vector of Vec3.
struct PointCloudAdaptor {
  const std::vector<Vec3>* points;
  size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(size_t idx, size_t dim) const {
    return (*points)[idx][static_cast<int>(dim)];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloudAdaptor>,
                                        PointCloudAdaptor, 3, std::uint32_t>;

// k nearest by (squared distance, index), lexicographically, optionally excluding one index. The
// reported worst distance is nudged up by one ulp so that nanoflann's strict `dist < worst` test
// lets equal-distance candidates through; addPoint then decides ties by index. This makes the
// selected set independent of the tree's traversal order.
class TieAwareKnnSet {
 public:
  TieAwareKnnSet(size_t capacity, std::uint32_t exclude, std::uint32_t* idx, double* d2)
      : capacity_(capacity), exclude_(exclude), idx_(idx), d2_(d2) {}
  size_t size() const { return count_; }
  bool full() const { return count_ == capacity_; }
  double worstDist() const { return worst_; }
  bool addPoint(double dist, std::uint32_t index) {
    if (index == exclude_) return true;
    size_t i = count_;
    if (full()) {
      const double wd = d2_[count_ - 1];
      if (dist > wd || (dist == wd && index > idx_[count_ - 1])) return true;
      --i;  // the current worst drops out
    } else {
      ++count_;
    }
    // Insertion by (dist, index) from the back.
    while (i > 0 && (d2_[i - 1] > dist || (d2_[i - 1] == dist && idx_[i - 1] > index))) {
      idx_[i] = idx_[i - 1];
      d2_[i] = d2_[i - 1];
      --i;
    }
    idx_[i] = index;
    d2_[i] = dist;
    if (full()) worst_ = std::nextafter(d2_[count_ - 1], kInf);
    return true;
  }

 private:
  size_t capacity_;
  size_t count_ = 0;
  std::uint32_t exclude_;
  std::uint32_t* idx_;
  double* d2_;
  double worst_ = kInf;
};

using detail::InclusiveRadiusSet;

constexpr std::uint32_t kNoExclude = std::numeric_limits<std::uint32_t>::max();

}  // namespace

// Hidden: nested in an exported class, the implementation would otherwise export the
// thread-local scratch of knn() with it.
struct __attribute__((visibility("hidden"))) PointIndex::Impl {
  std::vector<Vec3> points;
  PointCloudAdaptor adaptor;
  KdTree tree;

  explicit Impl(const std::vector<Vec3>& p)
      : points(p),
        adaptor{&points},
        tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}

  void knn(const double* q, int k, std::uint32_t exclude, std::vector<Neighbor>& out) const {
    out.clear();
    if (k <= 0 || points.empty()) return;
    k = static_cast<int>(std::min<size_t>(static_cast<size_t>(k), points.size()));
    // Thread-local scratch: queries run concurrently from OpenMP loops.
    thread_local std::vector<std::uint32_t> idx;
    thread_local std::vector<double> d2;
    if (idx.size() < static_cast<size_t>(k)) {
      idx.resize(static_cast<size_t>(k));
      d2.resize(static_cast<size_t>(k));
    }
    TieAwareKnnSet set(static_cast<size_t>(k), exclude, idx.data(), d2.data());
    tree.findNeighbors(set, q, nanoflann::SearchParams());
    out.reserve(set.size());
    for (size_t i = 0; i < set.size(); ++i)
      out.push_back({static_cast<int>(idx[i]), std::sqrt(d2[i])});
  }
};

PointIndex::PointIndex(const std::vector<Vec3>& points) {
  if (points.size() >= static_cast<size_t>(std::numeric_limits<int>::max()))
    throw UsageError("PointIndex: too many points");
  impl_ = std::make_unique<Impl>(points);
}
PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

int PointIndex::size() const { return static_cast<int>(impl_->points.size()); }

const Vec3& PointIndex::point(int i) const { return impl_->points[static_cast<size_t>(i)]; }

void PointIndex::knn_of(int i, int k, std::vector<Neighbor>& out) const {
  if (i < 0 || i >= size())
    throw UsageError("PointIndex::knn_of: point " + std::to_string(i) + " out of range");
  impl_->knn(impl_->points[static_cast<size_t>(i)].data(), k, static_cast<std::uint32_t>(i), out);
}

void PointIndex::knn(const Vec3& q, int k, std::vector<Neighbor>& out) const {
  impl_->knn(q.data(), k, kNoExclude, out);
}

void PointIndex::radius(const Vec3& q, double radius, std::vector<Neighbor>& out) const {
  out.clear();
  if (!(radius >= 0.0) || impl_->points.empty()) return;
  InclusiveRadiusSet set(radius * radius, out);
  impl_->tree.findNeighbors(set, q.data(), nanoflann::SearchParams());
  // Order by squared distance then index (exact), then report true distances.
  std::sort(out.begin(), out.end(), by_distance_then_index);
  for (auto& n : out) n.distance = std::sqrt(n.distance);
}

std::vector<double> mean_knn_distance(const PointIndex& index, int num_points, int k) {
  if (num_points < 0 || num_points > index.size())
    throw UsageError("mean_knn_distance: " + std::to_string(num_points) +
                     " points requested from an index of " + std::to_string(index.size()));
  if (k <= 0) throw UsageError("mean_knn_distance: k must be positive");
  std::vector<double> result(static_cast<size_t>(num_points), 0.0);
#pragma omp parallel
  {
    std::vector<Neighbor> nb;
#pragma omp for schedule(static)
    for (int i = 0; i < num_points; ++i) {
      index.knn_of(i, k, nb);
      double s = 0.0;
      for (const auto& n : nb) s += n.distance;
      result[i] = nb.empty() ? 0.0 : s / static_cast<double>(nb.size());
    }
  }
  return result;
}

}  // namespace curv
