#include "curv/estimators/robust.h"
#include "curv/core/huge_page_hint.h"
#include "curv/core/progress.h"
#include "curv/core/workspace_pool.h"
#include "curv/estimators/robust_kernels.h"
#include "curv/estimators/robust_region.h"
#include "curv/estimators/robust_solve.h"
#include "curv/estimators/robust_wide.h"

#include "curv/core/areas.h"
#include "curv/core/error.h"
#include "curv/core/tensor_frames.h"
#include "curv/neighborhoods/neighborhoods.h"
#include "curv/normals/normals.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

namespace curv {

// ---------------------------------------------------------------------------------------------
// Names

RobustSampling parse_robust_sampling(std::string_view name) {
  if (name == "all-pairs") return RobustSampling::all_pairs;
  if (name == "edges") return RobustSampling::edges;
  throw UsageError("unknown robust sampling '" + std::string(name) + "' (known: all-pairs, edges)");
}

ResidualScaling parse_residual_scaling(std::string_view name) {
  if (name == "none") return ResidualScaling::none;
  if (name == "length") return ResidualScaling::length;
  throw UsageError("unknown residual scaling '" + std::string(name) + "' (known: none, length)");
}

std::string_view name_of(RobustSampling s) {
  return s == RobustSampling::edges ? "edges" : "all-pairs";
}

std::string_view name_of(ResidualScaling s) {
  return s == ResidualScaling::length ? "length" : "none";
}

RobustNormalWeight parse_robust_normal_weight(std::string_view name) {
  if (name == "sample") return RobustNormalWeight::sample;
  if (name == "point") return RobustNormalWeight::point;
  if (name == "point-robust") return RobustNormalWeight::point_robust;
  throw UsageError("unknown robust normal weight '" + std::string(name) +
                   "' (known: sample, point, point-robust)");
}

RobustNormalModel parse_robust_normal_model(std::string_view name) {
  if (name == "linear") return RobustNormalModel::linear;
  if (name == "corrected") return RobustNormalModel::corrected;
  throw UsageError("unknown robust normal model '" + std::string(name) +
                   "' (known: linear, corrected)");
}

std::string_view name_of(RobustNormalWeight w) {
  switch (w) {
    case RobustNormalWeight::sample: return "sample";
    case RobustNormalWeight::point: return "point";
    case RobustNormalWeight::point_robust: return "point-robust";
  }
  return "sample";
}

std::string_view name_of(RobustNormalModel m) {
  return m == RobustNormalModel::corrected ? "corrected" : "linear";
}

namespace {

constexpr int kNearest = 6;  // the paper's 6 nearest neighbours
// Points an operating region keeps at most: the nearest (see gather). The defaults' regions hold
// ~30 points, so ordinary inputs never reach it; a point far from the rest of a cloud (a scan's
// outlier) has a large 6-NN spacing and its radius can take in most of the cloud, whose all pairs
// would need memory quadratic in it (the 362K-point registered bunny scans: > 22 GB).
constexpr std::size_t kMaxRegionPoints = 512;
// Incident faces above which a vertex's distinct face normals are kept for the pruning (Context).
constexpr std::size_t kHubFaces = 64;
constexpr double kRegionGrowth = 1.25;     // radius factor of one step of the region's growth
constexpr double kMad = 1.4826;            // median absolute residual -> Gaussian sigma
constexpr double kRidge = 1e-12;           // x trace, added to the normal equations' diagonal
constexpr double kSingular = 1e-10;        // reciprocal condition below which a fit is singular
constexpr double kSigmaRelFloor = 1e-12;   // sigma never below this x the largest |dn| ...
constexpr double kSigmaAbsFloor = 1e-150;  // ... nor this (keeps sigma^2 a normal double)
// The second-order normal correction is shrunk as max(0, 1 - (z sd / |gap|)^2): it is applied in
// full only where the gap exceeds z of its estimated standard deviations. The estimate assumes
// independent normal errors; Max (1999) normals of neighbouring vertices share their noise (one
// displaced vertex tilts all its neighbours' normals), so the true deviation is several times
// larger: z = 4 was measured to leave noisy results unchanged and to remove the clean bias.
constexpr double kCorrectionSignificance = 4.0;

// Everything that does not depend on the vertex (nor on the normals), built once per call and
// shared by every pass.
struct Context {
  const Surface& surface;
  const MeshTopology* topology = nullptr;  // null for clouds
  RobustOptions options;
  int threads = 0;                             // RunOptions::threads
  std::vector<std::array<double, 3>> corners;  // meshes: mixed area per face corner
  std::vector<Vec3> face_normals;              // meshes: unit face normals (0 if degenerate)
  // Meshes: for the vertices of more than kHubFaces faces, the distinct normals of those faces
  // (hub_of[v] indexes hub_normals, -1 elsewhere). The pruning asks whether any incident face
  // opposes the centre's normal, for every region the vertex is in; a fan-triangulated polygon's
  // hub is in every region (the one-ring of each corner), and its 200,000 coplanar faces made that
  // question quadratic. The distinct normals give the same answer.
  std::vector<int> hub_of;
  std::vector<std::vector<Vec3>> hub_normals;
  std::optional<PointIndex> index;             // clouds: radius queries
  std::optional<detail::EdgeLengths> lengths;  // meshes: for the bounded Dijkstra
  // Per point: mean distance to its 6 nearest other points (the scale of the operating region),
  // and for clouds those neighbours (-1 padded). Computed once instead of once per pass.
  std::vector<double> spacing;
  std::vector<std::array<int, kNearest>> nearest;

  Context(const Surface& s, const MeshTopology* t, const RobustOptions& o, int nthreads)
      : surface(s), topology(s.is_mesh() ? t : nullptr), options(o), threads(nthreads) {
    if (s.is_mesh()) {
      corners = corner_areas(s);
      face_normals = curv::face_normals(s);
      lengths.emplace(s, *t, threads);
      for (int v = 0; v < s.num_vertices(); ++v) {
        const auto faces = t->vertex_faces(v);
        if (faces.size() <= kHubFaces) continue;
        std::vector<Vec3> distinct;
        distinct.reserve(faces.size());
        for (int f : faces) distinct.push_back(face_normals[f]);
        const auto less = [](const Vec3& a, const Vec3& b) {
          return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
        };
        std::sort(distinct.begin(), distinct.end(), less);
        distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
        if (hub_of.empty()) hub_of.assign(static_cast<size_t>(s.num_vertices()), -1);
        hub_of[v] = static_cast<int>(hub_normals.size());
        hub_normals.push_back(std::move(distinct));
      }
    }
    const int n = s.num_vertices();
    const bool cloud = !s.is_mesh();
    detail::assign_huge(spacing, static_cast<size_t>(n), 0.0);
    if (cloud) nearest.assign(static_cast<size_t>(n), {-1, -1, -1, -1, -1, -1});
    {
      PointIndex kd(s.positions);
      parallel_for(n, threads, 1024, [&](int begin, int end) {
        std::vector<Neighbor> nb;
        for (int c = begin; c < end; ++c) {
          if (!s.positions[c].allFinite()) continue;  // never estimated (degenerate)
          kd.knn_of(c, kNearest, nb);
          double mean = 0.0;
          for (const auto& q : nb) mean += q.distance;
          if (!nb.empty()) mean /= static_cast<double>(nb.size());
          spacing[c] = mean;
          if (cloud)
            for (size_t k = 0; k < nb.size(); ++k) nearest[c][k] = nb[k].index;
        }
      });
      if (cloud) index.emplace(std::move(kd));
    }
  }
  bool mesh() const { return topology != nullptr; }
};

// Grows a buffer to at least n entries (never shrinks: the capacity is reused).
template <class T>
void grow(std::vector<T>& v, int n) {
  if (v.size() < static_cast<size_t>(n)) v.resize(static_cast<size_t>(n));
}

// Per-thread buffers: per region point, then per sample in structure-of-arrays form. Reused from
// vertex to vertex, so a warm workspace allocates nothing. The sample arrays hold at least
// samples() entries; only the first samples() are meaningful.
struct Workspace {
  std::optional<detail::RegionBall> ball;
  std::vector<Neighbor> region;
  bool region_cut = false;    // the region was cut at kMaxRegionPoints
  std::vector<int> local_of;  // vertex -> local point index, -1 elsewhere (reset after use)

  // Points kept after pruning; point 0 is the centre.
  std::vector<int> pid;
  std::vector<double> pdist, pu, pv, nu, nv, nw, ring_weight;
  std::vector<unsigned char> pring;  // one-ring neighbour (clouds: among the 6 nearest)
  std::vector<int> pc_sample;        // index of sample (c, p), or -1
  std::vector<int> pruned;

  // Samples (a, b), a < b local indices.
  int ns = 0;
  int centre_samples = 0;  // samples (0, b): the first ones
  std::vector<int> sa, sb;
  std::vector<double> dpu, dpv, dnu, dnv, dnw, prior, prior2, lscale, init_w, len2, d2;
  std::vector<unsigned char> ring;
  std::vector<std::uint64_t> cutmask;  // all bits set for samples subject to the leverage cutoff
  std::vector<int> row;                // edge sampling: the partners b > a of one point a
  std::vector<double> r, r_new, w, tmp, wsum, wcount;
  std::vector<double> basis;  // normal re-estimation: 6 quadratic basis values per point
  bool irls_ran = false;
  // Selection hints carried from vertex to vertex (speed only; results never depend on them).
  double hint_median = 0.0, hint_width = 0.25, irls_width = 0.125;
  std::vector<Tensor2> local_tensor;  // derivative pass: point tensors in c's frame
  std::vector<unsigned char> local_valid;
  double dn_max = 0.0;
  bool finite = false;              // every dp and dn component of the samples is finite
  double rho = 0.0, spacing = 0.0;  // operating radius, mean 6-NN distance
  // Of the pass under way (set by whoever acquires the workspace).
  double region_scale = 0.0;
  RobustSampling sampling = RobustSampling::all_pairs;  // set by gather for each region
  bool widen_by_edges = false;  // a region wider than region_scale samples edges only
  const std::vector<float>* radius_in = nullptr;  // refinement: radii the previous pass chose

  explicit Workspace(const Context& ctx) : region_scale(ctx.options.region_scale) {
    const int n = ctx.surface.num_vertices();
    if (ctx.mesh()) ball.emplace(n);
    local_of.assign(static_cast<size_t>(n), -1);
  }
  void clear() {
    pid.clear();
    pdist.clear();
    pu.clear();
    pv.clear();
    nu.clear();
    nv.clear();
    nw.clear();
    ring_weight.clear();
    pring.clear();
    pc_sample.clear();
    pruned.clear();
    ns = 0;
    centre_samples = 0;
    irls_ran = false;
    dn_max = 0.0;
    finite = false;
  }
  void reserve_samples(int n) {
    grow(sa, n);
    grow(sb, n);
    for (auto* v : {&dpu, &dpv, &dnu, &dnv, &dnw, &prior, &prior2, &lscale, &init_w, &len2, &d2})
      grow(*v, n);
    grow(ring, n);
    grow(cutmask, n);
  }
  int points() const { return static_cast<int>(pid.size()); }
  int samples() const { return ns; }
  detail::SampleView view(bool scaled) const {
    detail::SampleView s;
    s.n = ns;
    s.dpu = dpu.data();
    s.dpv = dpv.data();
    s.dnu = dnu.data();
    s.dnv = dnv.data();
    s.dnw = dnw.data();
    s.prior = prior.data();
    s.prior2 = prior2.data();
    s.lscale = scaled ? lscale.data() : nullptr;
    s.cutmask = cutmask.data();
    s.finite = finite;
    return s;
  }
};

using WorkspacePool = detail::WorkspacePool<Workspace>;

WorkspacePool::Make workspace_maker(const Context& ctx) {
  return [&ctx] { return std::make_unique<Workspace>(ctx); };
}

// Outcome of gathering the region and the samples of one vertex.
enum class Gather { ok, unreferenced, degenerate, too_few };

// The operating region of c within radius rho (centre first), with the one-ring (clouds: the 6
// nearest) added where it lies beyond rho; marks its points -2 in ws.local_of.
void collect_region(const Context& ctx, Workspace& ws, int c, double rho) {
  const auto& pos = ctx.surface.positions;
  if (ctx.mesh())
    ws.ball->gather(*ctx.topology, *ctx.lengths, c, rho, ws.region);
  else
    ctx.index->radius(pos[c], rho, ws.region);
  // Both come centre first, then by increasing distance (ties by index): keep the nearest.
  ws.region_cut = ws.region.size() > kMaxRegionPoints;
  if (ws.region_cut) ws.region.resize(kMaxRegionPoints);

  // Mark the region, then add the one-ring (clouds: the 6 nearest) where it lies beyond rho.
  // local_of holds -2 for "in region, not yet placed".
  for (const auto& q : ws.region) ws.local_of[q.index] = -2;
  auto add_missing = [&](int q) {
    if (q == c || ws.local_of[q] != -1) return;
    ws.local_of[q] = -2;
    ws.region.push_back({q, (pos[q] - pos[c]).norm()});
  };
  if (ctx.mesh()) {
    const auto ring = ctx.topology->vertex_neighbors(c);
    std::size_t missing = 0;
    for (int q : ring) missing += q != c && ws.local_of[q] == -1;
    if (ws.region.size() + missing <= kMaxRegionPoints) {
      for (int q : ring) add_missing(q);
    } else {
      // A hub (a fan-triangulated polygon's first corner: one neighbour per polygon vertex): the
      // nearest of its one-ring up to kMaxRegionPoints, or its all-pairs samples would be
      // quadratic in its valence (200,000: > 20 GB).
      std::vector<Neighbor> far;
      for (int q : ring)
        if (q != c && ws.local_of[q] == -1) far.push_back({q, (pos[q] - pos[c]).norm()});
      std::sort(far.begin(), far.end(), [](const Neighbor& a, const Neighbor& b) {
        return a.distance < b.distance || (a.distance == b.distance && a.index < b.index);
      });
      for (const Neighbor& q : far) {
        if (ws.region.size() >= kMaxRegionPoints) break;
        add_missing(q.index);
      }
      ws.region_cut = true;
    }
  } else {
    for (int q : ctx.nearest[c])
      if (q >= 0) add_missing(q);
  }
  // Clouds: a radius query may not return c first (coincident points); put the centre first.
  if (ws.region.empty() || ws.region.front().index != c) {
    auto it = std::find_if(ws.region.begin(), ws.region.end(),
                           [&](const Neighbor& q) { return q.index == c; });
    if (it == ws.region.end()) {
      ws.region.insert(ws.region.begin(), Neighbor{c, 0.0});
      ws.local_of[c] = -2;
    } else {
      const Neighbor centre{c, 0.0};
      ws.region.erase(it);
      ws.region.insert(ws.region.begin(), centre);
    }
  }
}

// Drops the region points whose normal (or, on meshes, an incident face normal) opposes n_c and
// places the others (centre first) in c's frame.
void prune_and_place(const Context& ctx, Workspace& ws, int c, const std::vector<Vec3>& normals,
                     const Vec3& nc, const Vec3& u, const Vec3& v) {
  const auto& pos = ctx.surface.positions;
  const auto& fn = ctx.face_normals;
  for (const auto& q : ws.region) {
    const int p = q.index;
    bool keep = true;
    const Vec3& np = normals[p];
    if (p != c) {
      if (!(np.squaredNorm() > 0.0) || !np.allFinite() || !pos[p].allFinite() || np.dot(nc) < 0.0)
        keep = false;
      if (keep && ctx.mesh()) {
        if (!ctx.hub_of.empty() && ctx.hub_of[p] >= 0) {
          for (const Vec3& n : ctx.hub_normals[ctx.hub_of[p]])
            if (n.dot(nc) < 0.0) {
              keep = false;
              break;
            }
        } else {
          for (int f : ctx.topology->vertex_faces(p))
            if (fn[f].dot(nc) < 0.0) {
              keep = false;
              break;
            }
        }
      }
    }
    if (!keep) {
      ws.pruned.push_back(p);
      ws.local_of[p] = -1;
      continue;
    }
    ws.local_of[p] = ws.points();
    const Vec3 dp = pos[p] - pos[c];
    ws.pid.push_back(p);
    ws.pdist.push_back(p == c ? 0.0 : q.distance);
    ws.pu.push_back(dp.dot(u));
    ws.pv.push_back(dp.dot(v));
    ws.nu.push_back(p == c ? 0.0 : np.dot(u));
    ws.nv.push_back(p == c ? 0.0 : np.dot(v));
    ws.nw.push_back(np.dot(nc));
    ws.pring.push_back(0);
    ws.ring_weight.push_back(0.0);
    ws.pc_sample.push_back(-1);
  }
}

// Steps 1-2 of robust.h: the operating radius from the 6 nearest other points (refinement: as
// the previous pass chose), the region collected, pruned and placed in c's frame, grown (x
// kRegionGrowth a step, up to max_region_growth x) while fewer than min_region_points points
// survive the pruning. False where no radius can be chosen.
bool grow_region(const Context& ctx, Workspace& ws, int c, const std::vector<Vec3>& normals,
                 const Vec3& nc, const Vec3& u, const Vec3& v) {
  const double mean = ctx.spacing[c];
  double rho0 = ws.region_scale * mean;
  if (ws.radius_in && (*ws.radius_in)[c] > 0.0f)  // refinement: as the previous pass chose
    rho0 = std::max(ctx.options.region_scale * mean,
                    std::min(rho0, static_cast<double>((*ws.radius_in)[c])));
  // Refinement with refine_edges: all pairs within region_scale spacings, the edges beyond.
  ws.sampling = ws.widen_by_edges && rho0 > ctx.options.region_scale * mean ? RobustSampling::edges
                                                                            : ctx.options.sampling;
  ws.spacing = mean;
  if (!(rho0 > 0.0) || !std::isfinite(rho0)) return false;
  const double rho_max = rho0 * ctx.options.max_region_growth;
  for (double rho = rho0;; rho = std::min(rho * kRegionGrowth, rho_max)) {
    ws.rho = rho;
    collect_region(ctx, ws, c, rho);
    prune_and_place(ctx, ws, c, normals, nc, u, v);
    if (ws.points() >= ctx.options.min_region_points || !(rho < rho_max)) break;
    for (const auto& q : ws.region) ws.local_of[q.index] = -1;
    ws.clear();
  }
  return true;
}

// Step 4's one-ring of c among the placed points (clouds: its 6 nearest): the flags and the
// initial guess's weights (meshes: the mean of c's mixed Voronoi areas in the edge's triangles).
void mark_one_ring(const Context& ctx, Workspace& ws, int c) {
  const Surface& s = ctx.surface;
  if (ctx.mesh()) {
    const auto nb = ctx.topology->vertex_neighbors(c);
    const auto ed = ctx.topology->vertex_edges(c);
    for (size_t k = 0; k < nb.size(); ++k) {
      const int l = ws.local_of[nb[k]];
      if (l <= 0) continue;
      const Edge& e = ctx.topology->edges()[ed[k]];
      double area = 0.0;
      int nfaces = 0;
      for (int f : {e.f0, e.f1}) {
        if (f < 0) continue;
        const Face& face = s.faces[f];
        const int corner = face[0] == c ? 0 : face[1] == c ? 1 : 2;
        area += ctx.corners[f][corner];
        ++nfaces;
      }
      ws.pring[l] = 1;
      ws.ring_weight[l] = nfaces > 0 ? area / nfaces : 0.0;
    }
  } else {
    for (int q : ctx.nearest[c]) {
      if (q < 0) continue;
      const int l = ws.local_of[q];
      if (l <= 0) continue;
      ws.pring[l] = 1;
      ws.ring_weight[l] = 1.0;
    }
  }
}

// Step 3's samples, written row by row: the candidate pairs (a, b > a) of one point a are written
// element-wise, then compacted where a pair gives no sample (|dp| = 0 in the tangent plane, or
// both points at distance 0; rare).
struct SampleWriter {
  Workspace& ws;
  const bool scale;     // residual_scaling == length
  const double offset;  // the prior's constant term, 2 (prior_offset x spacing)^2
  const double *pu, *pv, *pn_u, *pn_v, *pn_w, *pd;  // the placed points
  int k = 0;                                        // samples written
  // Samples whose |dp|^2 is not a finite double (NaN ones are dropped). The dn components are
  // differences of unit normals' coordinates, finite and bounded by 2, so with huge = 0 every dp
  // and dn component is finite (SampleView::finite).
  int huge = 0;
  static constexpr double kFinite = std::numeric_limits<double>::max();

  // Writes the candidate pairs (a, b) for the `count` points listed in bs (or a+1.. when null).
  void row(int a, const int* bs, int count) {
    const double pua = pu[a], pva = pv[a], nua = pn_u[a], nva = pn_v[a], nwa = pn_w[a];
    const double da2 = pd[a] * pd[a];
    double* __restrict du = ws.dpu.data() + k;
    double* __restrict dv = ws.dpv.data() + k;
    double* __restrict ndu = ws.dnu.data() + k;
    double* __restrict ndv = ws.dnv.data() + k;
    double* __restrict ndw = ws.dnw.data() + k;
    double* __restrict l2 = ws.len2.data() + k;
    double* __restrict dd = ws.d2.data() + k;
    int* __restrict sb = ws.sb.data() + k;
    int bad = 0;
    if (!bs) {  // all pairs: b = a + 1 + j, contiguous
      const double *qu = pu + a + 1, *qv = pv + a + 1, *qnu = pn_u + a + 1, *qnv = pn_v + a + 1,
                   *qnw = pn_w + a + 1, *qd = pd + a + 1;
      for (int j = 0; j < count; ++j) {
        sb[j] = a + 1 + j;
        const double x = qu[j] - pua, y = qv[j] - pva;
        du[j] = x;
        dv[j] = y;
        l2[j] = x * x + y * y;
        dd[j] = da2 + qd[j] * qd[j];
        ndu[j] = qnu[j] - nua;
        ndv[j] = qnv[j] - nva;
        ndw[j] = qnw[j] - nwa;
        bad += !(l2[j] > 0.0) | !(dd[j] > 0.0);
        huge += !(l2[j] <= kFinite);
      }
    } else {
      for (int j = 0; j < count; ++j) {
        const int b = bs[j];
        sb[j] = b;
        const double x = pu[b] - pua, y = pv[b] - pva;
        du[j] = x;
        dv[j] = y;
        l2[j] = x * x + y * y;
        dd[j] = da2 + pd[b] * pd[b];
        ndu[j] = pn_u[b] - nua;
        ndv[j] = pn_v[b] - nva;
        ndw[j] = pn_w[b] - nwa;
        bad += !(l2[j] > 0.0) | !(dd[j] > 0.0);
        huge += !(l2[j] <= kFinite);
      }
    }
    int kept = count;
    if (bad) {  // drop the pairs without a sample, keeping the order
      kept = 0;
      for (int j = 0; j < count; ++j) {
        const bool ok = l2[j] > 0.0 && dd[j] > 0.0;
        if (ok && kept != j) {
          sb[kept] = sb[j];
          du[kept] = du[j];
          dv[kept] = dv[j];
          l2[kept] = l2[j];
          dd[kept] = dd[j];
          ndu[kept] = ndu[j];
          ndv[kept] = ndv[j];
          ndw[kept] = ndw[j];
        }
        kept += ok;
      }
    }
    double* __restrict pr = ws.prior.data() + k;
    double* __restrict pr2 = ws.prior2.data() + k;
    double* __restrict ls = ws.lscale.data() + k;
    double* __restrict iw = ws.init_w.data() + k;
    int* __restrict sa = ws.sa.data() + k;
    unsigned char* __restrict rg = ws.ring.data() + k;
    std::uint64_t* __restrict cm = ws.cutmask.data() + k;
    for (int j = 0; j < kept; ++j) {
      sa[j] = a;
      pr[j] = 2.0 / (dd[j] + offset);
      pr2[j] = pr[j] * 2.0;
      rg[j] = 0;
      cm[j] = ~std::uint64_t{0};
      iw[j] = 0.0;
    }
    if (scale)
      for (int j = 0; j < kept; ++j) ls[j] = 1.0 / l2[j];
    else
      for (int j = 0; j < kept; ++j) ls[j] = 1.0;
    if (a == 0) ws.centre_samples = kept;
    if (a == 0)
      for (int j = 0; j < kept; ++j) {
        const int b = sb[j];
        ws.pc_sample[b] = k + j;
        if (ws.pring[b]) {
          rg[j] = 1;
          cm[j] = 0;
          iw[j] = ws.ring_weight[b];
        }
      }
    k += kept;
  }
};

// Step 3: every pair of region points (all_pairs, and clouds) or the mesh edges with both ends
// in the region.
void add_samples(const Context& ctx, Workspace& ws) {
  SampleWriter w{ws,
                 ctx.options.residual_scaling == ResidualScaling::length,
                 2.0 * std::pow(ctx.options.prior_offset * ws.spacing, 2),
                 ws.pu.data(),
                 ws.pv.data(),
                 ws.nu.data(),
                 ws.nv.data(),
                 ws.nw.data(),
                 ws.pdist.data()};
  const int m = ws.points();
  if (ws.sampling == RobustSampling::all_pairs || !ctx.mesh()) {
    ws.reserve_samples(m * (m - 1) / 2);
    for (int a = 0; a + 1 < m; ++a) w.row(a, nullptr, m - 1 - a);
  } else {
    int cap = 0;
    for (int a = 0; a < m; ++a)
      cap += std::min(static_cast<int>(ctx.topology->vertex_neighbors(ws.pid[a]).size()), m - 1);
    ws.reserve_samples(cap);
    std::vector<int>& bs = ws.row;
    for (int a = 0; a < m; ++a) {
      bs.clear();
      const auto nb = ctx.topology->vertex_neighbors(ws.pid[a]);
      if (nb.size() <= static_cast<size_t>(m)) {
        for (int q : nb) {
          const int b = ws.local_of[q];
          if (b > a) bs.push_back(b);
        }
      } else {
        // A hub (more neighbours than the region has points): the region's points looked up in
        // its sorted neighbour list, then put in that list's order, the samples as above.
        for (int b = a + 1; b < m; ++b)
          if (std::binary_search(nb.begin(), nb.end(), ws.pid[b])) bs.push_back(b);
        std::sort(bs.begin(), bs.end(), [&](int x, int y) { return ws.pid[x] < ws.pid[y]; });
      }
      w.row(a, bs.data(), static_cast<int>(bs.size()));
    }
  }
  ws.ns = w.k;
  double mx = 0.0;
  for (int i = 0; i < w.k; ++i) mx = std::max(mx, ws.dnu[i] * ws.dnu[i] + ws.dnv[i] * ws.dnv[i]);
  ws.dn_max = std::sqrt(mx);
  ws.finite = w.huge == 0;
}

// Fills ws with the pruned region of c and its samples, in the frame (u, v) of n_c (steps 1-4 of
// robust.h).
Gather gather(const Context& ctx, Workspace& ws, int c, const std::vector<Vec3>& normals,
              const Vec3& nc, const Vec3& u, const Vec3& v) {
  ws.clear();
  const auto& pos = ctx.surface.positions;
  if (ctx.mesh() && !ctx.topology->is_referenced(c)) return Gather::unreferenced;
  if (!(nc.squaredNorm() > 0.0) || !nc.allFinite() || !pos[c].allFinite())
    return Gather::degenerate;
  if (!grow_region(ctx, ws, c, normals, nc, u, v)) return Gather::too_few;
  mark_one_ring(ctx, ws, c);
  add_samples(ctx, ws);
  for (const auto& q : ws.region) ws.local_of[q.index] = -1;
  if (ws.points() < 3 || ws.samples() < 3) return Gather::too_few;
  return Gather::ok;
}

// Weighted least squares for the symmetric tensor (e, f, g) from its normal equations. False when
// they are singular.
bool solve_tensor(const detail::NormalEquations& q, Tensor2& out) {
  const double trace = q.a00 + q.a11 + q.a22;
  if (!(trace > 0.0) || !std::isfinite(trace)) return false;
  const double ridge = kRidge * trace;
  const double a0 = q.a00 + ridge, b = q.a01, a1 = q.a11 + ridge, a2 = q.a22 + ridge;
  // A is tridiagonal, [a0 b 0; b a1 b; 0 b a2]: its LDL^T without pivoting, where its pivots
  // show it well conditioned (the bound of detail::rcond_above, which then holds for any
  // factorisation of A); elsewhere Eigen's pivoted LDLT and condition estimate decide.
  {
    const double d0 = a0, l1 = b / d0, d1 = a1 - l1 * b, l2 = b / d1, d2 = a2 - l2 * b;
    const double det = d0 * d1 * d2, atr = a0 + a1 + a2, tn = atr * atr * atr;
    if (d0 > 0.0 && d1 > 0.0 && d2 > 0.0 && std::isfinite(det) && std::isfinite(tn) &&
        det > 1e4 * kSingular * 3.0 * tn) {
      const double y0 = q.b0, y1 = q.b1 - l1 * y0, y2 = q.b2 - l2 * y1;  // L y = b
      const double x2 = y2 / d2, x1 = y1 / d1 - l2 * x2, x0 = y0 / d0 - l1 * x1;
      if (!std::isfinite(x0) || !std::isfinite(x1) || !std::isfinite(x2)) return false;
      out = {x0, x1, x2};
      return true;
    }
  }
  Eigen::Matrix3d A;
  A << a0, b, 0.0, b, a1, b, 0.0, b, a2;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success || !detail::rcond_above(ldlt, A.trace(), kSingular))
    return false;
  const Eigen::Vector3d x = ldlt.solve(Eigen::Vector3d(q.b0, q.b1, q.b2));
  if (!x.allFinite()) return false;
  out = {x(0), x(1), x(2)};
  return true;
}

struct Fit {
  VertexStatus status = VertexStatus::ok;
  Tensor2 S;
  double sigma = 0.0, sigma0 = 0.0;
  int iterations = 0;
  std::array<double, 2> se{0.0, 0.0};  // standard errors of (k1, k2)
  int points = 0;                      // points in at least one sample of non-zero final weight
};

std::pair<double, double> principal(const Tensor2& S) {
  const double m = 0.5 * (S.e + S.g), d = std::hypot(0.5 * (S.e - S.g), S.f);
  return {m + d, m - d};
}

// The IRLS of one vertex on the gathered samples. Leaves the final residuals in ws.r and the final
// full weights in ws.w.
//
// The order of the work: the weights, the cost and the normal equations of one (residuals, scale)
// are made in one pass (detail::weigh); the final weights are those of the last such pass,
// which is always at the residuals and scale the IRLS ends with.
Fit irls(const RobustOptions& o, Workspace& ws, IrlsTrace* trace) {
  Fit fit;
  const int n = ws.samples();
  const bool scaled = o.residual_scaling == ResidualScaling::length;
  const detail::SampleView sv = ws.view(scaled);
  grow(ws.r, n);
  grow(ws.r_new, n);
  grow(ws.w, n);
  ws.irls_ran = true;
  // Initial guess: the one-ring samples with their area weights; else all samples with priors.
  // Only samples (c, q) can have an initial weight, and they come first (the rows of a = 0):
  // the zero weights of the others would be skipped anyway.
  detail::SampleView first = sv;
  first.n = ws.centre_samples;
  if (!solve_tensor(detail::accumulate(first, ws.init_w.data(), false), fit.S)) {
    if (!solve_tensor(detail::accumulate(sv, ws.prior.data(), true), fit.S)) {
      fit.status = VertexStatus::ill_conditioned;
      ws.irls_ran = false;
      return fit;
    }
  }
  detail::residuals(sv, fit.S.e, fit.S.f, fit.S.g, ws.r.data());
  const double floor = std::max(kSigmaAbsFloor, kSigmaRelFloor * ws.dn_max);
  // The medians are exact whatever the hints (they only speed up the selection): the first one
  // starts from the previous vertex's, the later ones from the previous iterate's.
  double med = detail::median_near(ws.r.data(), n, ws.hint_median, ws.hint_width, ws.tmp);
  ws.hint_median = med;
  double& width = ws.irls_width;
  fit.sigma0 = std::max(kMad * med, floor);
  fit.sigma = fit.sigma0;
  const double sigma_floor = std::max(o.sigma_floor * fit.sigma0, floor);
  detail::NormalEquations eq;
  double cost = detail::weigh(sv, ws.r.data(), fit.sigma, o.leverage_cutoff, ws.w.data(), eq);
  if (trace) {
    trace->cost.push_back(cost);
    trace->k.push_back(principal(fit.S));
    trace->initial_weight.assign(ws.w.begin(), ws.w.begin() + n);
  }
  fit.status = VertexStatus::not_converged;
  for (int it = 1; it <= o.max_iterations; ++it) {
    // ws.w and eq are the weights and normal equations at (ws.r, fit.sigma).
    Tensor2 S;
    fit.iterations = it;
    if (!solve_tensor(eq, S)) {  // nothing better to be had: keep the current tensor
      fit.status = VertexStatus::ok;
      break;
    }
    // Accept the step if it does not raise the cost at the scale its weights were made with.
    const double c_same = detail::residuals_cost(sv, S.e, S.f, S.g, fit.sigma, ws.r_new.data());
    if (c_same > cost) {  // the cost rose: keep the previous tensor
      fit.status = VertexStatus::ok;
      break;
    }
    fit.S = S;
    std::swap(ws.r, ws.r_new);
    // Then re-estimate the scale, and the cost (with the next weights) at the new scale. After
    // the last iteration only the weights are needed (the final weights).
    med = detail::median_near(ws.r.data(), n, med, width, ws.tmp);
    const double sigma = std::max(kMad * med, sigma_floor);
    const bool done = cost - c_same <= o.tolerance * cost;
    double c = 0.0;
    if ((done || it == o.max_iterations) && !trace)
      detail::weights(sv, ws.r.data(), sigma, o.leverage_cutoff, ws.w.data());
    else
      c = detail::weigh(sv, ws.r.data(), sigma, o.leverage_cutoff, ws.w.data(), eq);
    if (trace) {
      trace->cost.push_back(c);
      trace->k.push_back(principal(S));
    }
    fit.sigma = sigma;
    cost = c;
    if (done) {
      fit.status = VertexStatus::ok;
      break;
    }
  }
  return fit;
}

// Standard errors of (k1, k2) from the final weighted fit (ws.w, ws.r at fit.S): the covariance
// of (e, f, g) is s^2 A^-1, A the final normal equations and s^2 = sum w r^2 / (2 n - 3) over the
// n samples of non-zero weight, inflated by n / (m - 1) for the m points those samples use: the
// samples share their points' noise (all pairs of m points carry the information of m - 1
// independent differences, so the plain formula would be m / 2 times too confident). Then
// first-order perturbation of the eigenvalues: dk1 = (c^2, 2cs, s^2) . d(e, f, g) for the unit
// eigenvector (c, s) of k1 in (u, v), dk2 likewise with (-s, c). Sets fit.se and fit.points.
void standard_errors(const RobustOptions& o, Workspace& ws, Fit& fit) {
  const int n = ws.samples(), m = ws.points();
  const bool scaled = o.residual_scaling == ResidualScaling::length;
  const detail::NormalEquations q = detail::accumulate(ws.view(scaled), ws.w.data(), scaled);
  auto& used = ws.local_valid;  // scratch (the derivative pass reassigns it after this)
  used.assign(static_cast<size_t>(m), 0);
  double rss = 0.0;
  int active = 0;
  for (int i = 0; i < n; ++i) {
    const double w = ws.w[i];
    if (!(w > 0.0)) continue;
    rss += w * ws.r[i] * ws.r[i];
    ++active;
    used[ws.sa[i]] = 1;
    used[ws.sb[i]] = 1;
  }
  int points = 0;
  for (int p = 0; p < m; ++p) points += used[p];
  fit.points = points;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  fit.se = {kInf, kInf};
  if (active < 2 || points < 3) return;
  Eigen::Matrix3d A;
  A << q.a00, q.a01, 0.0, q.a01, q.a11, q.a01, 0.0, q.a01, q.a22;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success || !detail::rcond_above(ldlt, A.trace(), kSingular)) return;
  const double s2 = rss / (2.0 * active - 3.0) * active / (points - 1.0);
  const Eigen::Matrix3d cov = s2 * ldlt.solve(Eigen::Matrix3d::Identity());
  const Tensor2& S = fit.S;
  const double theta = 0.5 * std::atan2(2.0 * S.f, S.e - S.g);  // k1's direction in (u, v)
  const double c = std::cos(theta), sn = std::sin(theta);
  const Eigen::Vector3d g1(c * c, 2.0 * c * sn, sn * sn), g2(sn * sn, -2.0 * c * sn, c * c);
  const double v1 = g1.dot(cov * g1), v2 = g2.dot(cov * g2);
  fit.se = {std::sqrt(std::max(0.0, v1)), std::sqrt(std::max(0.0, v2))};
  if (!std::isfinite(fit.se[0]) || !std::isfinite(fit.se[1])) fit.se = {kInf, kInf};
}

// Section 3: the new normal of the centre from the final weights (ws.w) of a successful fit.
Vec3 reestimate_normal(const RobustOptions& o, Workspace& ws, const std::vector<Vec3>& normals,
                       const Vec3& u, const Vec3& v, const Vec3& nc) {
  const int n = ws.samples(), m = ws.points();
  // Equation (4): the normal difference (u, v, w components) as a linear function of dp, three
  // rows sharing one 2x2 least-squares matrix.
  double sums[9];
  detail::model_sums(ws.view(o.residual_scaling == ResidualScaling::length), ws.w.data(), sums);
  const double a00 = sums[0], a01 = sums[1], a11 = sums[2];
  const Eigen::Vector2d bu(sums[3], sums[4]), bv(sums[5], sums[6]), bw(sums[7], sums[8]);
  const double tr = a00 + a11;
  if (!(tr > 0.0) || !std::isfinite(tr)) return nc;
  Eigen::Matrix2d A;
  A << a00 + kRidge * tr, a01, a01, a11 + kRidge * tr;
  const Eigen::LDLT<Eigen::Matrix2d> ldlt(A);
  if (ldlt.info() != Eigen::Success || !detail::rcond_above(ldlt, A.trace(), kSingular)) return nc;
  const Eigen::Vector2d mu = ldlt.solve(bu), mv = ldlt.solve(bv), mw = ldlt.solve(bw);

  // w_pc: per the option, the final weight of (c, p) or a mean over the samples containing p.
  auto& wsum = ws.wsum;
  auto& wcount = ws.wcount;
  wsum.assign(static_cast<size_t>(m), 0.0);
  wcount.assign(static_cast<size_t>(m), 0.0);
  const bool robust_only = o.normal_weight == RobustNormalWeight::point_robust;
  const double* wt = ws.w.data();
  if (robust_only) {
    grow(ws.r_new, n);
    detail::divide(ws.w.data(), ws.prior.data(), n, ws.r_new.data());
    wt = ws.r_new.data();
  }
  // Each point's sum in sample order. The samples come in runs of equal a (< b): the run's own
  // sum stays in a register (no other sample of the run touches it).
  for (int i = 0; i < n;) {
    const int a = ws.sa[i];
    double acc = wsum[a];
    int count = 0;
    for (; i < n && ws.sa[i] == a; ++i) {
      const int b = ws.sb[i];
      acc += wt[i];
      wsum[b] += wt[i];
      wcount[b] += 1.0;
      ++count;
    }
    wsum[a] = acc;
    wcount[a] += count;
  }
  // Predictions y_p = n_p + dn_pc in the (u, v, w) frame, and their weights (kept in wsum).
  auto& py = ws.tmp;  // 3 per point
  py.assign(static_cast<size_t>(3 * m), 0.0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double wtotal = 0.0;
  int used = 0;
  for (int p = 1; p < m; ++p) {
    const bool own = o.normal_weight == RobustNormalWeight::sample && ws.pc_sample[p] >= 0;
    const double wpc = own ? ws.w[ws.pc_sample[p]] : wcount[p] > 0 ? wsum[p] / wcount[p] : 0.0;
    wsum[p] = wpc > 0.0 && std::isfinite(wpc) ? wpc : 0.0;
    if (wsum[p] == 0.0) continue;
    const Eigen::Vector2d d(-ws.pu[p], -ws.pv[p]);  // c - p
    const Vec3& np = normals[ws.pid[p]];
    const Eigen::Vector3d y(np.dot(u) + mu.dot(d), np.dot(v) + mv.dot(d), np.dot(nc) + mw.dot(d));
    for (int k = 0; k < 3; ++k) py[3 * p + k] = y(k);
    mean += wsum[p] * y;
    wtotal += wsum[p];
    ++used;
  }
  if (!(wtotal > 0.0)) return nc;
  mean /= wtotal;

  if (o.normal_model == RobustNormalModel::corrected && used >= 12) {
    // The linear transport leaves the second-order term of the normal field, (1/2) H(p - c, p - c)
    // on average: a bias of order |grad S| rho^2. Its estimate is the gap between the intercept
    // of a weighted quadratic regression of y_p on the position of p and the weighted mean;
    // the gap is shrunk by its own noise (positive-part James-Stein), so under noise the
    // correction fades out instead of adding variance.
    using Mat6 = Eigen::Matrix<double, 6, 6>;
    using Vec6 = Eigen::Matrix<double, 6, 1>;
    // Coordinates in units of the operating radius keep X well scaled. The basis rows of the
    // weighted points, 6 each, and X = sum w f f^T (upper triangle, in point order).
    const double unit = ws.rho > 0.0 ? 1.0 / ws.rho : 1.0;
    auto& fb = ws.basis;
    grow(fb, 6 * m);
    double xs[21] = {};
    for (int p = 1; p < m; ++p) {
      if (wsum[p] == 0.0) continue;
      double* f = fb.data() + 6 * p;
      const double x = ws.pu[p] * unit, y = ws.pv[p] * unit;
      f[0] = 1.0;
      f[1] = x;
      f[2] = y;
      f[3] = x * x;
      f[4] = x * y;
      f[5] = y * y;
      for (int a = 0, k = 0; a < 6; ++a) {
        const double wa = wsum[p] * f[a];
        for (int b = a; b < 6; ++b, ++k) xs[k] += wa * f[b];
      }
    }
    Mat6 X;
    for (int a = 0, k = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b, ++k) X(a, b) = X(b, a) = xs[k];
    auto basis = [&](int p) { return Eigen::Map<const Vec6>(fb.data() + 6 * p); };
    const Eigen::LDLT<Mat6> xl(X);
    if (xl.info() == Eigen::Success && detail::rcond_above(xl, X.trace(), 1e-12)) {
      // Intercept functional: b0 = g^T sum_p w_p f_p y_p with g = X^-1 e_0.
      const Vec6 g = xl.solve(Vec6::Unit(0));
      Eigen::Vector3d b0 = Eigen::Vector3d::Zero(), rss = Eigen::Vector3d::Zero();
      double c2 = 0.0;  // sum of the squared coefficients of (b0 - mean) on the y_p
      Eigen::Matrix<double, 6, 3> rhs = Eigen::Matrix<double, 6, 3>::Zero();
      for (int p = 1; p < m; ++p) {
        if (wsum[p] == 0.0) continue;
        const auto f = basis(p);
        const double cp = wsum[p] * g.dot(f);
        const Eigen::Vector3d y(py[3 * p], py[3 * p + 1], py[3 * p + 2]);
        b0 += cp * y;
        const double diff = cp - wsum[p] / wtotal;
        c2 += diff * diff;
        for (int k = 0; k < 3; ++k) rhs.col(k) += wsum[p] * py[3 * p + k] * f;
      }
      // Residual variance of the quadratic fit, per component.
      const Eigen::Matrix<double, 6, 3> coef = xl.solve(rhs);
      for (int p = 1; p < m; ++p) {
        if (wsum[p] == 0.0) continue;
        const auto f = basis(p);
        for (int k = 0; k < 3; ++k) {
          const double r = py[3 * p + k] - coef.col(k).dot(f);
          rss(k) += wsum[p] * r * r;
        }
      }
      const double dof = static_cast<double>(used) / static_cast<double>(used - 6);
      const Eigen::Vector3d var = rss / wtotal * dof * c2;
      const Eigen::Vector3d delta = b0 - mean;
      const double d2 = delta(0) * delta(0) + delta(1) * delta(1);
      const double v2 = var(0) + var(1);
      if (d2 > 0.0 && std::isfinite(d2) && std::isfinite(v2)) {
        const double z2 = kCorrectionSignificance * kCorrectionSignificance;
        const double lambda = std::max(0.0, 1.0 - z2 * v2 / d2);
        mean += lambda * delta;
      }
    }
  }
  const Vec3 out = mean(0) * u + mean(1) * v + mean(2) * nc;
  const double len = out.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return nc;
  return out / len;
}

// Per-vertex result of one pass.
struct VertexFit {
  VertexCurvature vc;
  Tensor2 S;
  std::array<double, 2> se{0.0, 0.0};
  double sigma = 0.0;
  int iterations = 0;
  int samples = 0;
  double mean_weight = 0.0;
};

VertexStatus status_of(Gather g) {
  switch (g) {
    case Gather::unreferenced: return VertexStatus::unreferenced;
    case Gather::degenerate: return VertexStatus::degenerate;
    case Gather::too_few: return VertexStatus::too_few_samples;
    case Gather::ok: break;
  }
  return VertexStatus::ok;
}

// Gathers and fits vertex c. `new_normal` (optional) receives the section 3 normal. The
// principal curvatures are made only when `curvature` (a refinement pass needs only the normal).
VertexFit fit_vertex(const Context& ctx, Workspace& ws, int c, const std::vector<Vec3>& normals,
                     Vec3* new_normal, IrlsTrace* trace, bool curvature = true) {
  VertexFit out;
  const Vec3& nc = normals[c];
  out.vc.normal = nc;
  if (new_normal) *new_normal = nc;
  Vec3 u = Vec3::UnitX(), v = Vec3::UnitY();
  if (nc.squaredNorm() > 0.0 && nc.allFinite()) tangent_frame(nc, u, v);
  const Gather g = gather(ctx, ws, c, normals, nc, u, v);
  if (g != Gather::ok) {
    out.vc.status = status_of(g);
    if (out.vc.status == VertexStatus::unreferenced || out.vc.status == VertexStatus::degenerate)
      out.vc.normal = nc.allFinite() ? nc : Vec3::Zero();
    // Re-estimation only: a centre normal that disagrees with most of its region (flipped, e.g.
    // on a folded sliver) is re-estimated from the region with the normal reversed.
    const int region = ws.points() + static_cast<int>(ws.pruned.size());
    if (new_normal && g == Gather::too_few && 2 * static_cast<int>(ws.pruned.size()) > region - 1) {
      const Vec3 flipped = -nc;
      Vec3 fu, fv;
      tangent_frame(flipped, fu, fv);
      if (gather(ctx, ws, c, normals, flipped, fu, fv) == Gather::ok) {
        const Fit fit = irls(ctx.options, ws, nullptr);
        if (status_has_estimate(fit.status))
          *new_normal = reestimate_normal(ctx.options, ws, normals, fu, fv, flipped);
      }
    }
    return out;
  }
  Fit fit = irls(ctx.options, ws, trace);
  out.samples = ws.samples();
  out.iterations = fit.iterations;
  out.sigma = fit.sigma;
  if (trace) {
    trace->sigma = fit.sigma;
    trace->initial_sigma = fit.sigma0;
  }
  if (fit.status == VertexStatus::ill_conditioned) {
    out.vc.status = fit.status;
    return out;
  }
  out.S = fit.S;
  out.vc.status = fit.status;
  if (!new_normal) {  // a curvature estimate (final pass, trace): is it determined?
    standard_errors(ctx.options, ws, fit);
    out.se = fit.se;
    if (fit.points < ctx.options.min_fit_points)
      out.vc.status = VertexStatus::too_few_samples;
    else if (!(std::max(fit.se[0], fit.se[1]) * ws.spacing <= ctx.options.max_standard_error))
      out.vc.status = VertexStatus::ill_conditioned;
    if (!status_has_estimate(out.vc.status)) {
      out.se = {0.0, 0.0};
      return out;
    }
  }
  // A region cut at its bound: the estimate stands, flagged (not_converged is kept, the rarer).
  if (!new_normal && ws.region_cut && out.vc.status == VertexStatus::ok)
    out.vc.status = VertexStatus::truncated;
  if (curvature) set_principal_from_tensor(fit.S.e, fit.S.f, fit.S.g, u, v, nc, out.vc);
  if (ctx.options.diagnostics) {
    double wsum = 0.0;
    int wn = 0;
    for (int i = 0; i < ws.samples(); ++i)
      if (ws.sa[i] == 0) {
        wsum += ws.w[i] / ws.prior[i];
        ++wn;
      }
    out.mean_weight = wn > 0 ? wsum / wn : 0.0;
  }
  if (new_normal) *new_normal = reestimate_normal(ctx.options, ws, normals, u, v, nc);
  return out;
}

void check_inputs(const Surface& s, const MeshTopology* topology, const std::vector<Vec3>& normals,
                  const RobustOptions& o) {
  if (normals.size() != s.positions.size())
    throw UsageError("robust: one normal per vertex is required");
  if (s.is_mesh()) {
    if (!topology) throw UsageError("robust: a mesh needs its topology");
    if (topology->num_vertices() != s.num_vertices())
      throw UsageError("robust: the topology does not belong to this mesh");
  } else if (o.sampling == RobustSampling::edges) {
    throw UsageError("robust-edge needs a triangle mesh; the input is a point cloud");
  }
  if (!(o.region_scale > 0.0) || !std::isfinite(o.region_scale))
    throw UsageError("robust: region_scale must be > 0");
  if (o.max_iterations < 1) throw UsageError("robust: max_iterations must be >= 1");
  if (!(o.tolerance >= 0.0)) throw UsageError("robust: tolerance must be >= 0");
  if (std::isnan(o.leverage_cutoff)) throw UsageError("robust: leverage_cutoff must be a number");
  if (o.refine_normals < 0) throw UsageError("robust: refine_normals must be >= 0");
  if (!(o.sigma_floor >= 0.0 && o.sigma_floor <= 1.0))
    throw UsageError("robust: sigma_floor must be in [0, 1]");
  if (!(o.prior_offset >= 0.0) || !std::isfinite(o.prior_offset))
    throw UsageError("robust: prior_offset must be >= 0");
  if (!(o.refine_region_scale >= 0.0) || !std::isfinite(o.refine_region_scale))
    throw UsageError("robust: refine_region_scale must be >= 0");
  if (!(o.refine_curvature_radius >= 0.0) || !(o.refine_noise_radius >= 0.0))
    throw UsageError("robust: refine_curvature_radius and refine_noise_radius must be >= 0");
  if (!(o.wide_region_scale >= 0.0) || !std::isfinite(o.wide_region_scale) ||
      !(o.wide_curvature_radius >= 0.0) || !(o.wide_noise_radius >= 0.0))
    throw UsageError(
        "robust: wide_region_scale (finite), wide_curvature_radius and "
        "wide_noise_radius must be >= 0");
  if (o.min_region_points < 0) throw UsageError("robust: min_region_points must be >= 0");
  if (o.min_fit_points < 3) throw UsageError("robust: min_fit_points must be >= 3");
  if (!(o.max_standard_error > 0.0)) throw UsageError("robust: max_standard_error must be > 0");
  if (!(o.max_region_growth >= 1.0) || !std::isfinite(o.max_region_growth))
    throw UsageError("robust: max_region_growth must be >= 1");
}

constexpr int kChunk = 32;

// Unit copies of the normals (zero stays zero; non-finite becomes zero).
std::vector<Vec3> unit_normals(const std::vector<Vec3>& normals) {
  std::vector<Vec3> out;
  detail::resize_huge(out, normals.size());
  for (size_t i = 0; i < normals.size(); ++i) {
    const double len = normals[i].norm();
    out[i] = (len > 0.0 && std::isfinite(len)) ? Vec3(normals[i] / len) : Vec3::Zero();
  }
  return out;
}

// What a pass keeps of each vertex's fit: the re-estimated normals (refinement passes), or the
// curvature with the diagnostics and, for the derivative pass, each tensor and scale (final pass).
struct PassOutput {
  std::vector<Vec3>* next = nullptr;
  CurvatureField* field = nullptr;  // diagnostics, and the curvature when `curvature`
  bool curvature = true;
  std::vector<Tensor2>* tensors = nullptr;
  std::vector<double>* sigmas = nullptr;
  std::vector<VertexStatus>* statuses = nullptr;
  std::vector<std::array<float, 2>>* standard_errors = nullptr;
  const std::vector<float>* radius_in = nullptr;  // refinement: the radii of this pass
  std::vector<float>* radius_out = nullptr;       // refinement: the radii of the next pass
  std::vector<float>* wide_radius = nullptr;      // refinement: the wide step's radii
};

// A radius chosen from c's fit: gamma sigma / |k| (the radius over which the normal field's
// change, |k| R, stands gamma times above the normals' noise sigma), at most alpha / |k| (alpha
// radii of curvature) and `cap` spacings, at least region_scale spacings (where gamma or alpha is
// 0, that bound is not applied). 0 (no choice) where the fit failed.
float chosen_radius(const RobustOptions& o, double cap, double alpha, double gamma,
                    const VertexFit& f, double spacing) {
  if (!status_has_estimate(f.vc.status)) return 0.0f;
  const auto [k1, k2] = principal(f.S);
  const double k = std::max(std::abs(k1), std::abs(k2));
  double r = cap * spacing;
  if (k > 0.0 && std::isfinite(k)) {
    if (alpha > 0.0) r = std::min(r, alpha / k);
    if (gamma > 0.0) r = std::min(r, gamma * f.sigma / k);
  }
  r = std::max(r, o.region_scale * spacing);
  return std::isfinite(r) ? static_cast<float>(r) : 0.0f;
}

// One pass over all vertices.
void run_pass(const Context& ctx, WorkspacePool& pool, const std::vector<Vec3>& normals,
              const PassOutput& out, const ProgressFn& progress) {
  const int n = ctx.surface.num_vertices();
  if (out.next && out.next->size() != static_cast<size_t>(n))
    detail::resize_huge(*out.next, static_cast<size_t>(n));
  const bool diagnostics = out.field && ctx.options.diagnostics;
  parallel_for(
      n, ctx.threads, kChunk,
      [&](int begin, int end) {
        auto ws = pool.acquire();
        const RobustOptions& o = ctx.options;
        const bool refine = out.next != nullptr;
        ws->region_scale =
            refine && o.refine_region_scale > 0.0 ? o.refine_region_scale : o.region_scale;
        ws->widen_by_edges = refine && o.refine_edges;
        ws->radius_in = refine ? out.radius_in : nullptr;
        if (refine && out.radius_out && !out.radius_in)
          ws->region_scale =
              o.region_scale;  // the first pass: no estimate to choose the radius yet
        for (int c = begin; c < end; ++c) {
          Vec3* nn = out.next ? &(*out.next)[c] : nullptr;
          const bool curvature = out.field && out.curvature;
          const VertexFit f = fit_vertex(ctx, *ws, c, normals, nn, nullptr, curvature);
          if (curvature) out.field->vertices[c] = f.vc;
          if (out.statuses) (*out.statuses)[c] = f.vc.status;
          if (out.standard_errors)
            (*out.standard_errors)[c] = {static_cast<float>(f.se[0]), static_cast<float>(f.se[1])};
          if (diagnostics) {
            auto& d = out.field->diagnostics;
            d.iterations[c] = f.iterations;
            d.sigma[c] = f.sigma;
            d.mean_weight[c] = f.mean_weight;
            d.samples[c] = f.samples;
          }
          if (out.tensors) (*out.tensors)[c] = f.S;
          if (out.sigmas) (*out.sigmas)[c] = f.sigma;
          if (out.radius_out)
            (*out.radius_out)[c] =
                chosen_radius(o, o.refine_region_scale, o.refine_curvature_radius,
                              o.refine_noise_radius, f, ctx.spacing[c]);
          if (out.wide_radius)
            (*out.wide_radius)[c] = chosen_radius(o, o.wide_region_scale, o.wide_curvature_radius,
                                                  o.wide_noise_radius, f, ctx.spacing[c]);
        }
        ws->radius_in = nullptr;
        pool.release(std::move(ws));
      },
      progress);
}

// The normal re-estimation passes on `current` (replaced by the result): each pass fits every
// point and re-estimates its normal (section 3), then, with wide_region_scale > 0, the wide step
// re-estimates it over the ball the pass's fit chose (robust_wide.h). With a chosen re-estimation
// radius (adapt_refinement_region) each pass after the first fits over the radius the previous
// pass chose.
void refine_passes(const Context& ctx, WorkspacePool& pool, int passes, std::vector<Vec3>& current,
                   const ProgressFn& progress) {
  const RobustOptions& o = ctx.options;
  const size_t n = static_cast<size_t>(ctx.surface.num_vertices());
  std::vector<Vec3> next;
  std::vector<float> radius_now, radius_next, wide_radius;  // per vertex
  const bool chosen = o.refine_region_scale > 0.0 &&
                      (o.refine_curvature_radius > 0.0 || o.refine_noise_radius > 0.0);
  if (chosen) {
    radius_now.assign(n, 0.0f);
    radius_next.assign(n, 0.0f);
  }
  const bool wide = o.wide_region_scale > 0.0;
  if (wide) wide_radius.assign(n, 0.0f);
  for (int pass = 0; pass < passes; ++pass) {
    PassOutput out;
    out.next = &next;
    if (chosen) {
      out.radius_in = pass > 0 ? &radius_now : nullptr;
      out.radius_out = &radius_next;
    }
    if (wide) out.wide_radius = &wide_radius;
    const double lo = static_cast<double>(pass) / passes, hi = (pass + 1.0) / passes;
    run_pass(ctx, pool, current, out,
             detail::progress_part(progress, lo, wide ? (lo + hi) / 2 : hi));
    if (wide) {  // the pass's normals, re-estimated over the wide balls, into `current`
      detail::WideNormalsInput in;
      in.positions = &ctx.surface.positions;
      in.normals = &next;
      in.radius = &wide_radius;
      in.spacing = &ctx.spacing;
      in.region_scale = o.region_scale;
      in.threads = ctx.threads;
      detail::wide_normals(in, current);
      if (progress) progress(hi);
    } else {
      std::swap(current, next);
    }
    std::swap(radius_now, radius_next);
  }
}

// Two standard errors as floats in the 8 bytes of a double: the derivative pass stores them in
// the array of scales it has read, so no array of its own is alive beside the context.
double pack_standard_errors(const std::array<double, 2>& se) {
  const std::array<float, 2> f{static_cast<float>(se[0]), static_cast<float>(se[1])};
  double out;
  static_assert(sizeof f == sizeof out);
  std::memcpy(&out, f.data(), sizeof out);
  return out;
}

std::array<float, 2> unpack_standard_errors(double packed) {
  std::array<float, 2> f;
  std::memcpy(f.data(), &packed, sizeof packed);
  return f;
}

// Derivative tensors of every estimated vertex (second pass, needs every final tensor, status and
// scale), into dcurv (zero where none is made). The tangent frames and principal directions are
// recomputed where needed instead of being kept (48 + 128 bytes a vertex while the context is
// alive): the same functions of the same normals and tensors as in fit_vertex, so the same values.
void derivative_pass(const Context& ctx, WorkspacePool& pool, const std::vector<Vec3>& normals,
                     const std::vector<VertexStatus>& statuses, const std::vector<Tensor2>& tensors,
                     std::vector<double>& sigmas, std::vector<Tensor3>& dcurv,
                     const ProgressFn& progress) {
  const int n = ctx.surface.num_vertices();
  parallel_for(
      n, ctx.threads, kChunk,
      [&](int begin, int end) {
        auto ws = pool.acquire();
        ws->region_scale = ctx.options.region_scale;
        ws->widen_by_edges = false;
        auto& local = ws->local_tensor;
        auto& valid = ws->local_valid;
        for (int c = begin; c < end; ++c) {
          if (!status_has_estimate(statuses[c])) continue;
          const Tensor2& Sc = tensors[c];
          Vec3 u, v;
          tangent_frame(normals[c], u, v);
          const double sigma = sigmas[c];
          sigmas[c] = pack_standard_errors({0.0, 0.0});  // only this vertex's entry is written
          if (gather(ctx, *ws, c, normals, normals[c], u, v) != Gather::ok) continue;
          // The final weights, recomputed exactly as the first pass left them, and from them the
          // standard errors, the same as the final pass computed.
          {
            const auto sv = ws->view(ctx.options.residual_scaling == ResidualScaling::length);
            grow(ws->r, sv.n);
            grow(ws->w, sv.n);
            detail::residuals(sv, Sc.e, Sc.f, Sc.g, ws->r.data());
            detail::weights(sv, ws->r.data(), sigma, ctx.options.leverage_cutoff, ws->w.data());
            Fit fit;
            fit.S = Sc;
            standard_errors(ctx.options, *ws, fit);
            sigmas[c] = pack_standard_errors(fit.se);
          }
          const int m = ws->points();
          local.resize(static_cast<size_t>(m));
          valid.assign(static_cast<size_t>(m), 0);
          for (int p = 0; p < m; ++p) {
            const int q = ws->pid[p];
            if (!status_has_estimate(statuses[q])) continue;
            if (q == c) {
              local[p] = Sc;
            } else {
              Vec3 qu, qv;
              tangent_frame(normals[q], qu, qv);
              local[p] = project_tensor(tensors[q], qu, qv, u, v);
            }
            valid[p] = 1;
          }
          Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
          Eigen::Vector4d b = Eigen::Vector4d::Zero();
          for (int i = 0; i < ws->samples(); ++i) {
            const double wi = ws->w[i] * ws->lscale[i];
            const int pa = ws->sa[i], pb = ws->sb[i];
            if (wi == 0.0 || !valid[pa] || !valid[pb]) continue;
            const double x = ws->dpu[i], y = ws->dpv[i];
            const double de = local[pb].e - local[pa].e, df = local[pb].f - local[pa].f,
                         dg = local[pb].g - local[pa].g;
            // Rows [x y 0 0], [0 x y 0], [0 0 x y] against (de, df, dg).
            const double xx = wi * x * x, xy = wi * x * y, yy = wi * y * y;
            A(0, 0) += xx;
            A(0, 1) += xy;
            A(1, 1) += xx + yy;
            A(1, 2) += xy;
            A(2, 2) += xx + yy;
            A(2, 3) += xy;
            A(3, 3) += yy;
            b(0) += wi * x * de;
            b(1) += wi * (y * de + x * df);
            b(2) += wi * (y * df + x * dg);
            b(3) += wi * y * dg;
          }
          const double tr = A.trace();
          if (!(tr > 0.0) || !std::isfinite(tr)) continue;
          A(1, 0) = A(0, 1);
          A(2, 1) = A(1, 2);
          A(3, 2) = A(2, 3);
          A.diagonal().array() += kRidge * tr;
          const Eigen::LDLT<Eigen::Matrix4d> ldlt(A);
          if (ldlt.info() != Eigen::Success || !detail::rcond_above(ldlt, A.trace(), kSingular))
            continue;
          const Eigen::Vector4d x = ldlt.solve(b);
          if (!x.allFinite()) continue;
          const Tensor3 C{x(0), x(1), x(2), x(3)};
          VertexCurvature vc;  // c's principal directions, as the final pass made them
          set_principal_from_tensor(Sc.e, Sc.f, Sc.g, u, v, normals[c], vc);
          // Only this vertex's dcurv is written; other threads read statuses and tensors.
          dcurv[c] = rotate_tensor(C, vc.d1.dot(u), vc.d1.dot(v));
        }
        pool.release(std::move(ws));
      },
      progress);
}

}  // namespace

CurvatureField robust_curvature(const Surface& surface, const MeshTopology* topology,
                                const std::vector<Vec3>& normals, const RobustOptions& options,
                                const RunOptions& run) {
  check_inputs(surface, topology, normals, options);
  auto ctx = std::make_unique<const Context>(surface, topology, options, run.threads);
  auto pool = std::make_unique<WorkspacePool>(workspace_maker(*ctx));
  const int passes = options.refine_normals + 1 + (run.derivatives ? 1 : 0);
  const double step = 1.0 / passes;
  const int n = surface.num_vertices();

  std::vector<Vec3> current = unit_normals(normals);
  refine_passes(*ctx, *pool, options.refine_normals, current,
                detail::progress_part(run.progress, 0.0, options.refine_normals * step));

  CurvatureField field;
  field.has_derivatives = run.derivatives;
  if (options.diagnostics) {
    auto& d = field.diagnostics;
    d.iterations.resize(static_cast<size_t>(n));
    d.sigma.resize(static_cast<size_t>(n));
    d.mean_weight.resize(static_cast<size_t>(n));
    d.samples.resize(static_cast<size_t>(n));
  }
  std::vector<Tensor2> tensors;
  detail::resize_huge(tensors, static_cast<size_t>(n));
  PassOutput out;
  out.field = &field;
  out.tensors = &tensors;
  const int r = options.refine_normals;
  const ProgressFn final_progress = detail::progress_part(run.progress, r * step, (r + 1) * step);
  // The final pass keeps each tensor and status (25 bytes a vertex; with derivatives also the
  // scale, 8 more), and the curvature (128 bytes a vertex) is made from them once the context's
  // arrays are freed: the same function of the same tensor, frame and normal as in fit_vertex,
  // so the same values.
  std::vector<VertexStatus> statuses(static_cast<size_t>(n), VertexStatus::ok);
  std::vector<double> sigmas;
  if (run.derivatives) detail::resize_huge(sigmas, static_cast<size_t>(n));
  out.curvature = false;
  out.statuses = &statuses;
  // With derivatives the derivative pass makes the standard errors (in `sigmas`, see there).
  if (!run.derivatives) {
    detail::assign_huge(field.standard_error, static_cast<size_t>(n),
                        std::array<float, 2>{0.0f, 0.0f});
    out.standard_errors = &field.standard_error;
  }
  if (run.derivatives) out.sigmas = &sigmas;
  run_pass(*ctx, *pool, current, out, final_progress);
  std::vector<Tensor3> dcurv;
  if (run.derivatives) {
    // The derivative pass needs every vertex's tensor, status and scale, and the context.
    detail::assign_huge(dcurv, static_cast<size_t>(n), Tensor3{0.0, 0.0, 0.0, 0.0});
    derivative_pass(*ctx, *pool, current, statuses, tensors, sigmas, dcurv,
                    detail::progress_part(run.progress, (r + 1) * step, 1.0));
  }
  const int threads = run.threads;
  pool.reset();
  ctx.reset();
  detail::resize_huge(field.vertices, static_cast<size_t>(n));
  parallel_for(n, threads, 4096, [&](int begin, int end) {
    for (int c = begin; c < end; ++c) {
      VertexCurvature& vc = field.vertices[c];
      const Vec3& nc = current[c];
      vc.normal = nc;
      vc.status = statuses[c];
      if (!status_has_estimate(vc.status)) continue;
      Vec3 u, v;
      tangent_frame(nc, u, v);
      const Tensor2& S = tensors[c];
      set_principal_from_tensor(S.e, S.f, S.g, u, v, nc, vc);
      if (!dcurv.empty()) vc.dcurv = dcurv[c];
    }
  });
  if (run.derivatives) {  // after the curvature, which takes the context's freed memory
    detail::resize_huge(field.standard_error, static_cast<size_t>(n));
    for (int c = 0; c < n; ++c)
      field.standard_error[c] = status_has_estimate(statuses[c]) ? unpack_standard_errors(sigmas[c])
                                                                 : std::array<float, 2>{0.0f, 0.0f};
  }
  return field;
}

std::vector<Vec3> robust_normals(const Surface& surface, const MeshTopology* topology,
                                 const std::vector<Vec3>& normals, const RobustOptions& options,
                                 const RunOptions& run) {
  check_inputs(surface, topology, normals, options);
  if (run.derivatives) throw UsageError("robust_normals estimates no curvature derivatives");
  const Context ctx(surface, topology, options, run.threads);
  WorkspacePool pool(workspace_maker(ctx));
  std::vector<Vec3> current = unit_normals(normals);
  refine_passes(ctx, pool, std::max(1, options.refine_normals), current, run.progress);
  return current;
}

IrlsTrace robust_trace_vertex(const Surface& surface, const MeshTopology* topology,
                              const std::vector<Vec3>& normals, int vertex,
                              const RobustOptions& options, const RunOptions& run) {
  check_inputs(surface, topology, normals, options);
  if (vertex < 0 || vertex >= surface.num_vertices())
    throw UsageError("robust_trace_vertex: vertex " + std::to_string(vertex) + " out of range");
  if (run.derivatives) throw UsageError("robust_trace_vertex estimates no curvature derivatives");
  const Context ctx(surface, topology, options, run.threads);
  std::vector<Vec3> unit = unit_normals(normals);
  if (options.refine_normals > 0) {  // robust_normals(), then unit as given normals are
    WorkspacePool pool(workspace_maker(ctx));
    refine_passes(ctx, pool, options.refine_normals, unit, run.progress);
    unit = unit_normals(unit);
  }
  Workspace ws(ctx);
  IrlsTrace t;
  const VertexFit fit = fit_vertex(ctx, ws, vertex, unit, nullptr, &t);
  t.status = fit.vc.status;
  t.result = fit.vc;
  t.iterations = fit.iterations;
  t.radius = ws.rho;
  t.points = ws.pid;
  t.distance = ws.pdist;
  t.pruned = ws.pruned;
  const int n = ws.samples(), m = ws.points();
  if (!ws.irls_ran && n != 0) return t;  // no IRLS ran (the lists stay empty)
  t.samples.resize(static_cast<size_t>(n));
  t.prior.assign(ws.prior.begin(), ws.prior.begin() + n);
  t.residual.assign(ws.r.begin(), ws.r.begin() + n);
  t.one_ring.assign(ws.ring.begin(), ws.ring.begin() + n);
  t.final_weight.assign(ws.w.begin(), ws.w.begin() + n);
  t.final_robust_weight.resize(static_cast<size_t>(n));
  t.initial_robust_weight.resize(static_cast<size_t>(n));
  if (t.initial_weight.size() != static_cast<size_t>(n))
    t.initial_weight.assign(static_cast<size_t>(n), 0.0);
  std::vector<double> sum_r(static_cast<size_t>(m), 0.0), sum_w(static_cast<size_t>(m), 0.0),
      count(static_cast<size_t>(m), 0.0);
  for (int i = 0; i < n; ++i) {
    t.samples[i] = {ws.pid[ws.sa[i]], ws.pid[ws.sb[i]]};
    t.final_robust_weight[i] = ws.w[i] / ws.prior[i];
    t.initial_robust_weight[i] = t.initial_weight[i] / ws.prior[i];
    for (int p : {ws.sa[i], ws.sb[i]}) {
      sum_r[p] += t.final_robust_weight[i];
      sum_w[p] += ws.w[i];
      count[p] += 1.0;
    }
  }
  t.point_mean_robust_weight.resize(static_cast<size_t>(m));
  t.point_mean_weight.resize(static_cast<size_t>(m));
  for (int p = 0; p < m; ++p) {
    t.point_mean_robust_weight[p] = count[p] > 0 ? sum_r[p] / count[p] : 0.0;
    t.point_mean_weight[p] = count[p] > 0 ? sum_w[p] / count[p] : 0.0;
  }
  return t;
}

}  // namespace curv
