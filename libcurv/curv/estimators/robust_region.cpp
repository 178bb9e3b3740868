#include "curv/estimators/robust_region.h"

#include "curv/core/parallel.h"
#include "curv/core/huge_pages.h"

#include <algorithm>
#include <functional>
#include <limits>

namespace curv::robust_detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool by_distance_then_index(const Neighbor& a, const Neighbor& b) {
  return a.distance != b.distance ? a.distance < b.distance : a.index < b.index;
}
}  // namespace

EdgeLengths::EdgeLengths(const Surface& mesh, const MeshTopology& topology, int threads)
    : topology_(&topology) {
  const int n = topology.num_vertices();
  base_ = n > 0 ? topology.vertex_neighbors(0).data() : nullptr;
  const size_t slots =
      n > 0 ? static_cast<size_t>(topology.vertex_neighbors(n - 1).data() +
                                  topology.vertex_neighbors(n - 1).size() - base_)
            : 0;
  detail::resize_huge(len_, slots);
  const auto& pos = mesh.positions;
  parallel_for(n, threads, 4096, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const auto nb = topology.vertex_neighbors(v);
      double* out = len_.data() + (nb.data() - base_);
      for (size_t k = 0; k < nb.size(); ++k) out[k] = (pos[nb[k]] - pos[v]).norm();
    }
  });
}

RegionBall::RegionBall(int num_vertices) {
  dist_.assign(static_cast<size_t>(num_vertices), kInf);
  touched_.reserve(64);
  heap_.reserve(64);
}

void RegionBall::gather(const MeshTopology& topology, const EdgeLengths& lengths, int center,
                        double radius, std::vector<Neighbor>& out) {
  out.clear();
  // Min-heap on (distance, index), stale entries skipped when popped: GeodesicBall's algorithm.
  const auto cmp = std::greater<std::pair<double, int>>();
  heap_.clear();
  touched_.clear();
  dist_[center] = 0.0;
  touched_.push_back(center);
  heap_.emplace_back(0.0, center);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const auto [d, v] = heap_.back();
    heap_.pop_back();
    if (d > dist_[v]) continue;  // stale
    out.push_back({v, d});
    const auto nb = topology.vertex_neighbors(v);
    const double* len = lengths.of(v);
    for (size_t k = 0; k < nb.size(); ++k) {
      const int w = nb[k];
      const double nd = d + len[k];
      if (nd > radius || !(nd < dist_[w])) continue;
      if (dist_[w] == kInf) touched_.push_back(w);
      dist_[w] = nd;
      heap_.emplace_back(nd, w);
      std::push_heap(heap_.begin(), heap_.end(), cmp);
    }
  }
  if (!std::is_sorted(out.begin() + 1, out.end(), by_distance_then_index))
    std::sort(out.begin() + 1, out.end(), by_distance_then_index);
  for (int v : touched_) dist_[v] = kInf;
  touched_.clear();
}

}  // namespace curv::robust_detail
