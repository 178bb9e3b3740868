#include "curv/estimators/robust_region.h"

#include "curv/core/huge_page_hint.h"
#include "curv/core/parallel.h"

#include <algorithm>
#include <limits>

namespace curv::detail {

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
  queue_.reserve(256);
}

// GeodesicBall's algorithm (a label-setting Dijkstra: pop the least (distance, index) entry,
// skip it if stale, relax its edges) with another priority queue. The regions are small (~30
// settled vertices), so the queue is an array kept sorted by (distance, index) from `head` on,
// an entry inserted by shifting the larger ones up: the new distances are mostly among the
// largest, so there are few shifts and the branches are predictable. The entries are distinct (a
// vertex is queued again only at a smaller distance), so any queue that pops the least entry
// pops the same sequence: the same vertices, distances and order as GeodesicBall. A frontier
// beyond kSortedMax entries (a radius of many edge lengths) turns the rest of the queue into a
// binary heap, so that insertions stay logarithmic. The output is sorted only when the pops came
// out of (distance, index) order (ties through zero-length or absorbed edges).
void RegionBall::gather(const MeshTopology& topology, const EdgeLengths& lengths, int center,
                        double radius, std::vector<Neighbor>& out) {
  constexpr size_t kSortedMax = 64;
  out.clear();
  touched_.clear();
  queue_.clear();
  double* const dist = dist_.data();
  dist[center] = 0.0;
  touched_.push_back(center);
  queue_.push_back({0.0, center});
  size_t head = 0;
  bool sorted = true;  // out[1..] in (distance, index) order so far
  auto before = [](double d, int v, const Entry& e) { return d < e.d || (d == e.d && v < e.v); };
  // Settles a popped entry unless it is stale, and relaxes its edges: `queue` takes each entry
  // that improves a distance.
  auto settle = [&](const Entry e, auto&& queue) {  // e by value: queue may reallocate
    if (e.d > dist[e.v]) return;  // stale
    if (out.size() > 1) {
      const Neighbor& last = out.back();
      if (e.d < last.distance || (e.d == last.distance && e.v < last.index)) sorted = false;
    }
    out.push_back({e.v, e.d});
    const auto nb = topology.vertex_neighbors(e.v);
    const double* len = lengths.of(e.v);
    for (size_t k = 0; k < nb.size(); ++k) {
      const int w = nb[k];
      const double nd = e.d + len[k];
      if (nd > radius || !(nd < dist[w])) continue;
      if (dist[w] == kInf) touched_.push_back(w);
      dist[w] = nd;
      queue(Entry{nd, w});
    }
  };
  // Sorted-array phase: insertion by shifting the larger entries up.
  auto insert_sorted = [&](const Entry& x) {
    size_t i = queue_.size();
    queue_.push_back(x);
    Entry* q = queue_.data();
    while (i > head && before(x.d, x.v, q[i - 1])) {
      q[i] = q[i - 1];
      --i;
    }
    q[i] = x;
  };
  bool heap = false;
  while (head < queue_.size()) {
    settle(queue_[head++], insert_sorted);
    if (queue_.size() - head > kSortedMax) {
      heap = true;
      break;
    }
  }
  if (heap) {
    // Binary-heap phase on the remaining entries: a min-heap on (distance, index).
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head));
    const auto greater = [](const Entry& a, const Entry& b) {
      return a.d != b.d ? a.d > b.d : a.v > b.v;
    };
    auto push_heap = [&](const Entry& x) {
      queue_.push_back(x);
      std::push_heap(queue_.begin(), queue_.end(), greater);
    };
    std::make_heap(queue_.begin(), queue_.end(), greater);
    while (!queue_.empty()) {
      std::pop_heap(queue_.begin(), queue_.end(), greater);
      const Entry e = queue_.back();
      queue_.pop_back();
      settle(e, push_heap);
    }
  }
  if (!sorted) std::sort(out.begin() + 1, out.end(), by_distance_then_index);
  for (int v : touched_) dist[v] = kInf;
  touched_.clear();
}

}  // namespace curv::detail
