#include "curv/segment/segment.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/segment/kmeans.h"
#include "curv/segment/mesh_geometry.h"
#include "curv/segment/sharp_edges.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <queue>

namespace curv::segment {

using Vec2 = Eigen::Vector2d;

namespace {

using detail::MeshGeometry;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

//! Connected components of equal label through non-sharp edges (or through any manifold edge),
//! numbered by smallest face.
std::vector<int> components(const MeshGeometry& g, const std::vector<int>& label, int* count,
                            bool through_sharp = false) {
  const int nf = g.mesh.num_faces();
  std::vector<int> comp(nf, -1);
  std::vector<int> stack;
  int n = 0;
  for (int s = 0; s < nf; ++s) {
    if (comp[s] >= 0) continue;
    comp[s] = n;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const int e = g.topo.face_edges(f)[i];
        const int o = through_sharp ? g.other(e, f) : g.across(e, f);
        if (o >= 0 && comp[o] < 0 && label[o] == label[f]) {
          comp[o] = n;
          stack.push_back(o);
        }
      }
    }
    ++n;
  }
  *count = n;
  return comp;
}

//! Fills labels < 0 from labelled neighbours across non-sharp edges, the neighbour across the
//! longest edge first (ties: the smaller label), in rounds that each read the previous round.
void grow_labels(const MeshGeometry& g, std::vector<int>& label) {
  const int nf = g.mesh.num_faces();
  std::vector<int> frontier;
  for (int f = 0; f < nf; ++f)
    if (label[f] < 0)
      for (int i = 0; i < 3; ++i) {
        const int o = g.across(g.topo.face_edges(f)[i], f);
        if (o >= 0 && label[o] >= 0) {
          frontier.push_back(f);
          break;
        }
      }
  std::vector<std::pair<int, int>> updates;
  while (!frontier.empty()) {
    updates.clear();
    for (int f : frontier) {
      if (label[f] >= 0) continue;
      int best = -1;
      double best_len = -1.0;
      for (int i = 0; i < 3; ++i) {
        const int e = g.topo.face_edges(f)[i];
        const int o = g.across(e, f);
        if (o < 0 || label[o] < 0) continue;
        if (g.edge_length[e] > best_len || (g.edge_length[e] == best_len && label[o] < best)) {
          best_len = g.edge_length[e];
          best = label[o];
        }
      }
      if (best >= 0) updates.emplace_back(f, best);
    }
    frontier.clear();
    for (const auto& [f, l] : updates) label[f] = l;
    for (const auto& [f, l] : updates)
      for (int i = 0; i < 3; ++i) {
        const int o = g.across(g.topo.face_edges(f)[i], f);
        if (o >= 0 && label[o] < 0) frontier.push_back(o);
      }
    std::sort(frontier.begin(), frontier.end());
    frontier.erase(std::unique(frontier.begin(), frontier.end()), frontier.end());
  }
}

struct Border {
  //! Common border length, its sharp part and the convex part of that.
  double length = 0.0, sharp = 0.0, convex_sharp = 0.0;
};

//! A node of step 4's region adjacency graph.
struct Region {
  double area = 0.0;
  Vec2 desc_sum = Vec2::Zero();  //!< sum of area x descriptor over faces with a descriptor
  double desc_area = 0.0;
  std::map<int, Border> nbr;  //!< neighbouring region -> common border
  int version = 0;            //!< bumped by every merge into the region
  bool alive = true;
  Vec2 mean() const { return desc_area > 0.0 ? Vec2(desc_sum / desc_area) : Vec2::Zero(); }
};

//! A pair a < b in the merge queue, with the versions the regions had when it was queued;
//! ordered by cost, then by (a, b): a deterministic order.
struct Candidate {
  double key;
  int a, b, va, vb;
  bool operator>(const Candidate& o) const {
    if (key != o.key) return key > o.key;
    if (a != o.a) return a > o.a;
    return b > o.b;
  }
};

//! Per-triangle descriptors (step 3), from the reliable vertices of each triangle.
struct FaceDescriptors {
  std::vector<Vec2> desc;          //!< mean descriptor
  std::vector<Vec2> raw;           //!< mean (k1 L, k2 L), not saturated
  std::vector<unsigned char> has;  //!< the triangle has a reliable vertex (and there is a cluster)
};

//! The region adjacency graph of `region` (faces to regions 0..n-1): areas, descriptor sums and
//! common borders.
std::vector<Region> region_graph(const MeshGeometry& g, const FaceDescriptors& fd,
                                 const std::vector<int>& region, int n) {
  const int nf = g.mesh.num_faces();
  std::vector<Region> r(n);
  for (int f = 0; f < nf; ++f) {
    Region& rg = r[region[f]];
    rg.area += g.face_area[f];
    if (fd.has[f]) {
      rg.desc_sum += g.face_area[f] * fd.desc[f];
      rg.desc_area += g.face_area[f];
    }
  }
  for (int e = 0; e < g.topo.num_edges(); ++e) {
    const Edge& ed = g.topo.edges()[e];
    if (ed.face_count != 2) continue;
    const int a = region[ed.f0], b = region[ed.f1];
    if (a == b) continue;
    for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
      Border& bd = r[x].nbr[y];
      bd.length += g.edge_length[e];
      if (g.sharp[e]) {
        bd.sharp += g.edge_length[e];
        if (g.convex[e]) bd.convex_sharp += g.edge_length[e];
      }
    }
  }
  return r;
}

bool mostly_sharp(const Border& bd) { return bd.sharp > 0.5 * bd.length; }

//! The merge cost of segment.h step 4 before the sharp penalty: a_A a_B / (a_A + a_B)
//! (|mu_A - mu_B|^2 + e) / (l_AB L), infinite without a common border.
double merge_cost(const Region& ra, const Region& rb, const Border& bd, const SegmentOptions& opt,
                  double L) {
  double delta2 = 0.0;
  if (ra.desc_area > 0.0 && rb.desc_area > 0.0) delta2 = (ra.mean() - rb.mean()).squaredNorm();
  const double hm = ra.area + rb.area > 0.0 ? ra.area * rb.area / (ra.area + rb.area) : 0.0;
  return bd.length > 0.0 ? hm * (delta2 + opt.merge_shape_weight) / (bd.length * L)
                         : std::numeric_limits<double>::infinity();
}

//! Merges region b into region a: sums, borders (a's and every neighbour's), b marked dead.
void absorb(std::vector<Region>& r, int a, int b) {
  Region& ra = r[a];
  Region& rb = r[b];
  ra.area += rb.area;
  ra.desc_sum += rb.desc_sum;
  ra.desc_area += rb.desc_area;
  ra.nbr.erase(b);
  rb.nbr.erase(a);
  for (const auto& [x, bd] : rb.nbr) {
    Border& mine = ra.nbr[x];
    mine.length += bd.length;
    mine.sharp += bd.sharp;
    mine.convex_sharp += bd.convex_sharp;
    auto& xn = r[x].nbr;
    xn.erase(b);
    xn[a] = mine;
  }
  rb.nbr.clear();
  rb.alive = false;
  ++ra.version;
}

//! Greedy merging of regions (step 4). `region` maps faces to regions 0..n-1 on input and to
//! merged region ids (not compact) on output.
void merge_regions(const MeshGeometry& g, const FaceDescriptors& fd, std::vector<int>& region,
                   int n, const SegmentOptions& opt, double L, Segmentation& out) {
  std::vector<Region> r = region_graph(g, fd, region, n);
  // Union-find of merged ids.
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };

  // One greedy pass, cheapest pair first. The sharp part of a border multiplies the cost by
  // 1 + sharp_merge_penalty x (sharp fraction); with a threshold, mostly-sharp borders are never
  // crossed; with a region count they are, last (tiny sharp-bounded pieces still go early).
  // Candidates carry the versions of their regions: a merge makes the older ones stale.
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap;
  auto push = [&](int a, int b, const Border& bd) {
    if (a > b) return;  // each pair once
    if (opt.regions <= 0 && mostly_sharp(bd)) return;
    const double sharp = bd.sharp - (1.0 - opt.convex_sharp_weight) * bd.convex_sharp;
    const double key =
        merge_cost(r[a], r[b], bd, opt, L) * (1.0 + opt.sharp_merge_penalty * sharp / bd.length);
    heap.push({key, a, b, r[a].version, r[b].version});
  };
  for (int a = 0; a < n; ++a)
    for (const auto& [b, bd] : r[a].nbr) push(a, b, bd);
  int alive = n;
  const int target = opt.regions > 0 ? opt.regions : 1;
  while (!heap.empty() && alive > target) {
    const Candidate cand = heap.top();
    heap.pop();
    if (!r[cand.a].alive || !r[cand.b].alive || r[cand.a].version != cand.va ||
        r[cand.b].version != cand.vb)
      continue;
    if (opt.regions <= 0 && cand.key >= opt.merge_threshold) break;
    const int a = cand.a, b = cand.b;  // b merges into a (a < b)
    const bool sharp_merge = mostly_sharp(r[a].nbr[b]);
    absorb(r, a, b);
    parent[b] = a;
    --alive;
    ++out.merges;
    if (sharp_merge) ++out.sharp_merges;
    for (const auto& [x, bd] : r[a].nbr) {
      if (a < x)
        push(a, x, bd);
      else
        push(x, a, r[x].nbr[a]);
    }
  }
  for (int f = 0; f < g.mesh.num_faces(); ++f) region[f] = find(region[f]);
}

//! Renumbers labels 0..max_label to 0..n-1 in order of first appearance in face order; returns n.
int compact(std::vector<int>& label, int max_label) {
  std::vector<int> map(max_label + 1, -1);
  int n = 0;
  for (int& l : label) {
    if (map[l] < 0) map[l] = n++;
    l = map[l];
  }
  return n;
}

//! Plateau values of the unsaturated descriptor on either side of each non-sharp border, for
//! border relaxation. Estimators blur curvature across a border, so a region's mean or median is
//! pulled towards its neighbours (a narrow fillet never reaches its plateau in the median). For
//! regions A, B with medians m_A, m_B and u the unit direction from m_A to m_B, A's plateau is m_A
//! moved along u to the 20th percentile of (q - m_A).u over A's faces (the side away from B), B's
//! is m_B moved to the 80th percentile of (q - m_B).u over B's faces. A border then lands where the
//! estimate crosses halfway between the two plateaus: for a symmetric blur, on the true border.
struct Plateaus {
  std::vector<Vec2> median;
  std::map<std::pair<int, int>, std::pair<Vec2, Vec2>> pair;  //!< (a < b) -> (a's, b's plateau)

  //! Plateau of region r facing region o.
  Vec2 of(int r, int o) const {
    const auto it = pair.find({std::min(r, o), std::max(r, o)});
    if (it == pair.end()) return median[r];
    return r < o ? it->second.first : it->second.second;
  }
};

//! The q-quantile of the values weighted by the second members (sorts `vals`); 0 if empty.
double weighted_percentile(std::vector<std::pair<double, double>>& vals, double q) {
  if (vals.empty()) return 0.0;
  std::sort(vals.begin(), vals.end());
  double w = 0.0;
  for (const auto& v : vals) w += v.second;
  double acc = 0.0;
  for (const auto& [x, a] : vals) {
    acc += a;
    if (acc >= q * w) return x;
  }
  return vals.back().first;
}

Plateaus region_plateaus(const MeshGeometry& g, const std::vector<int>& region, int n,
                         const FaceDescriptors& fd) {
  const std::vector<Vec2>& face_raw = fd.raw;
  const int nf = g.mesh.num_faces();
  std::vector<std::vector<int>> members(n);
  for (int f = 0; f < nf; ++f)
    if (fd.has[f]) members[region[f]].push_back(f);
  // Percentiles of large regions from an even subsample (every k-th face, at most 20000).
  constexpr std::size_t kSample = 20000;
  for (auto& m : members)
    if (m.size() > kSample) {
      const std::size_t stride = (m.size() + kSample - 1) / kSample;
      std::size_t w = 0;
      for (std::size_t i = 0; i < m.size(); i += stride) m[w++] = m[i];
      m.resize(w);
    }
  Plateaus p;
  p.median.assign(n, Vec2::Zero());
  std::vector<std::pair<double, double>> vals;
  for (int l = 0; l < n; ++l)
    for (int comp = 0; comp < 2; ++comp) {
      vals.clear();
      for (int f : members[l]) vals.emplace_back(face_raw[f][comp], g.face_area[f]);
      p.median[l][comp] = weighted_percentile(vals, 0.5);
    }
  std::vector<std::pair<int, int>> pairs;
  for (int e = 0; e < g.topo.num_edges(); ++e) {
    const Edge& ed = g.topo.edges()[e];
    if (ed.face_count != 2 || g.sharp[e]) continue;
    const int a = region[ed.f0], b = region[ed.f1];
    if (a != b) pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [a, b] : pairs) {
    const Vec2 d = p.median[b] - p.median[a];
    if (d.norm() <= 1e-12 || members[a].empty() || members[b].empty()) {
      p.pair[{a, b}] = {p.median[a], p.median[b]};
      continue;
    }
    const Vec2 u = d.normalized();
    vals.clear();
    for (int f : members[a]) vals.emplace_back((face_raw[f] - p.median[a]).dot(u), g.face_area[f]);
    const Vec2 pa = p.median[a] + std::min(0.0, weighted_percentile(vals, 0.2)) * u;
    vals.clear();
    for (int f : members[b]) vals.emplace_back((face_raw[f] - p.median[b]).dot(u), g.face_area[f]);
    const Vec2 pb = p.median[b] + std::max(0.0, weighted_percentile(vals, 0.8)) * u;
    p.pair[{a, b}] = {pa, pb};
  }
  return p;
}

// Step 1: the length scale and the vertices the clustering may use.

//! L = sqrt(total area), the length scale of the descriptors and of the merge cost.
//! \throw InputError when no face has positive area.
double length_scale(const MeshGeometry& g) {
  double total_area = 0.0;
  for (double a : g.face_area) total_area += a;
  if (!(total_area > 0.0) || !std::isfinite(total_area))
    throw InputError(g.mesh.source + ": the mesh has no face of positive area: nothing to segment");
  return std::sqrt(total_area);
}

//! Rings around sharp edges that step 1 measures.
constexpr int kMaxRings = 8;

//! Vertices with a finite curvature estimate (step 1 then leaves out those near sharp edges).
std::vector<unsigned char> estimated_vertices(const MeshTopology& topo,
                                              const CurvatureField& curvature) {
  const int nv = topo.num_vertices();
  std::vector<unsigned char> reliable(nv, 0);
  for (int v = 0; v < nv; ++v)
    reliable[v] = topo.is_referenced(v) && status_has_estimate(curvature.vertices[v].status) &&
                  std::isfinite(curvature.vertices[v].k1) &&
                  std::isfinite(curvature.vertices[v].k2);
  return reliable;
}

//! Ring distance of each vertex from the vertices of sharp edges (0 on them) up to kMaxRings; -1
//! farther away, and everywhere when no edge is sharp.
std::vector<int> sharp_ring_distance(const MeshGeometry& g) {
  std::vector<int> dist(g.mesh.num_vertices(), -1);
  std::vector<int> frontier, next;
  for (int e = 0; e < g.topo.num_edges(); ++e)
    if (g.sharp[e])
      for (int v : {g.topo.edges()[e].v0, g.topo.edges()[e].v1})
        if (dist[v] < 0) {
          dist[v] = 0;
          frontier.push_back(v);
        }
  for (int d = 1; d <= kMaxRings && !frontier.empty(); ++d) {
    next.clear();
    for (int v : frontier)
      for (int w : g.topo.vertex_neighbors(v))
        if (dist[w] < 0) {
          dist[w] = d;
          next.push_back(w);
        }
    std::sort(next.begin(), next.end());
    frontier.swap(next);
  }
  return dist;
}

//! The 90th percentile of x (reorders x). Contamination is patchy (an estimator's reweighting
//! fails at some places along a crease, more at corners): a median would miss it.
double percentile90(std::vector<double>& x) {
  const std::size_t k = x.size() * 9 / 10;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
  return x[k];
}

//! How far the estimator smeared the creases: the rings left out, and the |descriptor| above
//! which vertices up to twice as far plus one ring are left out too (where creases meet, a
//! support sees two of them).
struct Contamination {
  int depth = 0;
  double level = std::numeric_limits<double>::infinity();
};

//! The automatic exclusion (sharp_exclusion_rings = -1): the 90th percentile of |descriptor| over
//! the vertices d rings from sharp edges against the same in the far field. Contamination decays
//! with d, genuine curvature along an edge does not: the depth is the last ring before the excess
//! over the far field halves, and that halfway value is the level (depth 0 when ring 1 is not
//! clearly above the far field, or the excess does not halve within six rings).
Contamination measured_contamination(const std::vector<int>& dist,
                                     const std::vector<unsigned char>& reliable,
                                     const CurvatureField& curvature, double L,
                                     double curvature_scale) {
  std::vector<std::vector<double>> by_ring(kMaxRings + 2);  // the last: beyond kMaxRings
  for (int v = 0; v < static_cast<int>(dist.size()); ++v) {
    if (!reliable[v] || dist[v] == 0) continue;
    const double m =
        curvature_descriptor(curvature.vertices[v].k1, curvature.vertices[v].k2, L, curvature_scale)
            .norm();
    by_ring[dist[v] < 0 ? kMaxRings + 1 : dist[v]].push_back(m);
  }
  // Far field: seven rings and beyond; on a small mesh, the deepest rings that hold 20 vertices
  // (at least three rings from sharp edges).
  Contamination c;
  std::vector<double> far;
  int far_from = 7;
  for (int d = kMaxRings + 1; d >= 3; --d) {
    far.insert(far.end(), by_ring[d].begin(), by_ring[d].end());
    far_from = d;
    if (d <= 7 && far.size() >= 20) break;
  }
  if (far.size() < 20 || by_ring[1].size() < 20) return c;
  const double m_far = percentile90(far);
  const double m1 = percentile90(by_ring[1]);
  if (!(m1 > m_far + 0.25)) return c;
  for (int d = 2; d <= std::min(6, far_from); ++d) {
    if (by_ring[d].size() < 20) break;
    if (percentile90(by_ring[d]) <= m_far + 0.5 * (m1 - m_far)) {
      c.depth = d - 1;
      c.level = m_far + 0.5 * (m1 - m_far);
      break;
    }
  }
  return c;
}

//! Leaves out of `reliable` the vertices on sharp edges and those the estimator contaminated
//! around them (step 1); returns the rings left out.
int exclude_near_sharp_edges(const MeshGeometry& g, const CurvatureField& curvature, double L,
                             const SegmentOptions& opt, std::vector<unsigned char>& reliable) {
  const std::vector<int> dist = sharp_ring_distance(g);
  Contamination c;
  if (opt.sharp_exclusion_rings >= 0)
    c.depth = opt.sharp_exclusion_rings;
  else
    c = measured_contamination(dist, reliable, curvature, L, opt.curvature_scale);
  for (int v = 0; v < static_cast<int>(dist.size()); ++v) {
    if (dist[v] < 0) continue;
    if (dist[v] <= c.depth) {
      reliable[v] = 0;
    } else if (c.depth > 0 && dist[v] <= 2 * c.depth + 1 && reliable[v] &&
               curvature_descriptor(curvature.vertices[v].k1, curvature.vertices[v].k2, L,
                                    opt.curvature_scale)
                       .norm() > c.level) {
      reliable[v] = 0;
    }
  }
  return c.depth;
}

// Steps 2 and 3: clusters, triangle labels, regions.

//! Step 2: the descriptor of every reliable vertex (zero elsewhere), clustered by weighted
//! K-means (weights: a third of the incident triangles' areas). Sets out.cluster_centers and
//! out.vertex_cluster.
std::vector<Vec2> cluster_vertices(const MeshGeometry& g, const CurvatureField& curvature,
                                   const std::vector<unsigned char>& reliable, double L,
                                   const SegmentOptions& opt, Segmentation& out) {
  const int nv = g.mesh.num_vertices(), nf = g.mesh.num_faces();
  std::vector<Vec2> desc(nv, Vec2::Zero());
  std::vector<double> vertex_area(nv, 0.0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) vertex_area[g.mesh.faces[f][k]] += g.face_area[f] / 3.0;
  std::vector<Vec2> points;
  std::vector<double> weights;
  std::vector<int> point_vertex;
  for (int v = 0; v < nv; ++v) {
    if (!reliable[v]) continue;
    desc[v] = curvature_descriptor(curvature.vertices[v].k1, curvature.vertices[v].k2, L,
                                   opt.curvature_scale);
    points.push_back(desc[v]);
    weights.push_back(vertex_area[v]);
    point_vertex.push_back(v);
  }
  KMeansOptions ko;
  ko.clusters = opt.clusters;
  ko.max_iterations = opt.kmeans_iterations;
  ko.seed = opt.seed;
  ko.threads = opt.threads;
  const KMeansResult km = kmeans(points, weights, ko);
  out.cluster_centers = km.centers;
  out.vertex_cluster.assign(nv, -1);
  for (std::size_t i = 0; i < point_vertex.size(); ++i)
    out.vertex_cluster[point_vertex[i]] = km.assignment[i];
  return desc;
}

//! Step 3: each triangle's descriptors from its reliable vertices (fills `fd`) and the label of
//! the cluster centre nearest to its mean descriptor; -1 without a reliable vertex or a cluster.
std::vector<int> label_faces(const MeshGeometry& g, const CurvatureField& curvature,
                             const std::vector<unsigned char>& reliable,
                             const std::vector<Vec2>& vertex_desc, const std::vector<Vec2>& centers,
                             double L, int threads, FaceDescriptors& fd) {
  const int nf = g.mesh.num_faces();
  const int K = static_cast<int>(centers.size());
  fd.desc.assign(nf, Vec2::Zero());
  fd.raw.assign(nf, Vec2::Zero());
  fd.has.assign(nf, 0);
  std::vector<int> label(nf, -1);
  parallel_for(nf, threads, 4096, [&](int begin, int end) {
    for (int f = begin; f < end; ++f) {
      Vec2 s = Vec2::Zero(), raw = Vec2::Zero();
      int m = 0;
      for (int k = 0; k < 3; ++k) {
        const int v = g.mesh.faces[f][k];
        if (reliable[v]) {
          s += vertex_desc[v];
          raw += L * Vec2(curvature.vertices[v].k1, curvature.vertices[v].k2);
          ++m;
        }
      }
      if (m == 0 || K == 0) continue;
      fd.desc[f] = s / m;
      fd.raw[f] = raw / m;
      fd.has[f] = 1;
      int best = 0;
      double bd = std::numeric_limits<double>::infinity();
      for (int k = 0; k < K; ++k) {
        const double d = (fd.desc[f] - centers[k]).squaredNorm();
        if (d < bd) {
          bd = d;
          best = k;
        }
      }
      label[f] = best;
    }
  });
  return label;
}

//! The cluster of every triangle, for the statistics: the labels grown across non-sharp edges,
//! K where a sharp-bounded patch has no reliable vertex at all.
std::vector<int> face_clusters(const MeshGeometry& g, const std::vector<int>& label, int K) {
  std::vector<int> cluster = label;
  grow_labels(g, cluster);
  for (int& l : cluster)
    if (l < 0) l = K;
  return cluster;
}

//! The opening of the cluster labels: triangles next to another cluster across a non-sharp edge
//! are set aside (-1), which breaks one- and two-triangle bridges and strips (a blurred band
//! along a border, triangles at a junction of three regions) that would otherwise chain regions
//! of one cluster together. Patches (bounded by sharp edges) where nothing would be left keep
//! their labels.
std::vector<int> opened_labels(const MeshGeometry& g, const std::vector<int>& label) {
  const int nf = g.mesh.num_faces();
  std::vector<int> kept = label;
  for (int f = 0; f < nf; ++f) {
    if (label[f] < 0) continue;
    for (int i = 0; i < 3; ++i) {
      const int o = g.across(g.topo.face_edges(f)[i], f);
      if (o >= 0 && label[o] >= 0 && label[o] != label[f]) {
        kept[f] = -1;
        break;
      }
    }
  }
  int np0 = 0;
  const std::vector<int> patch = components(g, std::vector<int>(nf, 0), &np0);
  std::vector<unsigned char> alive(np0, 0);
  for (int f = 0; f < nf; ++f)
    if (kept[f] >= 0) alive[patch[f]] = 1;
  for (int f = 0; f < nf; ++f)
    if (!alive[patch[f]]) kept[f] = label[f];
  return kept;
}

//! Step 3's regions, 0..*count-1: connected components of the (opened) labels; the triangles set
//! aside and those without a descriptor grow back into them, longest shared edge first; patches
//! without any descriptor become one region each.
std::vector<int> initial_regions(const MeshGeometry& g, const std::vector<int>& label, bool open,
                                 int* count) {
  const int nf = g.mesh.num_faces();
  const std::vector<int> kept = open ? opened_labels(g, label) : label;
  int n = 0;
  std::vector<int> region = components(g, kept, &n);
  // Only labelled triangles start regions: renumber, the others grow into them.
  std::vector<int> map(n, -1);
  int m = 0;
  for (int f = 0; f < nf; ++f) {
    if (kept[f] < 0) {
      region[f] = -1;
      continue;
    }
    if (map[region[f]] < 0) map[region[f]] = m++;
    region[f] = map[region[f]];
  }
  grow_labels(g, region);
  std::vector<int> rest(nf, 0);
  for (int f = 0; f < nf; ++f) rest[f] = region[f] < 0 ? -1 : 0;
  int nr = 0;
  const std::vector<int> rc = components(g, rest, &nr);
  std::vector<int> rmap(nr, -1);
  for (int f = 0; f < nf; ++f)
    if (region[f] < 0) {
      if (rmap[rc[f]] < 0) rmap[rc[f]] = m++;
      region[f] = rmap[rc[f]];
    }
  *count = m;
  return region;
}

//! Area-weighted mean descriptor of each region (zero where it has none).
std::vector<Vec2> region_means(const MeshGeometry& g, const FaceDescriptors& fd,
                               const std::vector<int>& region, int count) {
  std::vector<Vec2> sum(count, Vec2::Zero());
  std::vector<double> w(count, 0.0);
  for (int f = 0; f < g.mesh.num_faces(); ++f)
    if (fd.has[f]) {
      sum[region[f]] += g.face_area[f] * fd.desc[f];
      w[region[f]] += g.face_area[f];
    }
  for (int i = 0; i < count; ++i)
    if (w[i] > 0.0) sum[i] /= w[i];
  return sum;
}

// Step 5: border relaxation.

//! The region triangle f (with a descriptor) takes in a relaxation sweep that reads `region`. For
//! each neighbouring region b across a non-sharp edge, each reliable vertex of f votes own-or-b by
//! which plateau of the pair its unsaturated descriptor `raw` is nearer; the most decided vote
//! wins (vertices on the true border sit halfway and say little; the face's other vertex tells
//! which side it is on).
int relaxed_region(const MeshGeometry& g, const std::vector<int>& region, const Plateaus& plateaus,
                   const std::vector<Vec2>& raw, const std::vector<unsigned char>& reliable,
                   int f) {
  const int own = region[f];
  int cand[3];
  int nc = 0;
  for (int i = 0; i < 3; ++i) {
    const int o = g.across(g.topo.face_edges(f)[i], f);
    if (o < 0 || region[o] == own) continue;
    if (std::find(cand, cand + nc, region[o]) == cand + nc) cand[nc++] = region[o];
  }
  if (nc == 0) return own;
  for (int x = 1; x < nc; ++x)  // insertion sort of at most three
    for (int y = x; y > 0 && cand[y] < cand[y - 1]; --y) std::swap(cand[y], cand[y - 1]);
  int best = own;
  double best_margin = 0.0;
  bool any = false;
  for (int j = 0; j < nc; ++j) {
    const int b = cand[j];
    const Vec2 pa = plateaus.of(own, b), pb = plateaus.of(b, own);
    for (int k = 0; k < 3; ++k) {
      const int v = g.mesh.faces[f][k];
      if (!reliable[v]) continue;
      const double m = (raw[v] - pa).squaredNorm() - (raw[v] - pb).squaredNorm();  // > 0: b
      if (!any || std::abs(m) > std::abs(best_margin)) {
        any = true;
        best_margin = m;
        best = m > 0.0 ? b : own;
      }
    }
  }
  return best;
}

//! Step 5: Jacobi sweeps of relaxed_region (each moves a border by one triangle at most) until
//! nothing moves or `relax_iterations` are done; returns the triangle moves. The plateaus are
//! those of the regions before the first sweep.
int relax_borders(const MeshGeometry& g, const CurvatureField& curvature,
                  const std::vector<unsigned char>& reliable, const FaceDescriptors& fd, int n,
                  double L, const SegmentOptions& opt, std::vector<int>& region) {
  const int nf = g.mesh.num_faces(), nv = g.mesh.num_vertices();
  std::vector<Vec2> raw(nv, Vec2::Zero());
  for (int v = 0; v < nv; ++v)
    if (reliable[v]) raw[v] = L * Vec2(curvature.vertices[v].k1, curvature.vertices[v].k2);
  const Plateaus plateaus = region_plateaus(g, region, n, fd);
  int moves = 0;
  std::vector<int> next(region);
  for (int it = 0; it < opt.relax_iterations; ++it) {
    parallel_for(nf, opt.threads, 4096, [&](int begin, int end) {
      for (int f = begin; f < end; ++f)
        next[f] = fd.has[f] ? relaxed_region(g, region, plateaus, raw, reliable, f) : region[f];
    });
    int changed = 0;
    for (int f = 0; f < nf; ++f) changed += next[f] != region[f];
    if (changed == 0) break;
    moves += changed;
    region.swap(next);
  }
  return moves;
}

//! Relaxation can cut a region in two (a bridge of blurred triangles at a junction moved back to
//! its side): every connected piece becomes a region, and the merging runs again, which absorbs
//! small pieces (their cost is small) and keeps large ones apart. Returns the region count.
int remerge_pieces(const MeshGeometry& g, const FaceDescriptors& fd, const SegmentOptions& opt,
                   double L, int n, std::vector<int>& region, Segmentation& out) {
  int m = 0;
  std::vector<int> pieces = components(g, region, &m, true);
  if (m <= n) return n;
  merge_regions(g, fd, pieces, m, opt, L, out);
  n = compact(pieces, m - 1);
  region.swap(pieces);
  return n;
}

// Step 7: input polygons, connected labels, numbering.

//! The input polygons the triangles come from; each triangle is its own polygon when the surface
//! does not record them.
struct Polygons {
  const Surface& mesh;
  bool has_source;
  int count;
  int of(int f) const { return has_source ? mesh.face_source[f] : f; }
};

//! Gives all triangles of each input polygon the label covering most of its area (ties: the
//! smaller label).
void polygon_vote(const MeshGeometry& g, const Polygons& polys, std::vector<int>& region) {
  const int nf = g.mesh.num_faces(), np = polys.count;
  if (!polys.has_source || np == nf) return;
  std::vector<std::vector<int>> tris(np);
  for (int f = 0; f < nf; ++f) tris[polys.of(f)].push_back(f);
  std::vector<std::pair<int, double>> tally;
  for (int p = 0; p < np; ++p) {
    if (tris[p].size() < 2) continue;
    tally.clear();
    for (int f : tris[p]) {
      auto it = std::find_if(tally.begin(), tally.end(),
                             [&](const auto& x) { return x.first == region[f]; });
      if (it == tally.end())
        tally.emplace_back(region[f], g.face_area[f]);
      else
        it->second += g.face_area[f];
    }
    std::sort(tally.begin(), tally.end());
    int best = tally[0].first;
    double bw = tally[0].second;
    for (const auto& [l, w] : tally)
      if (w > bw) {
        bw = w;
        best = l;
      }
    for (int f : tris[p]) region[f] = best;
  }
}

//! Border lengths of a fragment with each neighbouring label: (through non-sharp edges, through
//! sharp ones).
using FragmentBorders = std::map<int, std::pair<double, double>>;

//! The label a fragment of label `own` joins: the one it shares the longest non-sharp border
//! with, else the longest border; -1 when it touches no other label.
int adopted_label(const FragmentBorders& border, int own) {
  double best_soft = 0.0, best_any = 0.0;
  int bs = -1, ba = -1;
  for (const auto& [l, len] : border) {
    if (l == own) continue;
    if (len.first > best_soft) {
      best_soft = len.first;
      bs = l;
    }
    if (len.first + len.second > best_any) {
      best_any = len.first + len.second;
      ba = l;
    }
  }
  return bs >= 0 ? bs : ba;
}

//! One pass of step 7's fragment joining: the largest edge-connected component of each label
//! keeps it (ties: the first), every other component joins the label adopted_label gives, or
//! becomes a new label (n grows) when it is an isolated piece of the mesh. Returns false, and
//! changes nothing, when every label is already one component.
bool join_fragments(const MeshGeometry& g, std::vector<int>& region, int& n) {
  const int nf = g.mesh.num_faces();
  int ncomp = 0;
  const std::vector<int> comp = components(g, region, &ncomp, true);
  std::vector<double> comp_area(ncomp, 0.0);
  std::vector<int> comp_label(ncomp, -1);
  for (int f = 0; f < nf; ++f) {
    comp_area[comp[f]] += g.face_area[f];
    comp_label[comp[f]] = region[f];
  }
  std::vector<int> keeper(n, -1);
  for (int k = 0; k < ncomp; ++k) {
    int& kp = keeper[comp_label[k]];
    if (kp < 0 || comp_area[k] > comp_area[kp]) kp = k;
  }
  int keepers = 0;
  for (int l = 0; l < n; ++l) keepers += keeper[l] >= 0;
  if (keepers == ncomp) return false;
  std::vector<FragmentBorders> border(ncomp);
  for (int e = 0; e < g.topo.num_edges(); ++e) {
    const Edge& ed = g.topo.edges()[e];
    if (ed.face_count != 2) continue;
    const int ka = comp[ed.f0], kb = comp[ed.f1];
    if (ka == kb) continue;
    const bool soft = !g.sharp[e];
    for (const auto& [x, y] : {std::pair{ka, kb}, std::pair{kb, ka}}) {
      if (keeper[comp_label[x]] == x) continue;
      auto& b = border[x][region[x == ka ? ed.f1 : ed.f0]];
      (soft ? b.first : b.second) += g.edge_length[e];
    }
  }
  std::vector<int> new_label(ncomp);
  for (int k = 0; k < ncomp; ++k) {
    new_label[k] = comp_label[k];
    if (keeper[comp_label[k]] == k) continue;
    const int l = adopted_label(border[k], comp_label[k]);
    new_label[k] = l >= 0 ? l : n++;
  }
  for (int f = 0; f < nf; ++f) region[f] = new_label[comp[f]];
  return true;
}

//! Renumbers the labels 0..n-1 in order of first appearance in the input face order (labels left
//! without triangles disappear) and sets out.input_face_label (the label of each polygon's first
//! triangle); returns n.
int number_by_input_order(const Polygons& polys, int n, std::vector<int>& region,
                          Segmentation& out) {
  const int nf = static_cast<int>(region.size()), np = polys.count;
  std::vector<int> first_tri(np, -1);
  for (int f = nf - 1; f >= 0; --f) first_tri[polys.of(f)] = f;
  std::vector<int> order(nf);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return polys.of(x) < polys.of(y); });
  std::vector<int> map(n, -1);
  int m = 0;
  for (int f : order)
    if (map[region[f]] < 0) map[region[f]] = m++;
  for (int& l : region) l = map[l];
  out.input_face_label.assign(np, 0);
  for (int p = 0; p < np; ++p)
    if (first_tri[p] >= 0) out.input_face_label[p] = region[first_tri[p]];
  return m;
}

//! out.regions from out.face_label and out.input_face_label (n labels): counts, areas,
//! area-weighted mean curvature and descriptor, the cluster covering most of the area.
void region_statistics(const MeshGeometry& g, const CurvatureField& curvature,
                       const std::vector<unsigned char>& reliable, const FaceDescriptors& fd,
                       const std::vector<int>& cluster_of_face, int K, int n, Segmentation& out) {
  const std::vector<int>& region = out.face_label;
  out.regions.assign(n, RegionInfo{});
  std::vector<std::vector<double>> cluster_area(n, std::vector<double>(K + 1, 0.0));
  std::vector<Vec2> ksum(n, Vec2::Zero());
  std::vector<double> kw(n, 0.0);
  std::vector<Vec2> dsum(n, Vec2::Zero());
  std::vector<double> dw(n, 0.0);
  for (int f = 0; f < g.mesh.num_faces(); ++f) {
    RegionInfo& ri = out.regions[region[f]];
    ++ri.triangles;
    ri.area += g.face_area[f];
    cluster_area[region[f]][cluster_of_face[f]] += g.face_area[f];
    // The mean curvature of the face's reliable vertices, else of those with a finite estimate.
    Vec2 k = Vec2::Zero();
    int m = 0;
    for (int pass = 0; pass < 2 && m == 0; ++pass)
      for (int j = 0; j < 3; ++j) {
        const int v = g.mesh.faces[f][j];
        const VertexCurvature& vc = curvature.vertices[v];
        const bool ok = pass == 0 ? reliable[v] != 0
                                  : status_has_estimate(vc.status) && std::isfinite(vc.k1) &&
                                        std::isfinite(vc.k2);
        if (ok) {
          k += Vec2(vc.k1, vc.k2);
          ++m;
        }
      }
    if (m > 0) {
      ksum[region[f]] += g.face_area[f] * k / m;
      kw[region[f]] += g.face_area[f];
    }
    if (fd.has[f]) {
      dsum[region[f]] += g.face_area[f] * fd.desc[f];
      dw[region[f]] += g.face_area[f];
    }
  }
  for (int label : out.input_face_label) ++out.regions[label].input_faces;
  for (int l = 0; l < n; ++l) {
    RegionInfo& ri = out.regions[l];
    if (kw[l] > 0.0) {
      ri.mean_k1 = ksum[l].x() / kw[l];
      ri.mean_k2 = ksum[l].y() / kw[l];
    }
    if (dw[l] > 0.0) ri.mean_descriptor = dsum[l] / dw[l];
    double best = 0.0;
    for (int k = 0; k < K; ++k)
      if (cluster_area[l][k] > best) {
        best = cluster_area[l][k];
        ri.cluster = k;
      }
  }
}

void check_arguments(const Surface& mesh, const CurvatureField& curvature,
                     const SegmentOptions& opt) {
  if (!mesh.is_mesh())
    throw UsageError("segmentation needs a triangle mesh; the input is a point cloud");
  if (curvature.size() != mesh.num_vertices())
    throw UsageError("segment_mesh: the curvature field has " + std::to_string(curvature.size()) +
                     " vertices, the mesh " + std::to_string(mesh.num_vertices()));
  if (opt.clusters < 1) throw UsageError("segment: --clusters must be at least 1");
  if (opt.regions < 0) throw UsageError("segment: --regions must be >= 0");
  if (!std::isfinite(opt.merge_threshold) || opt.merge_threshold < 0.0)
    throw UsageError("segment: the merge threshold must be finite and >= 0");
  if (!std::isfinite(opt.sharp_angle) || opt.sharp_angle < 0.0 || opt.sharp_angle > 180.0)
    throw UsageError("segment: the sharp angle must be between 0 and 180 degrees");
  if (!std::isfinite(opt.curvature_scale) || opt.curvature_scale <= 0.0)
    throw UsageError("segment: the curvature scale must be finite and positive");
  if (opt.relax_iterations < 0 || opt.kmeans_iterations < 1)
    throw UsageError("segment: iteration counts must be positive");
}

}  // namespace

Vec2 curvature_descriptor(double k1, double k2, double length_scale, double curvature_scale) {
  return Vec2(std::tanh(k1 * length_scale / curvature_scale),
              std::tanh(k2 * length_scale / curvature_scale));
}

// The steps of segment.h, in order; each one's time goes to out.timings.
Segmentation segment_mesh(const Surface& mesh, const CurvatureField& curvature,
                          const SegmentOptions& opt, const MeshTopology* topology) {
  const auto t_start = Clock::now();
  check_arguments(mesh, curvature, opt);
  if (topology != nullptr && topology->num_vertices() != mesh.num_vertices())
    throw UsageError("segment_mesh: the topology given is not this mesh's");
  auto report = [&](double f) {
    if (opt.progress) opt.progress(f);
  };
  Segmentation out;

  // 1. Sharp edges; the vertices on them and near them are left out of the clustering.
  auto t0 = Clock::now();
  std::optional<MeshTopology> built;
  const MeshTopology& topo = topology != nullptr ? *topology : built.emplace(mesh);
  SharpEdgeOptions so;
  so.angle_degrees = opt.sharp_angle;
  so.min_line_edges = opt.min_sharp_line_edges;
  out.sharp_edge = detect_sharp_edges(mesh, topo, so);
  const MeshGeometry g(mesh, topo, out.sharp_edge);
  const double L = length_scale(g);
  out.length_scale = L;
  std::vector<unsigned char> reliable = estimated_vertices(topo, curvature);
  out.sharp_exclusion_rings = exclude_near_sharp_edges(g, curvature, L, opt, reliable);
  out.timings.sharp_edges = since(t0);
  report(0.1);

  // 2. Descriptors and K-means; 3. triangle labels from the mean descriptor of their reliable
  // vertices.
  t0 = Clock::now();
  const std::vector<Vec2> vertex_desc = cluster_vertices(g, curvature, reliable, L, opt, out);
  const int K = static_cast<int>(out.cluster_centers.size());
  FaceDescriptors fd;
  const std::vector<int> label =
      label_faces(g, curvature, reliable, vertex_desc, out.cluster_centers, L, opt.threads, fd);
  out.timings.clustering = since(t0);
  report(0.3);

  // 3. Regions.
  t0 = Clock::now();
  const std::vector<int> cluster_of_face = face_clusters(g, label, K);
  int n = 0;
  std::vector<int> region = initial_regions(g, label, opt.open_labels, &n);
  out.initial_regions = n;
  out.timings.regions = since(t0);
  report(0.4);

  // 4. Merging.
  t0 = Clock::now();
  merge_regions(g, fd, region, n, opt, L, out);
  n = compact(region, n - 1);
  out.timings.merging = since(t0);
  report(0.6);

  // 5. Border relaxation, then the pieces it cut merged again.
  t0 = Clock::now();
  if (opt.relax_iterations > 0 && n > 1)
    out.relaxed_faces += relax_borders(g, curvature, reliable, fd, n, L, opt, region);
  n = remerge_pieces(g, fd, opt, L, n, region, out);
  out.timings.relaxation = since(t0);
  report(0.7);

  // 6. Rectification.
  t0 = Clock::now();
  if (opt.rectify && n > 1)
    out.rectified_faces =
        detail::rectify_boundaries(g, curvature, reliable, region_means(g, fd, region, n), region,
                                   opt.rectification, opt.threads);
  out.timings.rectification = since(t0);
  report(0.9);

  // 7. Per-polygon vote, then fragments join a neighbour, until every label is one connected
  // region (a few passes at most); labels numbered in input order.
  const bool has_source = mesh.face_source.size() == mesh.faces.size() && mesh.input_face_count > 0;
  const Polygons polys{mesh, has_source, has_source ? mesh.input_face_count : mesh.num_faces()};
  polygon_vote(g, polys, region);
  for (int pass = 0; pass < 8 && join_fragments(g, region, n); ++pass)
    polygon_vote(g, polys, region);
  n = number_by_input_order(polys, n, region, out);
  out.face_label = std::move(region);

  region_statistics(g, curvature, reliable, fd, cluster_of_face, K, n, out);
  out.timings.total = since(t_start);
  report(1.0);
  return out;
}

}  // namespace curv::segment
