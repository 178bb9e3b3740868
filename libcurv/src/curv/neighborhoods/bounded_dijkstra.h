#pragma once
// Private to libcurv: the bounded Dijkstra along mesh edges behind GeodesicBall::gather
// (neighborhoods.h) and the robust estimator's RegionBall (estimators/robust_region.h), written
// once. The two differ only in where an edge's length comes from (computed per relaxation, or
// looked up in lengths computed once per call); the length is a functor.
#include "curv/core/topology.h"
#include "curv/neighborhoods/neighborhoods.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace curv::detail {

//! All vertices within edge-path distance <= radius of `center` into `out` (cleared first): the
//! centre first, then by increasing distance, ties by index. `length(v, k)` is the length of the
//! edge from v to topology.vertex_neighbors(v)[k]. The buffers are the caller's, reused from call
//! to call: `dist` holds +infinity for every vertex between calls (only the entries a call touched
//! are reset); Entry is a struct of a double `d` and an int `v`.
//!
//! A label-setting Dijkstra: pop the least (distance, index) entry, skip it if stale, relax its
//! edges. The regions are small (~30 settled vertices), so the queue is an array kept sorted by
//! (distance, index) from `head` on, an entry inserted by shifting the larger ones up: the new
//! distances are mostly among the largest, so there are few shifts and the branches are
//! predictable. The entries are distinct (a vertex is queued again only at a smaller distance), so
//! any queue that pops the least entry pops the same sequence. A frontier beyond kSortedMax
//! entries (a radius of many edge lengths) turns the rest of the queue into a binary heap, so that
//! insertions stay logarithmic. The output is sorted only when the pops came out of (distance,
//! index) order (ties through zero-length or absorbed edges).
//!
//! `max_work` > 0 bounds the edges relaxed from vertices other than the centre (whose own edges
//! are always taken): the search stops before settling a vertex whose edges would pass it, and
//! drops the settled vertices at that vertex's distance d, so `out` is every vertex at distance
//! < d. Returns d, or +infinity when the search reached `radius` within the bound. Entries are
//! popped in (distance, index) order, so which vertices are kept does not depend on the queue.
template <class Length, class Entry>
double bounded_dijkstra(const MeshTopology& topology, int center, double radius, Length&& length,
                        std::vector<double>& distances, std::vector<int>& touched,
                        std::vector<Entry>& queue_buffer, std::vector<Neighbor>& out,
                        std::size_t max_work = 0) {
  struct {
    std::vector<int>& touched;
    std::vector<Entry>& queue;
  } s{touched, queue_buffer};
  constexpr std::size_t kSortedMax = 64;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  out.clear();
  s.touched.clear();
  s.queue.clear();
  double* const dist = distances.data();
  dist[center] = 0.0;
  s.touched.push_back(center);
  s.queue.push_back({0.0, center});
  std::size_t head = 0;
  bool sorted = true;  // out[1..] in (distance, index) order so far
  double stopped_at = kInf;
  std::size_t work = 0;
  auto before = [](double d, int v, const Entry& e) { return d < e.d || (d == e.d && v < e.v); };
  // Settles a popped entry unless it is stale, and relaxes its edges: `queue` takes each entry
  // that improves a distance. False when the work bound stops the search.
  auto settle = [&](const Entry e, auto&& queue) {  // e by value: queue may reallocate
    if (e.d > dist[e.v]) return true;               // stale
    if (max_work > 0 && e.v != center) {
      work += topology.vertex_neighbors(e.v).size();
      if (work > max_work) {
        stopped_at = e.d;
        return false;
      }
    }
    if (out.size() > 1) {
      const Neighbor& last = out.back();
      if (e.d < last.distance || (e.d == last.distance && e.v < last.index)) sorted = false;
    }
    out.push_back({e.v, e.d});
    const auto nb = topology.vertex_neighbors(e.v);
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const int w = nb[k];
      const double nd = e.d + length(e.v, k);
      if (nd > radius || !(nd < dist[w])) continue;
      if (dist[w] == kInf) s.touched.push_back(w);
      dist[w] = nd;
      queue(Entry{nd, w});
    }
    return true;
  };
  // Sorted-array phase: insertion by shifting the larger entries up.
  auto insert_sorted = [&](const Entry& x) {
    std::size_t i = s.queue.size();
    s.queue.push_back(x);
    Entry* q = s.queue.data();
    while (i > head && before(x.d, x.v, q[i - 1])) {
      q[i] = q[i - 1];
      --i;
    }
    q[i] = x;
  };
  bool heap = false, stopped = false;
  while (head < s.queue.size()) {
    if (!settle(s.queue[head++], insert_sorted)) {
      stopped = true;
      break;
    }
    if (s.queue.size() - head > kSortedMax) {
      heap = true;
      break;
    }
  }
  if (heap) {
    // Binary-heap phase on the remaining entries: a min-heap on (distance, index).
    s.queue.erase(s.queue.begin(), s.queue.begin() + static_cast<std::ptrdiff_t>(head));
    const auto greater = [](const Entry& a, const Entry& b) {
      return a.d != b.d ? a.d > b.d : a.v > b.v;
    };
    auto push_heap = [&](const Entry& x) {
      s.queue.push_back(x);
      std::push_heap(s.queue.begin(), s.queue.end(), greater);
    };
    std::make_heap(s.queue.begin(), s.queue.end(), greater);
    while (!s.queue.empty()) {
      std::pop_heap(s.queue.begin(), s.queue.end(), greater);
      const Entry e = s.queue.back();
      s.queue.pop_back();
      if (!settle(e, push_heap)) {
        stopped = true;
        break;
      }
    }
  }
  if (!sorted)
    std::sort(out.begin() + 1, out.end(), [](const Neighbor& a, const Neighbor& b) {
      return a.distance != b.distance ? a.distance < b.distance : a.index < b.index;
    });
  if (stopped)  // the vertices tied with the one not settled go too (out[0] is the centre)
    while (out.size() > 1 && out.back().distance >= stopped_at) out.pop_back();
  for (int v : s.touched) dist[v] = kInf;
  s.touched.clear();
  return stopped_at;
}

}  // namespace curv::detail
