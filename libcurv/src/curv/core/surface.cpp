// The helpers of surface.h: the identity face map, the bounding box diagonal, edge lengths.
#include "curv/core/surface.h"

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

namespace curv {

void set_identity_face_source(Surface& surface) {
  surface.face_source.resize(surface.faces.size());
  std::iota(surface.face_source.begin(), surface.face_source.end(), 0);
  surface.input_face_count = static_cast<int>(surface.faces.size());
}

double bounding_box_diagonal(const std::vector<Vec3>& positions) {
  if (positions.empty()) return 0.0;
  Vec3 lo = positions.front(), hi = positions.front();
  for (const auto& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

namespace {
std::vector<double> unique_edge_lengths(const Surface& mesh) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(mesh.faces.size() * 3);
  for (const auto& f : mesh.faces)
    for (int i = 0; i < 3; ++i) {
      int a = f[i], b = f[(i + 1) % 3];
      if (a > b) std::swap(a, b);
      if (a != b) edges.emplace_back(a, b);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<double> lengths;
  lengths.reserve(edges.size());
  for (const auto& [a, b] : edges)
    lengths.push_back((mesh.positions[a] - mesh.positions[b]).norm());
  return lengths;
}
}  // namespace

double median_edge_length(const Surface& mesh) {
  auto lengths = unique_edge_lengths(mesh);
  if (lengths.empty()) return 0.0;
  auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), mid, lengths.end());
  return *mid;
}

double mean_edge_length(const Surface& mesh) {
  auto lengths = unique_edge_lengths(mesh);
  if (lengths.empty()) return 0.0;
  return std::accumulate(lengths.begin(), lengths.end(), 0.0) / static_cast<double>(lengths.size());
}

}  // namespace curv
