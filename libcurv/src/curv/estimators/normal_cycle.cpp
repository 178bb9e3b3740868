#include "curv/estimators/normal_cycle.h"

#include "curv/core/error.h"
#include "curv/core/workspace_pool.h"
#include "curv/neighborhoods/neighborhoods.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>

namespace curv {

namespace {

// Per-thread scratch of the ball region, handed out to one chunk of vertices at a time (at most
// one per concurrently running thread is ever created). Results never depend on which workspace
// a chunk gets: every query leaves it as it found it.
struct BallWorkspace {
  explicit BallWorkspace(int nv) : ball(nv), in_ball(static_cast<size_t>(nv), 0) {}
  GeodesicBall ball;
  std::vector<Neighbor> reached;
  std::vector<unsigned char> in_ball;  // all zero between queries
};

// Length of the part of segment [p, q] inside the closed ball (c, r).
double clipped_length(const Vec3& p, const Vec3& q, const Vec3& c, double r) {
  const Vec3 d = q - p, w = p - c;
  const double a = d.squaredNorm();
  if (!(a > 0.0)) return 0.0;
  const double b = w.dot(d), cc = w.squaredNorm() - r * r;
  const double disc = b * b - a * cc;
  if (!(disc > 0.0)) return 0.0;
  const double s = std::sqrt(disc);
  const double t0 = std::max(0.0, (-b - s) / a), t1 = std::min(1.0, (-b + s) / a);
  return t1 > t0 ? (t1 - t0) * std::sqrt(a) : 0.0;
}

// Signed area of disc(0, R) intersected with the triangle (0, a, b), in the plane.
double disc_wedge_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double R) {
  const auto cross = [](const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
    return x.x() * y.y() - x.y() * y.x();
  };
  // Pieces of segment a-b split at its crossings with the circle.
  const Eigen::Vector2d d = b - a;
  const double A = d.squaredNorm();
  double ts[4] = {0.0, 0.0, 0.0, 1.0};
  int nt = 1;
  if (A > 0.0) {
    const double B = a.dot(d), C = a.squaredNorm() - R * R;
    const double disc = B * B - A * C;
    if (disc > 0.0) {
      const double s = std::sqrt(disc);
      const double t0 = (-B - s) / A, t1 = (-B + s) / A;
      if (t0 > 0.0 && t0 < 1.0) ts[nt++] = t0;
      if (t1 > 0.0 && t1 < 1.0) ts[nt++] = t1;
    }
  }
  ts[nt++] = 1.0;
  double area = 0.0;
  for (int i = 0; i + 1 < nt; ++i) {
    const Eigen::Vector2d p = a + ts[i] * d, q = a + ts[i + 1] * d;
    const Eigen::Vector2d mid = 0.5 * (p + q);
    if (mid.squaredNorm() <= R * R)
      area += 0.5 * cross(p, q);
    else
      area += 0.5 * R * R * std::atan2(cross(p, q), p.dot(q));
  }
  return area;
}

// Area of triangle (p0, p1, p2) inside the ball (c, r).
double clipped_triangle_area(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& c,
                             double r) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const Vec3 nrm = e1.cross(e2);
  const double nn = nrm.norm(), l1 = e1.norm();
  if (!(nn > 0.0) || !(l1 > 0.0)) return 0.0;
  const Vec3 n = nrm / nn;
  const double h = (c - p0).dot(n);
  const double R2 = r * r - h * h;
  if (!(R2 > 0.0)) return 0.0;
  const Vec3 q = c - h * n;  // centre of the disc the ball cuts from the triangle's plane
  const Vec3 x = e1 / l1, y = n.cross(x);
  const auto local = [&](const Vec3& p) {
    const Vec3 w = p - q;
    return Eigen::Vector2d(w.dot(x), w.dot(y));
  };
  const Eigen::Vector2d a = local(p0), b = local(p1), d = local(p2);
  const double R = std::sqrt(R2);
  return std::abs(disc_wedge_area(a, b, R) + disc_wedge_area(b, d, R) + disc_wedge_area(d, a, R));
}

}  // namespace

namespace {

// The ball's radius: radius_abs, else radius x the mean edge length. Checks the options.
double ball_radius(double mean_edge, const NormalCycleBallOptions& options) {
  if (!std::isfinite(options.radius_abs) || options.radius_abs < 0.0)
    throw UsageError("normal-cycle-ball: radius_abs must be finite and >= 0");
  if (options.radius_abs > 0.0) return options.radius_abs;
  if (!std::isfinite(options.radius) || !(options.radius > 0.0))
    throw UsageError("normal-cycle-ball: radius must be finite and > 0");
  return options.radius * mean_edge;
}

// Per edge: the signed dihedral angle, and whether the edge has one at all (two faces, both of
// non-zero area).
struct EdgeTerm {
  double beta = 0.0;
  bool has_angle = false;
};

// What every vertex's sum reads: face areas and unit normals (zero for zero-area faces), and the
// edges' dihedral angles.
struct Geometry {
  const Surface& mesh;
  const MeshTopology& topology;
  std::vector<Vec3> fnormal;
  std::vector<double> farea;
  std::vector<EdgeTerm> eterm;

  Geometry(const Surface& m, const MeshTopology& t, int threads) : mesh(m), topology(t) {
    face_terms();
    edge_terms(threads);
  }

 private:
  void face_terms() {
    const auto& pos = mesh.positions;
    const int nf = mesh.num_faces();
    fnormal.resize(nf);
    farea.resize(nf);
    for (int fi = 0; fi < nf; ++fi) {
      const Face& f = mesh.faces[fi];
      const Vec3 c = (pos[f[1]] - pos[f[0]]).cross(pos[f[2]] - pos[f[0]]);
      const double cn = c.norm();
      const bool ok = cn > 0.0 && std::isfinite(cn);
      fnormal[fi] = ok ? Vec3(c / cn) : Vec3::Zero();
      farea[fi] = ok ? 0.5 * cn : 0.0;
    }
  }

  void edge_terms(int threads) {
    const auto& pos = mesh.positions;
    const auto& edges = topology.edges();
    eterm.assign(static_cast<size_t>(topology.num_edges()), EdgeTerm{});
    parallel_for(topology.num_edges(), threads, 8192, [&](int begin, int end) {
      for (int ei = begin; ei < end; ++ei) {
        const Edge& e = edges[ei];
        if (e.face_count != 2 || e.f0 < 0 || e.f1 < 0) continue;
        const Vec3& n0 = fnormal[e.f0];
        const Vec3& n1 = fnormal[e.f1];
        if (n0.isZero() || n1.isZero()) continue;
        // Orient the edge as face f0 traverses it: convex when (n0 x n1) points along it.
        const Face& f = mesh.faces[e.f0];
        Vec3 dir = pos[e.v1] - pos[e.v0];
        for (int i = 0; i < 3; ++i)
          if (f[i] == e.v1 && f[(i + 1) % 3] == e.v0) dir = -dir;
        const double len = dir.norm();
        if (!(len > 0.0)) continue;
        const double beta = std::atan2(n0.cross(n1).dot(dir / len), n0.dot(n1));
        if (!std::isfinite(beta)) continue;
        eterm[ei] = {beta, true};
      }
    });
  }
};

// The normal-cycle sum around one vertex: T = sum beta |e intersect B| e_hat e_hat^T, the area
// of B, and the number of edges with an angle.
struct VertexSum {
  Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
  double area = 0.0;
  int angled = 0;

  void add_edge(const Geometry& g, int ei, double weight) {
    const EdgeTerm& t = g.eterm[ei];
    if (!t.has_angle || !(weight > 0.0)) return;
    const auto& pos = g.mesh.positions;
    const Vec3 d = pos[g.topology.edges()[ei].v1] - pos[g.topology.edges()[ei].v0];
    // beta |e intersect B| e_hat e_hat^T with e_hat = d / |d|.
    T.noalias() += (t.beta * weight / d.squaredNorm()) * (d * d.transpose());
    ++angled;
  }
};

// The one-ring: the spokes at full length, the opposite edges at half, the incident faces' area.
void one_ring_sum(const Geometry& g, int v, VertexSum& sum) {
  const auto& pos = g.mesh.positions;
  const auto& edges = g.topology.edges();
  for (int ei : g.topology.vertex_edges(v)) {
    const Edge& e = edges[ei];
    sum.add_edge(g, ei, (pos[e.v1] - pos[e.v0]).norm());
  }
  for (int fi : g.topology.vertex_faces(v)) {
    const Face& f = g.mesh.faces[fi];
    // A face repeating an index has no area and no opposite edge (its edge index is -1 when the
    // repeat is away from v).
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
    const int corner = f[0] == v ? 0 : f[1] == v ? 1 : 2;
    const int ei = g.topology.face_edges(fi)[corner];
    const Edge& e = edges[ei];
    sum.add_edge(g, ei, 0.5 * (pos[e.v1] - pos[e.v0]).norm());
    sum.area += g.farea[fi];
  }
}

// The geodesic ball of `radius`: every edge reached, clipped to the Euclidean ball, and the area
// of the faces inside it (or of the disc). A ball cut at `max_work` edges (the gather stopped at
// geodesic distance d) is the ball of radius d / 2, the one whose gather the cut vertices lie
// beyond; returns whether it was cut.
bool ball_sum(const Geometry& g, int v, double radius, std::size_t max_work,
              NormalCycleBallArea ball_area, BallWorkspace& ws, VertexSum& sum) {
  const auto& pos = g.mesh.positions;
  const auto& edges = g.topology.edges();
  const Vec3& c = pos[v];
  const double stopped_at =
      ws.ball.gather(g.mesh, g.topology, v, 2.0 * radius, ws.reached, max_work);
  const bool cut = stopped_at < std::numeric_limits<double>::infinity();
  if (cut) radius = 0.5 * stopped_at;
  for (const Neighbor& nb : ws.reached) ws.in_ball[nb.index] = 1;
  for (const Neighbor& nb : ws.reached) {
    const int w = nb.index;
    const auto nbrs = g.topology.vertex_neighbors(w);
    const auto eds = g.topology.vertex_edges(w);
    for (size_t i = 0; i < nbrs.size(); ++i) {
      const int o = nbrs[i];
      if (ws.in_ball[o] && o < w) continue;  // counted from o
      const Edge& e = edges[eds[i]];
      sum.add_edge(g, eds[i], clipped_length(pos[e.v0], pos[e.v1], c, radius));
    }
    if (ball_area == NormalCycleBallArea::faces) {
      for (int fi : g.topology.vertex_faces(w)) {
        const Face& f = g.mesh.faces[fi];
        int first = -1;  // the face is counted from its smallest reached vertex
        for (int k = 0; k < 3; ++k)
          if (ws.in_ball[f[k]] && (first < 0 || f[k] < first)) first = f[k];
        if (first != w || g.farea[fi] <= 0.0) continue;
        sum.area += clipped_triangle_area(pos[f[0]], pos[f[1]], pos[f[2]], c, radius);
      }
    }
  }
  for (const Neighbor& nb : ws.reached) ws.in_ball[nb.index] = 0;
  if (ball_area == NormalCycleBallArea::disc) sum.area = std::numbers::pi * radius * radius;
  return cut;
}

// The eigenvector of T nearest to n when its eigenvalue is separated from the other two, else n.
Vec3 tensor_normal(const Eigen::Matrix3d& T, const Vec3& n) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(T);
  if (es.info() != Eigen::Success) return n;
  int m = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(es.eigenvectors().col(k).dot(n)) > std::abs(es.eigenvectors().col(m).dot(n)))
      m = k;
  const double lm = es.eigenvalues()(m);
  const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
  double gap = scale;
  for (int k = 0; k < 3; ++k)
    if (k != m) gap = std::min(gap, std::abs(es.eigenvalues()(k) - lm));
  if (!(scale > 0.0 && gap > 1e-2 * scale)) return n;
  Vec3 normal = es.eigenvectors().col(m);
  if (normal.dot(n) < 0.0) normal = -normal;
  normal.normalize();
  return normal;
}

// The edges a ball may take (0: no bound): `bound` x those of the ball of the same radius on a
// regular triangulation of the mean edge length.
std::size_t ball_work_bound(double mean_edge, double radius, double bound) {
  if (!std::isfinite(bound) || bound < 0.0)
    throw UsageError("normal-cycle-ball: ball_bound must be finite and >= 0");
  if (bound == 0.0) return 0;
  if (!(mean_edge > 0.0)) return 0;  // no edge to measure by: nothing to bound either
  const double rho = radius / mean_edge;
  const double regular = 6.0 * (1.0 + 8.0 * std::numbers::pi * rho * rho / std::sqrt(3.0));
  const double work = std::ceil(bound * regular);
  constexpr double kMax = 1e15;  // a bound no ball reaches: none
  return work >= kMax ? 0 : static_cast<std::size_t>(work);
}

// What a region is: the one-ring, or a ball of `radius` with its area measure.
struct Region {
  bool ball = false;
  double radius = 0.0;
  std::size_t max_work = 0;  // the ball's bound (0: none)
  NormalCycleBallArea ball_area = NormalCycleBallArea::faces;
  bool tensor_normal = false;
};

// One vertex: the sum over its region, normalised by the area, and its principal curvatures.
void estimate_vertex(const Geometry& g, const std::vector<Vec3>& normals, const Region& region,
                     BallWorkspace* ws, int v, VertexCurvature& out) {
  if (!g.topology.is_referenced(v)) {
    out.status = VertexStatus::unreferenced;
    return;
  }
  const Vec3& n_in = normals[v];
  const double nn = n_in.norm();
  if (!(nn > 0.5) || !std::isfinite(nn)) {
    out.status = VertexStatus::degenerate;
    return;
  }
  const Vec3 n = n_in / nn;
  VertexSum sum;
  bool cut = false;
  if (!ws)
    one_ring_sum(g, v, sum);
  else
    cut = ball_sum(g, v, region.radius, region.max_work, region.ball_area, *ws, sum);

  out.normal = n;
  if (!(sum.area > 0.0) || !std::isfinite(sum.area)) {
    out.status = VertexStatus::degenerate;
    return;
  }
  if (sum.angled == 0) {
    out.status = VertexStatus::too_few_samples;
    return;
  }
  Eigen::Matrix3d T = sum.T / sum.area;
  if (!T.allFinite()) {
    out.status = VertexStatus::degenerate;
    return;
  }
  const Vec3 normal = region.tensor_normal ? tensor_normal(T, n) : n;
  Vec3 u, w;
  tangent_frame(normal, u, w);
  const double e = u.dot(T * u), f = u.dot(T * w), gg = w.dot(T * w);
  // Swapped directions: rotate the tangential tensor by 90 degrees.
  set_principal_from_tensor(gg, -f, e, u, w, normal, out);
  out.status = cut ? VertexStatus::truncated : VertexStatus::ok;
}

// Checks the inputs (shared by both regions).
void check_inputs(const Surface& mesh, const MeshTopology& topology,
                  const std::vector<Vec3>& normals, const RunOptions& run) {
  if (!mesh.is_mesh()) throw UsageError("normal-cycle needs a triangle mesh, not a point cloud");
  if (run.derivatives) throw UsageError("normal-cycle does not estimate curvature derivatives");
  const int nv = mesh.num_vertices();
  if (static_cast<int>(normals.size()) != nv)
    throw UsageError("normal-cycle: one normal per vertex is required");
  if (topology.num_vertices() != nv)
    throw UsageError("normal-cycle: the topology was built for another mesh");
}

// Every vertex over its region.
CurvatureField estimate_all(const Surface& mesh, const MeshTopology& topology,
                            const std::vector<Vec3>& normals, const Region& region,
                            const RunOptions& run) {
  const int nv = mesh.num_vertices();
  const bool ball = region.ball;
  const Geometry g(mesh, topology, run.threads);

  CurvatureField field;
  field.vertices.resize(nv);
  const int pool_nv = ball ? nv : 0;
  detail::WorkspacePool<BallWorkspace> pool(
      [pool_nv] { return std::make_unique<BallWorkspace>(pool_nv); });
  parallel_for(
      nv, run.threads, 1024,
      [&](int begin, int end) {
        std::unique_ptr<BallWorkspace> ws;
        if (ball) ws = pool.acquire();
        for (int v = begin; v < end; ++v)
          estimate_vertex(g, normals, region, ws.get(), v, field.vertices[v]);
        if (ws) pool.release(std::move(ws));
      },
      run.progress);
  return field;
}

}  // namespace

CurvatureField normal_cycle_curvature(const Surface& mesh, const MeshTopology& topology,
                                      const std::vector<Vec3>& normals,
                                      const NormalCycleOptions& options, const RunOptions& run) {
  check_inputs(mesh, topology, normals, run);
  Region region;
  region.tensor_normal = options.tensor_normal;
  return estimate_all(mesh, topology, normals, region, run);
}

CurvatureField normal_cycle_ball_curvature(const Surface& mesh, const MeshTopology& topology,
                                           const std::vector<Vec3>& normals,
                                           const NormalCycleBallOptions& options,
                                           const RunOptions& run) {
  check_inputs(mesh, topology, normals, run);
  Region region;
  region.ball = true;
  const double mean_edge = mean_edge_length(mesh);  // one pass over the edges for both
  region.radius = ball_radius(mean_edge, options);
  region.ball_area = options.ball_area;
  region.tensor_normal = options.tensor_normal;
  region.max_work = ball_work_bound(mean_edge, region.radius, options.ball_bound);
  return estimate_all(mesh, topology, normals, region, run);
}

}  // namespace curv
