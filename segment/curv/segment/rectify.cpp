#include "curv/segment/rectify.h"

#include "curv/core/error.h"
#include "curv/core/parallel.h"
#include "curv/normals/normals.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace curv::segment {

namespace {

struct Geometry {
  const Surface& mesh;
  const MeshTopology& topo;
  const std::vector<unsigned char>& sharp;
  std::vector<Vec3> normal;
  std::vector<Vec3> centroid;

  //! The face across edge e from face f, or -1 when e is sharp, a boundary or non-manifold.
  int across(int e, int f) const {
    const Edge& ed = topo.edges()[e];
    if (ed.face_count != 2 || sharp[e]) return -1;
    return ed.f0 == f ? ed.f1 : ed.f0;
  }
};

//! Walks a straightest geodesic from point p in face f along the unit in-plane direction d for
//! `length`, calling visit(face, length inside it). Stops at sharp or boundary edges.
template <typename Visit>
void trace(const Geometry& g, int f, Vec3 p, Vec3 d, double length, Visit&& visit) {
  int entry = -1;
  for (int step = 0; step < 100000 && length > 0.0; ++step) {
    const Face& fv = g.mesh.faces[f];
    const Vec3& n = g.normal[f];
    int exit_corner = -1;
    double t_exit = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const int e = g.topo.face_edges(f)[i];
      if (e < 0 || e == entry) continue;
      const Vec3& X = g.mesh.positions[fv[(i + 1) % 3]];
      const Vec3& Y = g.mesh.positions[fv[(i + 2) % 3]];
      const Vec3 E = Y - X;
      const double den = d.cross(E).dot(n);
      if (std::abs(den) <= 1e-14 * E.norm()) continue;  // parallel to the edge
      const double t = (X - p).cross(E).dot(n) / den;
      const double s = (X - p).cross(d).dot(n) / den;
      if (t <= 0.0 || s < -1e-9 || s > 1.0 + 1e-9) continue;
      if (t < t_exit) {
        t_exit = t;
        exit_corner = i;
      }
    }
    if (exit_corner < 0) return;
    if (t_exit >= length) {
      visit(f, length);
      return;
    }
    visit(f, t_exit);
    length -= t_exit;
    p += t_exit * d;
    const int e = g.topo.face_edges(f)[exit_corner];
    const int h = g.across(e, f);
    if (h < 0) return;
    // Unfold the direction across the edge: keep its components along the edge and across it.
    const Vec3& X = g.mesh.positions[fv[(exit_corner + 1) % 3]];
    const Vec3& Y = g.mesh.positions[fv[(exit_corner + 2) % 3]];
    const Vec3 ehat = (Y - X).normalized();
    Vec3 m_f = ehat.cross(n);
    if (m_f.dot(g.mesh.positions[fv[exit_corner]] - X) > 0.0) m_f = -m_f;  // out of f
    const Face& hv = g.mesh.faces[h];
    int opposite = hv[0];
    for (int k = 0; k < 3; ++k)
      if (hv[k] != fv[(exit_corner + 1) % 3] && hv[k] != fv[(exit_corner + 2) % 3]) opposite = hv[k];
    Vec3 m_h = ehat.cross(g.normal[h]);
    if (m_h.dot(g.mesh.positions[opposite] - X) < 0.0) m_h = -m_h;  // into h
    const double along = d.dot(ehat), cross = d.dot(m_f);
    Vec3 nd = along * ehat + std::max(cross, 0.0) * m_h;
    if (nd.squaredNorm() < 1e-24) return;
    d = nd.normalized();
    f = h;
    entry = e;
    if (g.normal[f].squaredNorm() == 0.0) return;
  }
}

//! Unit principal eigenvector of a symmetric 3x3 tensor.
Vec3 main_axis(const Eigen::Matrix3d& t) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(t);
  return es.eigenvectors().col(2);
}

}  // namespace

int rectify_boundaries(const Surface& mesh, const MeshTopology& topology, const CurvatureField& curvature,
                       const std::vector<unsigned char>& sharp_edge,
                       const std::vector<unsigned char>& reliable_vertex,
                       const std::vector<Eigen::Vector2d>& label_descriptor, std::vector<int>& labels,
                       const RectifyOptions& options, int threads) {
  const int nf = mesh.num_faces();
  if (static_cast<int>(labels.size()) != nf || curvature.size() != mesh.num_vertices() ||
      static_cast<int>(reliable_vertex.size()) != mesh.num_vertices() ||
      static_cast<int>(sharp_edge.size()) != topology.num_edges())
    throw UsageError("rectify_boundaries: sizes do not match the mesh");
  for (int l : labels)
    if (l < 0 || l >= static_cast<int>(label_descriptor.size()))
      throw UsageError("rectify_boundaries: a label has no descriptor");
  if (options.iterations <= 0 || nf == 0) return 0;

  Geometry g{mesh, topology, sharp_edge, face_normals(mesh), {}};
  g.centroid.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const Face& fv = mesh.faces[f];
    g.centroid[f] = (mesh.positions[fv[0]] + mesh.positions[fv[1]] + mesh.positions[fv[2]]) / 3.0;
  }
  double edge_sum = 0.0;
  for (const Edge& e : topology.edges()) edge_sum += (mesh.positions[e.v0] - mesh.positions[e.v1]).norm();
  const double h = topology.num_edges() > 0 ? edge_sum / topology.num_edges() : 0.0;
  const double trace_len = options.trace_length * h;
  if (!(trace_len > 0.0)) return 0;

  auto anisotropy = [&](int l) { return label_descriptor[l].x() - label_descriptor[l].y(); };
  auto edge_length = [&](int e) {
    const Edge& ed = topology.edges()[e];
    return (mesh.positions[ed.v0] - mesh.positions[ed.v1]).norm();
  };

  int moves = 0;
  std::vector<int> next(labels);
  for (int it = 0; it < options.iterations; ++it) {
    parallel_for(nf, threads, 1024, [&](int begin, int end) {
      std::vector<int> ring;
      for (int f = begin; f < end; ++f) {
        next[f] = labels[f];
        const int a = labels[f];
        if (g.normal[f].squaredNorm() == 0.0) continue;
        // The other region: across f's longest non-sharp border edge.
        int b = -1;
        double best_len = 0.0;
        for (int i = 0; i < 3; ++i) {
          const int e = topology.face_edges(f)[i];
          if (e < 0) continue;
          const int o = g.across(e, f);
          if (o < 0 || labels[o] == a) continue;
          const double len = edge_length(e);
          if (len > best_len || (len == best_len && labels[o] < b)) {
            best_len = len;
            b = labels[o];
          }
        }
        if (b < 0) continue;
        const int c = anisotropy(b) > anisotropy(a) ? b : a;
        if (anisotropy(c) < options.min_anisotropy) continue;

        // Faces around f (sharing a vertex).
        ring.clear();
        for (int k = 0; k < 3; ++k)
          for (int o : topology.vertex_faces(mesh.faces[f][k])) ring.push_back(o);
        std::sort(ring.begin(), ring.end());
        ring.erase(std::unique(ring.begin(), ring.end()), ring.end());

        const Vec3& n = g.normal[f];
        Eigen::Matrix3d t1 = Eigen::Matrix3d::Zero(), t2 = Eigen::Matrix3d::Zero(),
                        tb = Eigen::Matrix3d::Zero();
        int used = 0;
        for (int o : ring) {
          if (labels[o] == c) {
            for (int k = 0; k < 3; ++k) {
              const int v = mesh.faces[o][k];
              if (!reliable_vertex[v]) continue;
              const VertexCurvature& vc = curvature.vertices[v];
              const Vec3 p1 = vc.d1 - vc.d1.dot(n) * n, p2 = vc.d2 - vc.d2.dot(n) * n;
              t1 += p1 * p1.transpose();
              t2 += p2 * p2.transpose();
              ++used;
            }
          }
          // Border edges between a and b around f: the local border direction.
          if (labels[o] != a && labels[o] != b) continue;
          for (int i = 0; i < 3; ++i) {
            const int e = topology.face_edges(o)[i];
            if (e < 0) continue;
            const int q = g.across(e, o);
            if (q < 0 || q < o) continue;  // each edge once
            if (!((labels[o] == a && labels[q] == b) || (labels[o] == b && labels[q] == a))) continue;
            const Edge& ed = topology.edges()[e];
            Vec3 dir = mesh.positions[ed.v1] - mesh.positions[ed.v0];
            dir -= dir.dot(n) * n;
            tb += dir * dir.transpose();  // length-weighted (|dir|^2 / |dir|)
          }
        }
        if (used == 0 || tb.trace() <= 0.0) continue;
        const Vec3 border = main_axis(tb);
        const Vec3 e1 = main_axis(t1), e2 = main_axis(t2);
        Vec3 dir = std::abs(e1.dot(border)) >= std::abs(e2.dot(border)) ? e1 : e2;
        dir -= dir.dot(n) * n;
        if (dir.squaredNorm() < 1e-12) continue;
        dir.normalize();

        double wa = 0.0, wb = 0.0;
        auto visit = [&](int face, double len) {
          if (labels[face] == a) wa += len;
          else if (labels[face] == b) wb += len;
        };
        trace(g, f, g.centroid[f], dir, trace_len, visit);
        trace(g, f, g.centroid[f], -dir, trace_len, visit);
        if (wb > wa) next[f] = b;
      }
    });
    int changed = 0;
    for (int f = 0; f < nf; ++f)
      if (next[f] != labels[f]) ++changed;
    if (changed == 0) break;
    moves += changed;
    labels.swap(next);
  }
  return moves;
}

}  // namespace curv::segment
