#include "curv/estimators/robust_region.h"

#include "curv/core/huge_page_hint.h"
#include "curv/core/parallel.h"
#include "curv/neighborhoods/bounded_dijkstra.h"

#include <algorithm>
#include <limits>

namespace curv::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

EdgeLengths::EdgeLengths(const Surface& mesh, const MeshTopology& topology, int threads)
    : topology_(&topology) {
  const int n = topology.num_vertices();
  base_ = n > 0 ? topology.vertex_neighbors(0).data() : nullptr;
  const size_t slots = n > 0 ? static_cast<size_t>(topology.vertex_neighbors(n - 1).data() +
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

void RegionBall::gather(const MeshTopology& topology, const EdgeLengths& lengths, int center,
                        double radius, std::vector<Neighbor>& out) {
  bounded_dijkstra(
      topology, center, radius, [&lengths](int v, std::size_t k) { return lengths.of(v)[k]; },
      dist_, touched_, queue_, out);
}

}  // namespace curv::detail
