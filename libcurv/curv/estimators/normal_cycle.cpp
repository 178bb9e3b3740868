#include "curv/estimators/normal_cycle.h"

#include "curv/core/detail/workspace_pool.h"
#include "curv/core/error.h"
#include "curv/neighborhoods/neighborhoods.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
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
double clipped_triangle_area(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& c, double r) {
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

CurvatureField normal_cycle_curvature(const Surface& mesh, const MeshTopology& topology,
                                      const std::vector<Vec3>& normals,
                                      const NormalCycleOptions& options) {
  if (!mesh.is_mesh()) throw UsageError("normal-cycle needs a triangle mesh, not a point cloud");
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (static_cast<int>(normals.size()) != nv)
    throw UsageError("normal-cycle: one normal per vertex is required");
  if (topology.num_vertices() != nv)
    throw UsageError("normal-cycle: the topology was built for another mesh");
  const bool ball = options.region == NormalCycleRegion::ball;
  double radius = 0.0;
  if (ball) {
    if (!std::isfinite(options.radius_abs) || options.radius_abs < 0.0)
      throw UsageError("normal-cycle-ball: radius_abs must be finite and >= 0");
    if (options.radius_abs > 0.0) {
      radius = options.radius_abs;
    } else {
      if (!std::isfinite(options.radius) || !(options.radius > 0.0))
        throw UsageError("normal-cycle-ball: radius must be finite and > 0");
      radius = options.radius * mean_edge_length(mesh);
    }
  }
  const auto& pos = mesh.positions;
  const auto& edges = topology.edges();
  const int ne = topology.num_edges();

  // Face areas and unit normals (zero for zero-area faces).
  std::vector<Vec3> fnormal(nf);
  std::vector<double> farea(nf);
  for (int fi = 0; fi < nf; ++fi) {
    const Face& f = mesh.faces[fi];
    const Vec3 c = (pos[f[1]] - pos[f[0]]).cross(pos[f[2]] - pos[f[0]]);
    const double cn = c.norm();
    const bool ok = cn > 0.0 && std::isfinite(cn);
    fnormal[fi] = ok ? Vec3(c / cn) : Vec3::Zero();
    farea[fi] = ok ? 0.5 * cn : 0.0;
  }

  // Per edge: the signed dihedral angle, and whether the edge has one at all (two faces, both
  // of non-zero area).
  struct EdgeTerm {
    double beta = 0.0;
    bool has_angle = false;
  };
  std::vector<EdgeTerm> eterm(ne);
  parallel_for(ne, options.threads, 8192, [&](int begin, int end) {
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

  CurvatureField field;
  field.vertices.resize(nv);
  const int pool_nv = ball ? nv : 0;
  detail::WorkspacePool<BallWorkspace> pool(
      [pool_nv] { return std::make_unique<BallWorkspace>(pool_nv); });

  parallel_for(nv, options.threads, 1024, [&](int begin, int end) {
    std::unique_ptr<BallWorkspace> ws;
    if (ball) ws = pool.acquire();
    for (int v = begin; v < end; ++v) {
      VertexCurvature& out = field.vertices[v];
      if (!topology.is_referenced(v)) {
        out.status = VertexStatus::unreferenced;
        continue;
      }
      const Vec3& n_in = normals[v];
      const double nn = n_in.norm();
      if (!(nn > 0.5) || !std::isfinite(nn)) {
        out.status = VertexStatus::degenerate;
        continue;
      }
      const Vec3 n = n_in / nn;
      const Vec3& c = pos[v];

      Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
      double area = 0.0;
      int angled = 0;
      const auto add_edge = [&](int ei, double weight) {
        const EdgeTerm& t = eterm[ei];
        if (!t.has_angle || !(weight > 0.0)) return;
        const Vec3 d = pos[edges[ei].v1] - pos[edges[ei].v0];
        // beta |e intersect B| e_hat e_hat^T with e_hat = d / |d|.
        T.noalias() += (t.beta * weight / d.squaredNorm()) * (d * d.transpose());
        ++angled;
      };

      if (!ball) {
        for (int ei : topology.vertex_edges(v)) {
          const Edge& e = edges[ei];
          add_edge(ei, (pos[e.v1] - pos[e.v0]).norm());
        }
        for (int fi : topology.vertex_faces(v)) {
          const Face& f = mesh.faces[fi];
          // A face repeating an index has no area and no opposite edge (its edge index is -1
          // when the repeat is away from v).
          if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
          const int corner = f[0] == v ? 0 : f[1] == v ? 1 : 2;
          const int ei = topology.face_edges(fi)[corner];
          const Edge& e = edges[ei];
          add_edge(ei, 0.5 * (pos[e.v1] - pos[e.v0]).norm());
          area += farea[fi];
        }
      } else {
        ws->ball.gather(mesh, topology, v, 2.0 * radius, ws->reached);
        for (const Neighbor& nb : ws->reached) ws->in_ball[nb.index] = 1;
        for (const Neighbor& nb : ws->reached) {
          const int w = nb.index;
          const auto nbrs = topology.vertex_neighbors(w);
          const auto eds = topology.vertex_edges(w);
          for (size_t i = 0; i < nbrs.size(); ++i) {
            const int o = nbrs[i];
            if (ws->in_ball[o] && o < w) continue;  // counted from o
            const Edge& e = edges[eds[i]];
            add_edge(eds[i], clipped_length(pos[e.v0], pos[e.v1], c, radius));
          }
          if (options.ball_area == NormalCycleBallArea::faces) {
            for (int fi : topology.vertex_faces(w)) {
              const Face& f = mesh.faces[fi];
              int first = -1;  // the face is counted from its smallest reached vertex
              for (int k = 0; k < 3; ++k)
                if (ws->in_ball[f[k]] && (first < 0 || f[k] < first)) first = f[k];
              if (first != w || farea[fi] <= 0.0) continue;
              area += clipped_triangle_area(pos[f[0]], pos[f[1]], pos[f[2]], c, radius);
            }
          }
        }
        for (const Neighbor& nb : ws->reached) ws->in_ball[nb.index] = 0;
        if (options.ball_area == NormalCycleBallArea::disc) area = std::numbers::pi * radius * radius;
      }

      out.normal = n;
      if (!(area > 0.0) || !std::isfinite(area)) {
        out.status = VertexStatus::degenerate;
        continue;
      }
      if (angled == 0) {
        out.status = VertexStatus::too_few_samples;
        continue;
      }
      T /= area;
      if (!T.allFinite()) {
        out.status = VertexStatus::degenerate;
        continue;
      }

      Vec3 normal = n;
      if (options.tensor_normal) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(T);
        if (es.info() == Eigen::Success) {
          int m = 0;
          for (int k = 1; k < 3; ++k)
            if (std::abs(es.eigenvectors().col(k).dot(n)) > std::abs(es.eigenvectors().col(m).dot(n)))
              m = k;
          const double lm = es.eigenvalues()(m);
          const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
          double gap = scale;
          for (int k = 0; k < 3; ++k)
            if (k != m) gap = std::min(gap, std::abs(es.eigenvalues()(k) - lm));
          // Trust the eigenvector only when its eigenvalue is separated from the other two.
          if (scale > 0.0 && gap > 1e-2 * scale) {
            normal = es.eigenvectors().col(m);
            if (normal.dot(n) < 0.0) normal = -normal;
            normal.normalize();
          }
        }
      }
      Vec3 u, w;
      tangent_frame(normal, u, w);
      const double e = u.dot(T * u), f = u.dot(T * w), g = w.dot(T * w);
      // Swapped directions: rotate the tangential tensor by 90 degrees.
      set_principal_from_tensor(g, -f, e, u, w, normal, out);
      out.status = VertexStatus::ok;
    }
    if (ws) pool.release(std::move(ws));
  }, options.progress);
  return field;
}

}  // namespace curv
