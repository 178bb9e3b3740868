#include "curv/segment/segment.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/segment/kmeans.h"
#include "curv/segment/sharp_edges.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>

namespace curv::segment {

using Vec2 = Eigen::Vector2d;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

//! Mesh data shared by the steps.
struct Context {
  const Surface& mesh;
  const MeshTopology& topo;
  const std::vector<unsigned char>& sharp;
  std::vector<double> face_area;
  std::vector<double> edge_length;
  std::vector<unsigned char> convex;  //!< per edge: the surface bends outward across it

  //! The face across edge e from f through a non-sharp manifold edge, or -1.
  int across(int e, int f) const {
    if (e < 0) return -1;
    const Edge& ed = topo.edges()[e];
    if (ed.face_count != 2 || sharp[e]) return -1;
    return ed.f0 == f ? ed.f1 : ed.f0;
  }
  //! The other face of a manifold edge (sharp or not), or -1.
  int other(int e, int f) const {
    if (e < 0) return -1;
    const Edge& ed = topo.edges()[e];
    if (ed.face_count != 2) return -1;
    return ed.f0 == f ? ed.f1 : ed.f0;
  }
};

//! Connected components of equal label through non-sharp edges (or through any manifold edge),
//! numbered by smallest face.
std::vector<int> components(const Context& c, const std::vector<int>& label, int* count,
                            bool through_sharp = false) {
  const int nf = c.mesh.num_faces();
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
        const int e = c.topo.face_edges(f)[i];
        const int o = through_sharp ? c.other(e, f) : c.across(e, f);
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
void grow_labels(const Context& c, std::vector<int>& label) {
  const int nf = c.mesh.num_faces();
  std::vector<int> frontier;
  for (int f = 0; f < nf; ++f)
    if (label[f] < 0)
      for (int i = 0; i < 3; ++i) {
        const int o = c.across(c.topo.face_edges(f)[i], f);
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
        const int e = c.topo.face_edges(f)[i];
        const int o = c.across(e, f);
        if (o < 0 || label[o] < 0) continue;
        if (c.edge_length[e] > best_len || (c.edge_length[e] == best_len && label[o] < best)) {
          best_len = c.edge_length[e];
          best = label[o];
        }
      }
      if (best >= 0) updates.emplace_back(f, best);
    }
    frontier.clear();
    for (const auto& [f, l] : updates) label[f] = l;
    for (const auto& [f, l] : updates)
      for (int i = 0; i < 3; ++i) {
        const int o = c.across(c.topo.face_edges(f)[i], f);
        if (o >= 0 && label[o] < 0) frontier.push_back(o);
      }
    std::sort(frontier.begin(), frontier.end());
    frontier.erase(std::unique(frontier.begin(), frontier.end()), frontier.end());
  }
}

struct Border {
  double length = 0.0, sharp = 0.0, convex_sharp = 0.0;  //!< convex_sharp: the convex part of `sharp`
};

struct Region {
  double area = 0.0;
  Vec2 desc_sum = Vec2::Zero();  //!< sum of area x descriptor over faces with a descriptor
  double desc_area = 0.0;
  std::map<int, Border> nbr;
  int version = 0;
  bool alive = true;
  Vec2 mean() const { return desc_area > 0.0 ? Vec2(desc_sum / desc_area) : Vec2::Zero(); }
};

struct Candidate {
  double key;
  int a, b, va, vb;
  bool operator>(const Candidate& o) const {
    if (key != o.key) return key > o.key;
    if (a != o.a) return a > o.a;
    return b > o.b;
  }
};

//! Greedy merging of regions (step 4). `region` maps faces to regions 0..n-1 on input and to
//! merged region ids (not compact) on output.
void merge_regions(const Context& c, const std::vector<Vec2>& face_desc, const std::vector<unsigned char>& has_desc,
                   std::vector<int>& region, int n, const SegmentOptions& opt, double L, Segmentation& out) {
  const int nf = c.mesh.num_faces();
  std::vector<Region> r(n);
  for (int f = 0; f < nf; ++f) {
    Region& g = r[region[f]];
    g.area += c.face_area[f];
    if (has_desc[f]) {
      g.desc_sum += c.face_area[f] * face_desc[f];
      g.desc_area += c.face_area[f];
    }
  }
  for (int e = 0; e < c.topo.num_edges(); ++e) {
    const Edge& ed = c.topo.edges()[e];
    if (ed.face_count != 2) continue;
    const int a = region[ed.f0], b = region[ed.f1];
    if (a == b) continue;
    for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
      Border& bd = r[x].nbr[y];
      bd.length += c.edge_length[e];
      if (c.sharp[e]) {
        bd.sharp += c.edge_length[e];
        if (c.convex[e]) bd.convex_sharp += c.edge_length[e];
      }
    }
  }
  // Union-find of merged ids.
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };

  int alive = n;
  const int target = opt.regions > 0 ? opt.regions : 1;
  auto cost = [&](int a, int b, const Border& bd) {
    const Region& ra = r[a];
    const Region& rb = r[b];
    double delta2 = 0.0;
    if (ra.desc_area > 0.0 && rb.desc_area > 0.0) delta2 = (ra.mean() - rb.mean()).squaredNorm();
    const double hm = ra.area + rb.area > 0.0 ? ra.area * rb.area / (ra.area + rb.area) : 0.0;
    return bd.length > 0.0 ? hm * (delta2 + opt.merge_shape_weight) / (bd.length * L)
                           : std::numeric_limits<double>::infinity();
  };
  auto mostly_sharp = [](const Border& bd) { return bd.sharp > 0.5 * bd.length; };

  // One greedy pass, cheapest pair first. The sharp part of a border multiplies the cost by
  // 1 + sharp_merge_penalty x (sharp fraction); with a threshold, mostly-sharp borders are never
  // crossed; with a region count they are, last (tiny sharp-bounded pieces still go early).
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap;
  auto push = [&](int a, int b, const Border& bd) {
    if (a > b) return;  // each pair once
    if (opt.regions <= 0 && mostly_sharp(bd)) return;
    const double sharp = bd.sharp - (1.0 - opt.convex_sharp_weight) * bd.convex_sharp;
    const double key = cost(a, b, bd) * (1.0 + opt.sharp_merge_penalty * sharp / bd.length);
    heap.push({key, a, b, r[a].version, r[b].version});
  };
  for (int a = 0; a < n; ++a)
    for (const auto& [b, bd] : r[a].nbr) push(a, b, bd);
  while (!heap.empty() && alive > target) {
    const Candidate cand = heap.top();
    heap.pop();
    if (!r[cand.a].alive || !r[cand.b].alive || r[cand.a].version != cand.va || r[cand.b].version != cand.vb)
      continue;
    if (opt.regions <= 0 && cand.key >= opt.merge_threshold) break;
    // Merge b into a (a < b).
    const int a = cand.a, b = cand.b;
    const bool sharp_merge = mostly_sharp(r[a].nbr[b]);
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
    parent[b] = a;
    --alive;
    ++out.merges;
    if (sharp_merge) ++out.sharp_merges;
    for (const auto& [x, bd] : ra.nbr) {
      if (a < x) push(a, x, bd);
      else push(x, a, r[x].nbr[a]);
    }
  }
  for (int f = 0; f < nf; ++f) region[f] = find(region[f]);
}

//! Compacts labels by first appearance in `order` of faces.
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

Plateaus region_plateaus(const Context& c, const std::vector<int>& region, int n,
                         const std::vector<unsigned char>& has_desc, const std::vector<Vec2>& face_raw) {
  const int nf = c.mesh.num_faces();
  std::vector<std::vector<int>> members(n);
  for (int f = 0; f < nf; ++f)
    if (has_desc[f]) members[region[f]].push_back(f);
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
      for (int f : members[l]) vals.emplace_back(face_raw[f][comp], c.face_area[f]);
      p.median[l][comp] = weighted_percentile(vals, 0.5);
    }
  std::vector<std::pair<int, int>> pairs;
  for (int e = 0; e < c.topo.num_edges(); ++e) {
    const Edge& ed = c.topo.edges()[e];
    if (ed.face_count != 2 || c.sharp[e]) continue;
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
    for (int f : members[a]) vals.emplace_back((face_raw[f] - p.median[a]).dot(u), c.face_area[f]);
    const Vec2 pa = p.median[a] + std::min(0.0, weighted_percentile(vals, 0.2)) * u;
    vals.clear();
    for (int f : members[b]) vals.emplace_back((face_raw[f] - p.median[b]).dot(u), c.face_area[f]);
    const Vec2 pb = p.median[b] + std::max(0.0, weighted_percentile(vals, 0.8)) * u;
    p.pair[{a, b}] = {pa, pb};
  }
  return p;
}

}  // namespace

Vec2 curvature_descriptor(double k1, double k2, double length_scale, double curvature_scale) {
  return Vec2(std::tanh(k1 * length_scale / curvature_scale), std::tanh(k2 * length_scale / curvature_scale));
}

Segmentation segment_mesh(const Surface& mesh, const CurvatureField& curvature, const SegmentOptions& opt) {
  const auto t_start = Clock::now();
  if (!mesh.is_mesh()) throw UsageError("segmentation needs a triangle mesh; the input is a point cloud");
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
  const int nf = mesh.num_faces(), nv = mesh.num_vertices();
  const bool has_source = mesh.face_source.size() == mesh.faces.size() && mesh.input_face_count > 0;
  auto report = [&](double f) {
    if (opt.progress) opt.progress(f);
  };

  Segmentation out;
  // 1. Sharp edges.
  auto t0 = Clock::now();
  const MeshTopology topo(mesh);
  SharpEdgeOptions so;
  so.angle_degrees = opt.sharp_angle;
  so.min_line_edges = opt.min_sharp_line_edges;
  out.sharp_edge = detect_sharp_edges(mesh, topo, so);
  Context c{mesh, topo, out.sharp_edge, std::vector<double>(nf), std::vector<double>(topo.num_edges()), {}};
  double total_area = 0.0;
  for (int f = 0; f < nf; ++f) {
    const Face& fv = mesh.faces[f];
    c.face_area[f] = 0.5 * (mesh.positions[fv[1]] - mesh.positions[fv[0]])
                               .cross(mesh.positions[fv[2]] - mesh.positions[fv[0]])
                               .norm();
    total_area += c.face_area[f];
  }
  if (!(total_area > 0.0) || !std::isfinite(total_area))
    throw InputError(mesh.source + ": the mesh has no face of positive area: nothing to segment");
  for (int e = 0; e < topo.num_edges(); ++e) {
    const Edge& ed = topo.edges()[e];
    c.edge_length[e] = (mesh.positions[ed.v0] - mesh.positions[ed.v1]).norm();
  }
  c.convex.assign(topo.num_edges(), 0);
  for (int e = 0; e < topo.num_edges(); ++e) {
    const Edge& ed = topo.edges()[e];
    if (ed.face_count != 2) continue;
    const Face& f0 = mesh.faces[ed.f0];
    const Face& f1 = mesh.faces[ed.f1];
    int opp = f1[0];
    for (int k = 0; k < 3; ++k)
      if (f1[k] != ed.v0 && f1[k] != ed.v1) opp = f1[k];
    const Vec3& p0 = mesh.positions[f0[0]];
    const Vec3 n0 = (mesh.positions[f0[1]] - p0).cross(mesh.positions[f0[2]] - p0);
    c.convex[e] = n0.dot(mesh.positions[opp] - mesh.positions[ed.v0]) < 0.0;
  }
  const double L = std::sqrt(total_area);
  out.length_scale = L;
  std::vector<unsigned char> reliable(nv, 0);
  for (int v = 0; v < nv; ++v)
    reliable[v] = topo.is_referenced(v) && status_has_estimate(curvature.vertices[v].status) &&
                  std::isfinite(curvature.vertices[v].k1) && std::isfinite(curvature.vertices[v].k2);
  // Vertices on sharp edges, and those the estimator contaminated around them, are not used.
  {
    std::vector<int> dist(nv, -1);
    std::vector<int> frontier, next;
    for (int e = 0; e < topo.num_edges(); ++e)
      if (out.sharp_edge[e])
        for (int v : {topo.edges()[e].v0, topo.edges()[e].v1})
          if (dist[v] < 0) {
            dist[v] = 0;
            frontier.push_back(v);
          }
    constexpr int kMaxRings = 8;
    for (int d = 1; d <= kMaxRings && !frontier.empty(); ++d) {
      next.clear();
      for (int v : frontier)
        for (int w : topo.vertex_neighbors(v))
          if (dist[w] < 0) {
            dist[w] = d;
            next.push_back(w);
          }
      std::sort(next.begin(), next.end());
      frontier.swap(next);
    }
    int depth = opt.sharp_exclusion_rings;
    double level = std::numeric_limits<double>::infinity();  // contamination level (automatic)
    if (depth < 0) {
      // Automatic: the high percentile of |descriptor| over the vertices d rings from sharp edges,
      // against the same farther away; contamination decays with d, genuine curvature along an edge does
      // not. The depth is the last ring before the excess over the far field halves (0 if it
      // never does within six rings).
      std::vector<std::vector<double>> by_ring(kMaxRings + 2);
      for (int v = 0; v < nv; ++v) {
        if (!reliable[v] || dist[v] == 0) continue;
        const double m = curvature_descriptor(curvature.vertices[v].k1, curvature.vertices[v].k2, L,
                                              opt.curvature_scale).norm();
        by_ring[dist[v] < 0 ? kMaxRings + 1 : dist[v]].push_back(m);
      }
      // The 90th percentile: contamination is patchy (an estimator's reweighting fails at some
      // places along a crease, more at corners), a median would miss it.
      auto median = [](std::vector<double>& x) {
        const std::size_t k = x.size() * 9 / 10;
        std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
        return x[k];
      };
      depth = 0;
      // Far field: seven rings and beyond; on a small mesh, the deepest rings that hold 20
      // vertices (at least three rings from sharp edges).
      std::vector<double> far;
      int far_from = 7;
      for (int d = kMaxRings + 1; d >= 3; --d) {
        far.insert(far.end(), by_ring[d].begin(), by_ring[d].end());
        far_from = d;
        if (d <= 7 && far.size() >= 20) break;
      }
      if (far.size() >= 20 && by_ring[1].size() >= 20) {
        const double m_far = median(far);
        const double m1 = median(by_ring[1]);
        if (m1 > m_far + 0.25) {
          for (int d = 2; d <= std::min(6, far_from); ++d) {
            if (by_ring[d].size() < 20) break;
            if (median(by_ring[d]) <= m_far + 0.5 * (m1 - m_far)) {
              depth = d - 1;
              level = m_far + 0.5 * (m1 - m_far);
              break;
            }
          }
        }
      }
    }
    out.sharp_exclusion_rings = depth;
    // Beyond `depth`, up to twice as far plus one ring (where creases meet, supports see two of
    // them), a vertex still above the contamination level is left out too.
    for (int v = 0; v < nv; ++v) {
      if (dist[v] < 0) continue;
      if (dist[v] <= depth) {
        reliable[v] = 0;
      } else if (depth > 0 && dist[v] <= 2 * depth + 1 && reliable[v] &&
                 curvature_descriptor(curvature.vertices[v].k1, curvature.vertices[v].k2, L, opt.curvature_scale)
                         .norm() > level) {
        reliable[v] = 0;
      }
    }
  }
  out.timings.sharp_edges = since(t0);
  report(0.1);

  // 2. Descriptors and K-means.
  t0 = Clock::now();
  std::vector<Vec2> desc(nv, Vec2::Zero());
  std::vector<double> vertex_area(nv, 0.0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) vertex_area[mesh.faces[f][k]] += c.face_area[f] / 3.0;
  std::vector<Vec2> points;
  std::vector<double> weights;
  std::vector<int> point_vertex;
  for (int v = 0; v < nv; ++v) {
    if (!reliable[v]) continue;
    desc[v] = curvature_descriptor(curvature.vertices[v].k1, curvature.vertices[v].k2, L, opt.curvature_scale);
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
  for (std::size_t i = 0; i < point_vertex.size(); ++i) out.vertex_cluster[point_vertex[i]] = km.assignment[i];
  const int K = static_cast<int>(km.centers.size());

  // 3. Triangle labels from the mean descriptor of their reliable vertices.
  std::vector<Vec2> face_desc(nf, Vec2::Zero());
  std::vector<Vec2> face_raw(nf, Vec2::Zero());  // mean (k1 L, k2 L), not saturated
  std::vector<unsigned char> has_desc(nf, 0);
  std::vector<int> label(nf, -1);
  parallel_for(nf, opt.threads, 4096, [&](int begin, int end) {
    for (int f = begin; f < end; ++f) {
      Vec2 s = Vec2::Zero(), raw = Vec2::Zero();
      int m = 0;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.faces[f][k];
        if (reliable[v]) {
          s += desc[v];
          raw += L * Vec2(curvature.vertices[v].k1, curvature.vertices[v].k2);
          ++m;
        }
      }
      if (m == 0 || K == 0) continue;
      face_desc[f] = s / m;
      face_raw[f] = raw / m;
      has_desc[f] = 1;
      int best = 0;
      double bd = std::numeric_limits<double>::infinity();
      for (int k = 0; k < K; ++k) {
        const double d = (face_desc[f] - km.centers[k]).squaredNorm();
        if (d < bd) {
          bd = d;
          best = k;
        }
      }
      label[f] = best;
    }
  });
  out.timings.clustering = since(t0);
  report(0.3);

  // Regions: an opening of the cluster labels (triangles next to another cluster across a
  // non-sharp edge are set aside) breaks one- and two-triangle bridges and strips (a blurred band
  // along a border, triangles at a junction of three regions) that would otherwise chain regions
  // of one cluster together; connected components of the rest are the regions, and the set-aside
  // triangles and those without a descriptor grow back into them, longest shared edge first.
  t0 = Clock::now();
  std::vector<int> cluster_of_face = label;
  grow_labels(c, cluster_of_face);
  for (int& l : cluster_of_face)
    if (l < 0) l = K;  // no reliable vertex anywhere in its sharp-bounded patch
  int n = 0;
  std::vector<int> region;
  {
    std::vector<int> kept = label;
    if (opt.open_labels) {
      for (int f = 0; f < nf; ++f) {
        if (label[f] < 0) continue;
        for (int i = 0; i < 3; ++i) {
          const int o = c.across(topo.face_edges(f)[i], f);
          if (o >= 0 && label[o] >= 0 && label[o] != label[f]) {
            kept[f] = -1;
            break;
          }
        }
      }
      // Patches (bounded by sharp edges) where nothing is left keep their labels.
      int np0 = 0;
      const std::vector<int> patch = components(c, std::vector<int>(nf, 0), &np0);
      std::vector<unsigned char> alive(np0, 0);
      for (int f = 0; f < nf; ++f)
        if (kept[f] >= 0) alive[patch[f]] = 1;
      for (int f = 0; f < nf; ++f)
        if (!alive[patch[f]]) kept[f] = label[f];
    }
    region = components(c, kept, &n);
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
    grow_labels(c, region);
    // Patches without any descriptor: one region each.
    std::vector<int> rest(nf, 0);
    for (int f = 0; f < nf; ++f) rest[f] = region[f] < 0 ? -1 : 0;
    int nr = 0;
    const std::vector<int> rc = components(c, rest, &nr);
    std::vector<int> rmap(nr, -1);
    for (int f = 0; f < nf; ++f)
      if (region[f] < 0) {
        if (rmap[rc[f]] < 0) rmap[rc[f]] = m++;
        region[f] = rmap[rc[f]];
      }
    n = m;
  }
  out.initial_regions = n;
  out.timings.regions = since(t0);
  report(0.4);

  // 4. Merging.
  t0 = Clock::now();
  merge_regions(c, face_desc, has_desc, region, n, opt, L, out);
  n = compact(region, n - 1);
  out.timings.merging = since(t0);
  report(0.6);

  auto region_means = [&](const std::vector<int>& lab, int count) {
    std::vector<Vec2> sum(count, Vec2::Zero());
    std::vector<double> w(count, 0.0);
    for (int f = 0; f < nf; ++f)
      if (has_desc[f]) {
        sum[lab[f]] += c.face_area[f] * face_desc[f];
        w[lab[f]] += c.face_area[f];
      }
    for (int i = 0; i < count; ++i)
      if (w[i] > 0.0) sum[i] /= w[i];
    return sum;
  };

  // 5. Border relaxation.
  t0 = Clock::now();
  if (opt.relax_iterations > 0 && n > 1) {
    std::vector<Vec2> raw(nv, Vec2::Zero());
    for (int v = 0; v < nv; ++v)
      if (reliable[v]) raw[v] = L * Vec2(curvature.vertices[v].k1, curvature.vertices[v].k2);
    const Plateaus plateaus = region_plateaus(c, region, n, has_desc, face_raw);
    std::vector<int> next(region);
    for (int it = 0; it < opt.relax_iterations; ++it) {
      parallel_for(nf, opt.threads, 4096, [&](int begin, int end) {
        int cand[3];
        for (int f = begin; f < end; ++f) {
          next[f] = region[f];
          if (!has_desc[f]) continue;
          const int own = region[f];
          int nc = 0;
          for (int i = 0; i < 3; ++i) {
            const int o = c.across(topo.face_edges(f)[i], f);
            if (o < 0 || region[o] == own) continue;
            if (std::find(cand, cand + nc, region[o]) == cand + nc) cand[nc++] = region[o];
          }
          if (nc == 0) continue;
          for (int x = 1; x < nc; ++x)  // insertion sort of at most three
            for (int y = x; y > 0 && cand[y] < cand[y - 1]; --y) std::swap(cand[y], cand[y - 1]);
          // For each neighbouring region b, each vertex votes own-or-b by which plateau of the pair
          // it is nearer; the most decided vote wins (vertices on the true border sit halfway and
          // say little; the face's other vertex tells which side it is on).
          int best = own;
          double best_margin = 0.0;
          bool any = false;
          for (int j = 0; j < nc; ++j) {
            const int b = cand[j];
            const Vec2 pa = plateaus.of(own, b), pb = plateaus.of(b, own);
            for (int k = 0; k < 3; ++k) {
              const int v = mesh.faces[f][k];
              if (!reliable[v]) continue;
              const double m = (raw[v] - pa).squaredNorm() - (raw[v] - pb).squaredNorm();  // > 0: b
              if (!any || std::abs(m) > std::abs(best_margin)) {
                any = true;
                best_margin = m;
                best = m > 0.0 ? b : own;
              }
            }
          }
          next[f] = best;
        }
      });
      int changed = 0;
      for (int f = 0; f < nf; ++f) changed += next[f] != region[f];
      if (changed == 0) break;
      out.relaxed_faces += changed;
      region.swap(next);
    }
  }
  // Relaxation can cut a region in two (a bridge of blurred triangles at a junction moved back
  // to its side): every connected piece becomes a region, and the merging runs again, which
  // absorbs small pieces (their cost is small) and keeps large ones apart.
  {
    int m = 0;
    std::vector<int> pieces = components(c, region, &m, true);
    if (m > n) {
      merge_regions(c, face_desc, has_desc, pieces, m, opt, L, out);
      n = compact(pieces, m - 1);
      region.swap(pieces);
    }
  }
  out.timings.relaxation = since(t0);
  report(0.7);

  // 6. Rectification.
  t0 = Clock::now();
  if (opt.rectify && n > 1)
    out.rectified_faces = rectify_boundaries(mesh, topo, curvature, out.sharp_edge, reliable,
                                             region_means(region, n), region, opt.rectification, opt.threads);
  out.timings.rectification = since(t0);
  report(0.9);

  // 7. Per-polygon vote, then fragments join a neighbour, until every label is one connected
  // region (a few passes at most).
  const int np = has_source ? mesh.input_face_count : nf;
  auto source = [&](int f) { return has_source ? mesh.face_source[f] : f; };
  auto polygon_vote = [&]() {
    if (!has_source || np == nf) return;
    std::vector<std::vector<int>> tris(np);
    for (int f = 0; f < nf; ++f) tris[source(f)].push_back(f);
    std::vector<std::pair<int, double>> tally;
    for (int p = 0; p < np; ++p) {
      if (tris[p].size() < 2) continue;
      tally.clear();
      for (int f : tris[p]) {
        auto it = std::find_if(tally.begin(), tally.end(), [&](const auto& x) { return x.first == region[f]; });
        if (it == tally.end()) tally.emplace_back(region[f], c.face_area[f]);
        else it->second += c.face_area[f];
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
  };
  polygon_vote();
  for (int pass = 0; pass < 8; ++pass) {
    int ncomp = 0;
    const std::vector<int> comp = components(c, region, &ncomp, true);
    std::vector<double> comp_area(ncomp, 0.0);
    std::vector<int> comp_label(ncomp, -1);
    for (int f = 0; f < nf; ++f) {
      comp_area[comp[f]] += c.face_area[f];
      comp_label[comp[f]] = region[f];
    }
    // The largest component of each label keeps it (ties: the first).
    std::vector<int> keeper(n, -1);
    for (int k = 0; k < ncomp; ++k) {
      int& kp = keeper[comp_label[k]];
      if (kp < 0 || comp_area[k] > comp_area[kp]) kp = k;
    }
    int keepers = 0;
    for (int l = 0; l < n; ++l) keepers += keeper[l] >= 0;
    if (keepers == ncomp) break;
    // Each other component joins the neighbouring label it shares the longest border with
    // (non-sharp edges first, then any edge).
    std::vector<std::map<int, std::pair<double, double>>> border(ncomp);
    for (int e = 0; e < topo.num_edges(); ++e) {
      const Edge& ed = topo.edges()[e];
      if (ed.face_count != 2) continue;
      const int ka = comp[ed.f0], kb = comp[ed.f1];
      if (ka == kb) continue;
      const bool soft = !out.sharp_edge[e];
      for (const auto& [x, y] : {std::pair{ka, kb}, std::pair{kb, ka}}) {
        if (keeper[comp_label[x]] == x) continue;
        auto& b = border[x][region[x == ka ? ed.f1 : ed.f0]];
        (soft ? b.first : b.second) += c.edge_length[e];
      }
    }
    std::vector<int> new_label(ncomp);
    for (int k = 0; k < ncomp; ++k) {
      new_label[k] = comp_label[k];
      if (keeper[comp_label[k]] == k) continue;
      double best_soft = 0.0, best_any = 0.0;
      int bs = -1, ba = -1;
      for (const auto& [l, len] : border[k]) {
        if (l == comp_label[k]) continue;
        if (len.first > best_soft) {
          best_soft = len.first;
          bs = l;
        }
        if (len.first + len.second > best_any) {
          best_any = len.first + len.second;
          ba = l;
        }
      }
      if (bs >= 0) new_label[k] = bs;
      else if (ba >= 0) new_label[k] = ba;
      else new_label[k] = n++;  // an isolated piece of the mesh: a region of its own
    }
    for (int f = 0; f < nf; ++f) region[f] = new_label[comp[f]];
    polygon_vote();
  }

  // Labels in order of first appearance in the input face order.
  {
    std::vector<int> first_tri(np, -1);
    for (int f = nf - 1; f >= 0; --f) first_tri[source(f)] = f;
    std::vector<int> order(nf);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return source(x) < source(y); });
    std::vector<int> map(n, -1);
    int m = 0;
    for (int f : order)
      if (map[region[f]] < 0) map[region[f]] = m++;
    for (int& l : region) l = map[l];  // labels left without triangles disappear
    n = m;
    out.input_face_label.assign(np, 0);
    for (int p = 0; p < np; ++p)
      if (first_tri[p] >= 0) out.input_face_label[p] = region[first_tri[p]];
  }
  out.face_label = region;

  // Statistics.
  out.regions.assign(n, RegionInfo{});
  std::vector<std::vector<double>> cluster_area(n, std::vector<double>(K + 1, 0.0));
  std::vector<Vec2> ksum(n, Vec2::Zero());
  std::vector<double> kw(n, 0.0);
  std::vector<Vec2> dsum(n, Vec2::Zero());
  std::vector<double> dw(n, 0.0);
  for (int f = 0; f < nf; ++f) {
    RegionInfo& ri = out.regions[region[f]];
    ++ri.triangles;
    ri.area += c.face_area[f];
    cluster_area[region[f]][cluster_of_face[f]] += c.face_area[f];
    Vec2 k = Vec2::Zero();
    int m = 0;
    for (int pass = 0; pass < 2 && m == 0; ++pass)
      for (int j = 0; j < 3; ++j) {
        const int v = mesh.faces[f][j];
        const VertexCurvature& vc = curvature.vertices[v];
        const bool ok = pass == 0 ? reliable[v] != 0 : status_has_estimate(vc.status) && std::isfinite(vc.k1) && std::isfinite(vc.k2);
        if (ok) {
          k += Vec2(vc.k1, vc.k2);
          ++m;
        }
      }
    if (m > 0) {
      ksum[region[f]] += c.face_area[f] * k / m;
      kw[region[f]] += c.face_area[f];
    }
    if (has_desc[f]) {
      dsum[region[f]] += c.face_area[f] * face_desc[f];
      dw[region[f]] += c.face_area[f];
    }
  }
  for (int p = 0; p < np; ++p) ++out.regions[out.input_face_label[p]].input_faces;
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
  out.timings.total = since(t_start);
  report(1.0);
  return out;
}

}  // namespace curv::segment
