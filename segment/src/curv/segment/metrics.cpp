#include "curv/segment/metrics.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>

namespace curv::segment {

namespace {

//! Compact ids of arbitrary non-negative labels (in increasing label order).
std::vector<int> compact_ids(const std::vector<int>& labels, int* count) {
  std::vector<int> values(labels);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  std::vector<int> ids(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    ids[i] = static_cast<int>(std::lower_bound(values.begin(), values.end(), labels[i]) -
                              values.begin());
  *count = static_cast<int>(values.size());
  return ids;
}

//! Multi-source Dijkstra along mesh edges from the marked vertices.
std::vector<double> distance_to(const Surface& mesh, const MeshTopology& topo,
                                const std::vector<unsigned char>& source) {
  const int nv = mesh.num_vertices();
  std::vector<double> d(nv, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (int v = 0; v < nv; ++v)
    if (source[v]) {
      d[v] = 0.0;
      heap.emplace(0.0, v);
    }
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > d[v]) continue;
    for (int w : topo.vertex_neighbors(v)) {
      const double nd = dv + (mesh.positions[v] - mesh.positions[w]).norm();
      if (nd < d[w]) {
        d[w] = nd;
        heap.emplace(nd, w);
      }
    }
  }
  return d;
}

}  // namespace

SegmentationScores score_segmentation(const Surface& mesh, const std::vector<int>& labels,
                                      const std::vector<int>& reference,
                                      const ScoreOptions& options) {
  if (!mesh.is_mesh()) throw UsageError("score_segmentation: needs a mesh");
  const int nf = mesh.num_faces();
  const bool has_source = mesh.face_source.size() == mesh.faces.size() && mesh.input_face_count > 0;
  const int n = has_source ? mesh.input_face_count : nf;
  if (static_cast<int>(labels.size()) != n || static_cast<int>(reference.size()) != n)
    throw UsageError("score_segmentation: " + std::to_string(labels.size()) + " and " +
                     std::to_string(reference.size()) + " labels for a mesh of " +
                     std::to_string(n) + " faces");
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] < 0 || reference[i] < 0) throw UsageError("score_segmentation: negative label");
  auto source = [&](int t) { return has_source ? mesh.face_source[t] : t; };

  std::vector<double> area(n, 0.0);
  for (int t = 0; t < nf; ++t) {
    const Face& f = mesh.faces[t];
    area[source(t)] += 0.5 * (mesh.positions[f[1]] - mesh.positions[f[0]])
                                 .cross(mesh.positions[f[2]] - mesh.positions[f[0]])
                                 .norm();
  }
  double total = 0.0;
  for (double a : area) total += a;
  if (!(total > 0.0)) throw InputError("the mesh has no area to score a segmentation on");

  SegmentationScores s;
  int k1 = 0, k2 = 0;
  const std::vector<int> a = compact_ids(labels, &k1), b = compact_ids(reference, &k2);
  s.segments = k1;
  s.reference_segments = k2;

  // Contingency table (sorted cells).
  struct Cell {
    std::int64_t key;
    std::int64_t count;
    double area;
  };
  std::vector<std::pair<std::int64_t, int>> keys(n);
  for (int i = 0; i < n; ++i) keys[i] = {static_cast<std::int64_t>(a[i]) * k2 + b[i], i};
  std::sort(keys.begin(), keys.end());
  std::vector<Cell> cells;
  for (const auto& [key, i] : keys) {
    if (cells.empty() || cells.back().key != key) cells.push_back({key, 0, 0.0});
    ++cells.back().count;
    cells.back().area += area[i];
  }
  std::vector<std::int64_t> ca(k1, 0), cb(k2, 0);
  std::vector<double> aa(k1, 0.0), ab(k2, 0.0), best_a(k1, 0.0), best_b(k2, 0.0);
  for (const Cell& c : cells) {
    const int i = static_cast<int>(c.key / k2), j = static_cast<int>(c.key % k2);
    ca[i] += c.count;
    cb[j] += c.count;
    aa[i] += c.area;
    ab[j] += c.area;
    best_a[i] = std::max(best_a[i], c.area);
    best_b[j] = std::max(best_b[j], c.area);
  }

  // 1 - Rand index with the benchmark's normalisation.
  std::int64_t sa = 0, sb = 0, sab = 0;
  for (auto x : ca) sa += x * x;
  for (auto x : cb) sb += x * x;
  for (const Cell& c : cells) sab += c.count * c.count;
  const double nm1 = static_cast<double>(n) - 1.0;
  s.rand_index_error = n > 1 ? static_cast<double>(sa + sb - 2 * sab) / (nm1 * nm1) : 0.0;

  // Hamming distance.
  // Per segment, the area outside its best match (summed this way, a perfect match gives 0).
  double missing = 0.0, false_alarm = 0.0;
  for (int j = 0; j < k2; ++j) missing += ab[j] - best_b[j];
  for (int i = 0; i < k1; ++i) false_alarm += aa[i] - best_a[i];
  s.missing_rate = std::max(0.0, missing / total);
  s.false_alarm_rate = std::max(0.0, false_alarm / total);
  s.hamming = 0.5 * (s.missing_rate + s.false_alarm_rate);

  // Consistency errors.
  double g12 = 0.0, g21 = 0.0, lce = 0.0;
  for (const Cell& c : cells) {
    const int i = static_cast<int>(c.key / k2), j = static_cast<int>(c.key % k2);
    const double e12 = aa[i] > 0.0 ? (aa[i] - c.area) / aa[i] : 0.0;
    const double e21 = ab[j] > 0.0 ? (ab[j] - c.area) / ab[j] : 0.0;
    g12 += c.area * e12;
    g21 += c.area * e21;
    lce += c.area * std::min(e12, e21);
  }
  s.gce = std::min(g12, g21) / total;
  s.lce = lce / total;

  // Cut discrepancy.
  s.cut_discrepancy = std::numeric_limits<double>::quiet_NaN();
  if (options.cut_discrepancy && k1 > 1 && k2 > 1) {
    const MeshTopology topo(mesh);
    const int nv = mesh.num_vertices();
    std::vector<unsigned char> on1(nv, 0), on2(nv, 0);
    std::vector<int> cut1, cut2;
    for (int e = 0; e < topo.num_edges(); ++e) {
      const Edge& ed = topo.edges()[e];
      if (ed.face_count < 2) continue;
      const int p = source(ed.f0), q = source(ed.f1);
      if (labels[p] != labels[q]) {
        cut1.push_back(e);
        on1[ed.v0] = on1[ed.v1] = 1;
      }
      if (reference[p] != reference[q]) {
        cut2.push_back(e);
        on2[ed.v0] = on2[ed.v1] = 1;
      }
    }
    auto directed = [&](const std::vector<int>& cut, const std::vector<double>& d) {
      double sum = 0.0, w = 0.0;
      for (int e : cut) {
        const Edge& ed = topo.edges()[e];
        if (!std::isfinite(d[ed.v0]) || !std::isfinite(d[ed.v1])) continue;
        const double len = (mesh.positions[ed.v0] - mesh.positions[ed.v1]).norm();
        sum += len * 0.5 * (d[ed.v0] + d[ed.v1]);
        w += len;
      }
      return w > 0.0 ? sum / w : std::numeric_limits<double>::quiet_NaN();
    };
    const double d12 = directed(cut1, distance_to(mesh, topo, on2));
    const double d21 = directed(cut2, distance_to(mesh, topo, on1));
    Vec3 centroid = Vec3::Zero();
    std::vector<Vec3> fc(nf);
    std::vector<double> fa(nf);
    for (int t = 0; t < nf; ++t) {
      const Face& f = mesh.faces[t];
      fc[t] = (mesh.positions[f[0]] + mesh.positions[f[1]] + mesh.positions[f[2]]) / 3.0;
      fa[t] = 0.5 * (mesh.positions[f[1]] - mesh.positions[f[0]])
                        .cross(mesh.positions[f[2]] - mesh.positions[f[0]])
                        .norm();
      centroid += fa[t] * fc[t];
    }
    centroid /= total;
    double radius = 0.0;
    for (int t = 0; t < nf; ++t) radius += fa[t] * (fc[t] - centroid).norm();
    radius /= total;
    if (radius > 0.0) s.cut_discrepancy = (d12 + d21) / radius;
  }
  return s;
}

SegmentationScores mean_scores(const std::vector<SegmentationScores>& scores) {
  SegmentationScores m;
  if (scores.empty()) return m;
  double cd = 0.0, refs = 0.0;
  int ncd = 0;
  for (const auto& s : scores) {
    m.rand_index_error += s.rand_index_error;
    m.hamming += s.hamming;
    m.missing_rate += s.missing_rate;
    m.false_alarm_rate += s.false_alarm_rate;
    m.gce += s.gce;
    m.lce += s.lce;
    refs += s.reference_segments;
    if (std::isfinite(s.cut_discrepancy)) {
      cd += s.cut_discrepancy;
      ++ncd;
    }
  }
  const double k = static_cast<double>(scores.size());
  m.rand_index_error /= k;
  m.hamming /= k;
  m.missing_rate /= k;
  m.false_alarm_rate /= k;
  m.gce /= k;
  m.lce /= k;
  m.cut_discrepancy = ncd > 0 ? cd / ncd : std::numeric_limits<double>::quiet_NaN();
  m.segments = scores.front().segments;
  m.reference_segments = static_cast<int>(std::lround(refs / k));
  return m;
}

}  // namespace curv::segment
