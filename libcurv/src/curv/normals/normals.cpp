#include "curv/normals/normals.h"
#include "curv/normals/cloud_orientation.h"

#include "curv/core/error.h"
#include "curv/core/validate.h"
#include "curv/neighborhoods/neighborhoods.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <tuple>

namespace curv {

namespace {

// A face is degenerate when an index repeats or |e1 x e2| <= kDegenerateSin x (longest edge)^2,
// i.e. the triangle's largest angle is within ~1e-12 rad of 180 degrees: its normal would be
// rounding noise.
constexpr double kDegenerateSin = 1e-12;
// A vertex sum whose length is below this fraction of the sum of its contributions' lengths has
// cancelled out (opposite faces): no usable direction.
constexpr double kCancellation = 1e-12;
// A PCA neighbourhood is planar-usable when its middle eigenvalue exceeds this fraction of the
// largest (otherwise the points are collinear or coincident and the plane is undetermined).
constexpr double kPcaRankTolerance = 1e-10;
// Relative size under which a sign vote is a tie.
constexpr double kVoteTie = 1e-6;

// Twice the area vector of face f (cross(p1 - p0, p2 - p0)), or false if the face is degenerate.
bool face_cross(const Surface& m, const Face& f, Vec3& c) {
  if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) return false;
  const Vec3& p0 = m.positions[f[0]];
  const Vec3& p1 = m.positions[f[1]];
  const Vec3& p2 = m.positions[f[2]];
  const Vec3 a = p1 - p0, b = p2 - p0;
  c = a.cross(b);
  const double lmax2 = std::max({a.squaredNorm(), b.squaredNorm(), (p2 - p1).squaredNorm()});
  const double cn = c.norm();
  return std::isfinite(cn) && cn > kDegenerateSin * lmax2;
}

// Contribution of corner j of face f (with non-degenerate area vector c) to its vertex's normal.
Vec3 corner_contribution(NormalMethod method, const Surface& m, const Face& f, int j,
                         const Vec3& c) {
  switch (method) {
    case NormalMethod::area: return c;  // area-weighted unit normal, up to the common factor 2
    case NormalMethod::angle: {
      const Vec3& p = m.positions[f[j]];
      const Vec3 e1 = m.positions[f[(j + 1) % 3]] - p;
      const Vec3 e2 = m.positions[f[(j + 2) % 3]] - p;
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      return c.normalized() * angle;
    }
    default: {  // max1999
      const Vec3& p = m.positions[f[j]];
      const Vec3 e1 = m.positions[f[(j + 1) % 3]] - p;
      const Vec3 e2 = m.positions[f[(j + 2) % 3]] - p;
      return e1.cross(e2) / (e1.squaredNorm() * e2.squaredNorm());
    }
  }
}

Vec3 finish(const Vec3& sum, double magnitude) {
  const double n = sum.norm();
  if (!std::isfinite(n) || !(n > kCancellation * magnitude) || n == 0.0) return Vec3::Zero();
  return sum / n;
}

// Face-based vertex normals (max1999, area, angle). With a topology the loop runs per vertex in
// parallel; without, per face in one thread. Both add the contributions of a vertex in increasing
// face index, so the results are bitwise identical.
std::vector<Vec3> face_based_normals(const Surface& m, const MeshTopology* topology,
                                     NormalMethod method) {
  const int nv = m.num_vertices();
  std::vector<Vec3> out(static_cast<size_t>(nv), Vec3::Zero());
  if (topology) {
#pragma omp parallel for schedule(static)
    for (int v = 0; v < nv; ++v) {
      Vec3 sum = Vec3::Zero();
      double mag = 0.0;
      for (int fi : topology->vertex_faces(v)) {
        const Face& f = m.faces[fi];
        Vec3 c;
        if (!face_cross(m, f, c)) continue;
        const int j = f[0] == v ? 0 : f[1] == v ? 1 : 2;
        const Vec3 w = corner_contribution(method, m, f, j, c);
        sum += w;
        mag += w.norm();
      }
      out[v] = finish(sum, mag);
    }
  } else {
    std::vector<double> mag(static_cast<size_t>(nv), 0.0);
    for (const Face& f : m.faces) {
      Vec3 c;
      if (!face_cross(m, f, c)) continue;
      for (int j = 0; j < 3; ++j) {
        const Vec3 w = corner_contribution(method, m, f, j, c);
        out[f[j]] += w;
        mag[f[j]] += w.norm();
      }
    }
    for (int v = 0; v < nv; ++v) out[v] = finish(out[v], mag[v]);
  }
  return out;
}

std::vector<Vec3> input_normals(const Surface& s) {
  if (!s.has_normals())
    throw UsageError(
        "normal method 'input': " + (s.source.empty() ? std::string("the surface") : s.source) +
        " has no normals");
  if (s.normals.size() != s.positions.size())
    throw UsageError("normal method 'input': " + std::to_string(s.normals.size()) +
                     " normals for " + std::to_string(s.positions.size()) + " vertices");
  std::vector<Vec3> out(s.normals.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const double n = s.normals[i].norm();
    out[i] = (std::isfinite(n) && n > 0.0) ? Vec3(s.normals[i] / n) : Vec3::Zero();
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// PCA normals and their orientation.

// Unoriented PCA normals; nbr[i * (k - 1) + t] lists the k - 1 nearest other points (-1 padding).
void pca_unoriented(const std::vector<Vec3>& pos, int k, std::vector<Vec3>& normals,
                    std::vector<int>& nbr) {
  const int n = static_cast<int>(pos.size());
  const int stride = k - 1;
  normals.assign(pos.size(), Vec3::Zero());
  nbr.assign(pos.size() * static_cast<size_t>(stride), -1);
  const PointIndex index(pos);
#pragma omp parallel
  {
    std::vector<Neighbor> nb;
#pragma omp for schedule(dynamic, 256)
    for (int i = 0; i < n; ++i) {
      index.knn_of(i, stride, nb);
      int* row = nbr.data() + static_cast<size_t>(i) * stride;
      for (size_t t = 0; t < nb.size(); ++t) row[t] = nb[t].index;
      if (nb.size() < 2) continue;
      // Coordinates relative to p_i, to keep the covariance free of cancellation.
      const Vec3& pi = pos[i];
      Vec3 mean = Vec3::Zero();
      for (const auto& q : nb) mean += pos[q.index] - pi;
      mean /= static_cast<double>(nb.size() + 1);  // p_i itself contributes the zero vector
      Eigen::Matrix3d cov = mean * mean.transpose();
      for (const auto& q : nb) {
        const Vec3 d = pos[q.index] - pi - mean;
        cov.noalias() += d * d.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
      if (es.info() != Eigen::Success) continue;
      const Vec3 ev = es.eigenvalues();  // increasing
      if (!(ev[2] > 0.0) || !(ev[1] > kPcaRankTolerance * ev[2])) continue;
      normals[i] = es.eigenvectors().col(0).normalized();
    }
  }
}

// Consistent orientation (Hoppe et al. 1992): minimum spanning tree of the symmetric kNN graph
// with cost 1 - |n_i . n_j|, grown by Prim from a seed per connected component, each normal
// flipped to agree with its tree parent. Then one global sign per component: the majority of the
// reference normals when given, otherwise the sign of the flux sum_i n_i . (p_i - c) (positive for
// outward normals of a closed surface by the divergence theorem: 3 x volume), then the seed rule,
// then a fixed convention for flat patches.
// The symmetric neighbour graph (CSR) among the points with a normal: each list sorted, without
// repeats (mutual neighbours appear once).
struct Adjacency {
  std::vector<int> offset, adj;
};

Adjacency symmetric_adjacency(const std::vector<int>& nbr, int stride,
                              const std::vector<Vec3>& normals) {
  const int n = static_cast<int>(normals.size());
  auto valid = [&](int i) { return !normals[i].isZero(0.0); };
  Adjacency g;
  std::vector<int>& offset = g.offset;
  std::vector<int>& adj = g.adj;
  offset.assign(static_cast<size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) {
    if (!valid(i)) continue;
    for (int t = 0; t < stride; ++t) {
      const int j = nbr[static_cast<size_t>(i) * stride + t];
      if (j < 0 || j == i || !valid(j)) continue;
      ++offset[i + 1];
      ++offset[j + 1];
    }
  }
  for (int i = 0; i < n; ++i) offset[i + 1] += offset[i];
  adj.resize(static_cast<size_t>(offset[n]));
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (int i = 0; i < n; ++i) {
      if (!valid(i)) continue;
      for (int t = 0; t < stride; ++t) {
        const int j = nbr[static_cast<size_t>(i) * stride + t];
        if (j < 0 || j == i || !valid(j)) continue;
        adj[fill[i]++] = j;
        adj[fill[j]++] = i;
      }
    }
  }
  // Sort and deduplicate each list (mutual neighbours appear twice), then compact.
  std::vector<int> len(static_cast<size_t>(n), 0);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    auto b = adj.begin() + offset[i], e = adj.begin() + offset[i + 1];
    std::sort(b, e);
    len[i] = static_cast<int>(std::unique(b, e) - b);
  }
  {
    int w = 0;
    for (int i = 0; i < n; ++i) {
      const int start = offset[i];
      offset[i] = w;
      for (int t = 0; t < len[i]; ++t) adj[w++] = adj[start + t];
    }
    offset[n] = w;
    adj.resize(static_cast<size_t>(w));
  }
  return g;
}

// The members of the component of s (breadth-first, so in a deterministic order), labelled
// `label` in comp.
void component_of(const Adjacency& g, int s, int label, std::vector<int>& comp,
                  std::vector<int>& members) {
  members.clear();
  members.push_back(s);
  comp[s] = label;
  for (size_t h = 0; h < members.size(); ++h)
    for (int t = g.offset[members[h]]; t < g.offset[members[h] + 1]; ++t)
      if (comp[g.adj[t]] < 0) {
        comp[g.adj[t]] = label;
        members.push_back(g.adj[t]);
      }
}

// Scratch of the minimum spanning trees (one per component), reused across components.
struct PrimState {
  std::vector<unsigned char> in_tree;
  std::vector<double> best_w;
  std::vector<int> best_p;
  using Entry = std::tuple<double, int, int>;  // (cost, vertex, parent): ties by index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;

  explicit PrimState(int n)
      : in_tree(static_cast<size_t>(n), 0),
        best_w(static_cast<size_t>(n), std::numeric_limits<double>::infinity()),
        best_p(static_cast<size_t>(n), std::numeric_limits<int>::max()) {}
};

// Prim's tree from the seed over the cost 1 - |n_a . n_b|, each vertex oriented as its parent.
void propagate_from(const Adjacency& g, int seed, PrimState& st, std::vector<Vec3>& normals) {
  auto cost = [&](int a, int b) {
    return std::max(0.0, 1.0 - std::abs(normals[a].dot(normals[b])));
  };
  st.in_tree[seed] = 1;
  auto push_neighbors = [&](int v) {
    for (int t = g.offset[v]; t < g.offset[v + 1]; ++t) {
      const int u = g.adj[t];
      if (st.in_tree[u]) continue;
      const double w = cost(v, u);
      if (w < st.best_w[u] || (w == st.best_w[u] && v < st.best_p[u])) {
        st.best_w[u] = w;
        st.best_p[u] = v;
        st.heap.emplace(w, u, v);
      }
    }
  };
  push_neighbors(seed);
  while (!st.heap.empty()) {
    const auto [w, v, p] = st.heap.top();
    st.heap.pop();
    if (st.in_tree[v] || p != st.best_p[v] || w != st.best_w[v]) continue;  // stale
    st.in_tree[v] = 1;
    if (normals[v].dot(normals[p]) < 0.0) normals[v] = -normals[v];
    push_neighbors(v);
  }
}

// The global sign of an oriented component: the reference normals' vote, else the flux away
// from the centroid c, else the seed rule (seed_dot against the seed's distance sqrt(far)), else
// the mean normal's largest component positive. +1 keep, -1 flip.
int component_sign(const std::vector<Vec3>& pos, const std::vector<Vec3>* reference,
                   const std::vector<int>& members, const Vec3& c, double seed_dot, double far,
                   const std::vector<Vec3>& normals) {
  int flip = 0;  // +1 keep, -1 flip, 0 undecided
  if (reference) {
    long votes = 0;
    for (int v : members) {
      const double d = normals[v].dot((*reference)[v]);
      votes += d > 0.0 ? 1 : d < 0.0 ? -1 : 0;
    }
    flip = votes > 0 ? 1 : votes < 0 ? -1 : 0;
  }
  if (flip == 0) {
    double flux = 0.0, mag = 0.0;
    for (int v : members) {
      const double d = normals[v].dot(pos[v] - c);
      flux += d;
      mag += std::abs(d);
    }
    if (std::abs(flux) > kVoteTie * mag) flip = flux > 0.0 ? 1 : -1;
  }
  if (flip == 0 && std::abs(seed_dot) > kVoteTie * std::sqrt(far)) flip = 1;  // seed rule held
  if (flip == 0) {
    // Flat patch seen from nowhere: make the mean normal's largest component positive.
    Vec3 mean = Vec3::Zero();
    for (int v : members) mean += normals[v];
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(mean[a]) > std::abs(mean[axis])) axis = a;
    flip = mean[axis] < 0.0 ? -1 : 1;
  }
  return flip;
}

void orient_by_mst(const std::vector<Vec3>& pos, const std::vector<int>& nbr, int stride,
                   const std::vector<Vec3>* reference, std::vector<Vec3>& normals) {
  const int n = static_cast<int>(pos.size());
  auto valid = [&](int i) { return !normals[i].isZero(0.0); };
  const Adjacency g = symmetric_adjacency(nbr, stride, normals);
  std::vector<int> comp(static_cast<size_t>(n), -1);
  std::vector<int> members;
  PrimState st(n);
  int num_comp = 0;
  for (int s = 0; s < n; ++s) {
    if (!valid(s) || comp[s] >= 0) continue;
    component_of(g, s, num_comp++, comp, members);
    Vec3 c = Vec3::Zero();
    for (int v : members) c += pos[v];
    c /= static_cast<double>(members.size());
    int seed = members[0];
    double far = -1.0;
    for (int v : members) {
      const double d = (pos[v] - c).squaredNorm();
      if (d > far || (d == far && v < seed)) {
        far = d;
        seed = v;
      }
    }
    // Seed rule: the farthest point from the centroid lies on the convex hull, where the outward
    // normal points away from the centroid.
    const double seed_dot = normals[seed].dot(pos[seed] - c);
    if (seed_dot < 0.0) normals[seed] = -normals[seed];

    propagate_from(g, seed, st, normals);
    if (component_sign(pos, reference, members, c, seed_dot, far, normals) < 0)
      for (int v : members) normals[v] = -normals[v];
  }
}

// Spreads the low 21 bits of x to every third bit.
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// A deterministic Morton (Z-order) permutation of the points: neighbours in space end up close
// in memory, which makes the kNN queries and the spanning-tree walk cache friendly (about 2x
// faster on 1M shuffled points). Ties by index.
std::vector<int> morton_order(const std::vector<Vec3>& pos) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : pos)
    if (p.allFinite()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  const double extent = (hi - lo).maxCoeff();
  const double scale = extent > 0.0 ? 2097151.0 / extent : 0.0;
  std::vector<std::pair<std::uint64_t, int>> keys(pos.size());
  for (size_t i = 0; i < pos.size(); ++i) {
    std::uint64_t c = 0;
    if (pos[i].allFinite())
      for (int a = 0; a < 3; ++a) {
        // NaN where the extent overflows (coordinates near +-DBL_MAX: inf x 0): cell 0.
        const double t = (pos[i][a] - lo[a]) * scale;
        const double q = t > 0.0 ? std::min(t, 2097151.0) : 0.0;
        c |= spread_bits(static_cast<std::uint64_t>(q)) << a;
      }
    keys[i] = {c, static_cast<int>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<int> order(pos.size());
  for (size_t i = 0; i < pos.size(); ++i) order[i] = keys[i].second;
  return order;
}

std::vector<Vec3> pca_normals(const Surface& s, const MeshTopology* topology, int k) {
  if (k < 3) throw UsageError("pca_neighbors must be at least 3, got " + std::to_string(k));
  // Work in Morton order (positions, reference normals), map back at the end.
  const std::vector<int> order = morton_order(s.positions);
  const size_t n = order.size();
  std::vector<Vec3> pos(n);
  for (size_t j = 0; j < n; ++j) pos[j] = s.positions[order[j]];
  std::vector<Vec3> sorted_normals;
  std::vector<int> nbr;
  pca_unoriented(pos, k, sorted_normals, nbr);
  if (!s.is_mesh()) {
    if (s.has_normals()) {
      const std::vector<Vec3> input = input_normals(s);
      std::vector<Vec3> reference(n);
      for (size_t j = 0; j < n; ++j) reference[j] = input[order[j]];
      orient_by_mst(pos, nbr, k - 1, &reference, sorted_normals);
    } else {
      orient_by_mst(pos, nbr, k - 1, nullptr, sorted_normals);
    }
  }
  std::vector<Vec3> normals(n);
  for (size_t j = 0; j < n; ++j) normals[order[j]] = sorted_normals[j];
  if (s.is_mesh()) {
    // Meshes: the winding decides the sign of each vertex's PCA normal (the Max normal gives it);
    // a vertex with no usable face (unreferenced, only degenerate faces) gets the zero vector like
    // every mesh method.
    const std::vector<Vec3> winding = face_based_normals(s, topology, NormalMethod::max1999);
    for (size_t i = 0; i < n; ++i) {
      if (winding[i].isZero(0.0))
        normals[i] = Vec3::Zero();
      else if (normals[i].dot(winding[i]) < 0.0)
        normals[i] = -normals[i];
    }
  }
  return normals;
}

}  // namespace

NormalMethod parse_normal_method(std::string_view name) {
  if (name == "auto") return NormalMethod::automatic;
  if (name == "input") return NormalMethod::input;
  if (name == "max") return NormalMethod::max1999;
  if (name == "area") return NormalMethod::area;
  if (name == "angle") return NormalMethod::angle;
  if (name == "pca") return NormalMethod::pca;
  throw UsageError("unknown normal method '" + std::string(name) +
                   "' (expected auto, input, max, area, angle or pca)");
}

std::string_view name_of(NormalMethod m) {
  switch (m) {
    case NormalMethod::automatic: return "auto";
    case NormalMethod::input: return "input";
    case NormalMethod::max1999: return "max";
    case NormalMethod::area: return "area";
    case NormalMethod::angle: return "angle";
    case NormalMethod::pca: return "pca";
  }
  return "unknown";
}

std::vector<Vec3> face_normals(const Surface& mesh) {
  std::vector<Vec3> out(mesh.faces.size(), Vec3::Zero());
  for (size_t f = 0; f < out.size(); ++f) {
    Vec3 c;
    if (face_cross(mesh, mesh.faces[f], c)) out[f] = c.normalized();
  }
  return out;
}

std::vector<Vec3> vertex_normals(const Surface& surface, const MeshTopology* topology,
                                 const NormalOptions& options) {
  if (topology && topology->num_vertices() != surface.num_vertices())
    throw UsageError("vertex_normals: topology of " + std::to_string(topology->num_vertices()) +
                     " vertices for a surface of " + std::to_string(surface.num_vertices()));
  if (!topology && surface.is_mesh()) detail::check_face_indices(surface);  // caller-built mesh
  NormalMethod method = options.method;
  if (method == NormalMethod::automatic)
    method = surface.has_normals() ? NormalMethod::input
             : surface.is_mesh()   ? NormalMethod::max1999
                                   : NormalMethod::pca;
  switch (method) {
    case NormalMethod::input: return input_normals(surface);
    case NormalMethod::max1999:
    case NormalMethod::area:
    case NormalMethod::angle:
      if (!surface.is_mesh())
        throw UsageError("normal method '" + std::string(name_of(method)) +
                         "' needs a mesh; use pca for point clouds");
      return face_based_normals(surface, topology, method);
    case NormalMethod::pca: return pca_normals(surface, topology, options.pca_neighbors);
    case NormalMethod::automatic: break;
  }
  throw UsageError("vertex_normals: unhandled method");
}

namespace detail {

CloudOrientationResult orient_cloud_normals(Surface& cloud, bool fix) {
  CloudOrientationResult result;
  const int n = cloud.num_vertices();
  if (cloud.is_mesh() || !cloud.has_normals() || static_cast<int>(cloud.normals.size()) != n ||
      n < 2)
    return result;
  constexpr int kNeighbors = 8;
  constexpr double kParallel = 0.5;  // |n_i . n_j|: within 60 degrees of (anti)parallel
  constexpr double kTangent = 0.25;  // |d . n| / |d|: within ~14 degrees of the tangent plane
  // In Morton order, as the PCA normals: neighbours in space close in memory (the kNN queries
  // are most of the cost).
  const std::vector<int> order = morton_order(cloud.positions);
  std::vector<Vec3> pos(static_cast<size_t>(n)), unit(static_cast<size_t>(n), Vec3::Zero());
  for (int j = 0; j < n; ++j) {
    const int i = order[j];
    pos[j] = cloud.positions[i];
    const double len = cloud.normals[i].norm();
    if (std::isfinite(len) && len > 0.0 && pos[j].allFinite()) unit[j] = cloud.normals[i] / len;
  }
  // The trusted edges, as the neighbour table symmetric_adjacency reads (-1: not an edge).
  std::vector<int> nbr(static_cast<size_t>(n) * kNeighbors, -1);
  const PointIndex index(pos);
#pragma omp parallel
  {
    std::vector<Neighbor> nb;
#pragma omp for schedule(dynamic, 256)
    for (int i = 0; i < n; ++i) {
      if (unit[i].isZero(0.0)) continue;
      index.knn_of(i, kNeighbors, nb);
      int* row = nbr.data() + static_cast<size_t>(i) * kNeighbors;
      for (size_t t = 0; t < nb.size(); ++t) {
        const int j = nb[t].index;
        if (unit[j].isZero(0.0) || std::abs(unit[i].dot(unit[j])) < kParallel) continue;
        const Vec3 d = pos[j] - pos[i];
        const double len = d.norm();
        if (!(len > 0.0) || !std::isfinite(len) || !(std::abs(d.dot(unit[i])) <= kTangent * len) ||
            !(std::abs(d.dot(unit[j])) <= kTangent * len))
          continue;
        row[t] = j;
      }
    }
  }
  const Adjacency g = symmetric_adjacency(nbr, kNeighbors, unit);
  // Point by point in (Morton) order, a normal that more of its trusted neighbours oppose than
  // agree with is reversed at once. Each reversal turns more trusted edges into agreeing ones
  // than it turns into opposing ones, so the sweeps end (the bound is a safeguard).
  std::vector<unsigned char> reversed(static_cast<size_t>(n), 0);
  constexpr int kMaxSweeps = 64;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int agree = 0, oppose = 0;
      for (int t = g.offset[i]; t < g.offset[i + 1]; ++t)
        (unit[i].dot(unit[g.adj[t]]) < 0.0 ? oppose : agree) += 1;
      if (oppose <= agree) continue;
      unit[i] = -unit[i];
      reversed[i] ^= 1;
      changed = true;
    }
    if (!changed) break;
  }
  for (int j = 0; j < n; ++j) {
    if (!reversed[j]) continue;
    ++result.disagreeing;
    if (fix) {
      cloud.normals[order[j]] = -cloud.normals[order[j]];
      ++result.flipped;
    }
  }
  return result;
}

}  // namespace detail

}  // namespace curv
