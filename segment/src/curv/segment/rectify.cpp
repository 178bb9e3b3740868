#include "curv/segment/rectify.h"

#include "curv/core/error.h"
#include "curv/core/parallel.h"
#include "curv/segment/mesh_geometry.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace curv::segment {

namespace {

using detail::MeshGeometry;

//! Walks a straightest geodesic from point p in face f along the unit in-plane direction d for
//! `length`, calling visit(face, length inside it). Stops at sharp or boundary edges.
template <typename Visit>
void trace(const MeshGeometry& g, int f, Vec3 p, Vec3 d, double length, Visit&& visit) {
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
      if (hv[k] != fv[(exit_corner + 1) % 3] && hv[k] != fv[(exit_corner + 2) % 3])
        opposite = hv[k];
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

//! What one sweep reads: the labels of the previous sweep and the fixed inputs.
struct SweepInput {
  const MeshGeometry& g;
  const CurvatureField& curvature;
  const std::vector<unsigned char>& reliable;
  const std::vector<Eigen::Vector2d>& label_descriptor;
  const std::vector<int>& labels;
  const RectifyOptions& options;
  double trace_len;

  //! Anisotropy k1 - k2 of a label's mean descriptor: how well its principal directions are
  //! defined.
  double anisotropy(int l) const { return label_descriptor[l].x() - label_descriptor[l].y(); }
};

//! The region across f's longest non-sharp border edge (ties: the smaller label), or -1 when f
//! is not on a non-sharp border of its region a.
int other_side(const SweepInput& in, int f, int a) {
  int b = -1;
  double best_len = 0.0;
  for (int i = 0; i < 3; ++i) {
    const int e = in.g.topo.face_edges(f)[i];
    if (e < 0) continue;
    const int o = in.g.across(e, f);
    if (o < 0 || in.labels[o] == a) continue;
    const double len = in.g.edge_length[e];
    if (len > best_len || (len == best_len && in.labels[o] < b)) {
      best_len = len;
      b = in.labels[o];
    }
  }
  return b;
}

//! The direction to trace from f on the border between a and b, whose curved side is c: of c's
//! two principal directions over the faces around f (sharing a vertex with it, `ring` is their
//! scratch list), the one nearer the local border direction (the main axis of the a-b border
//! edges around f), in f's plane. False when there is no such direction (no reliable vertex of c
//! around f, no border edge, or a direction normal to f).
bool trace_direction(const SweepInput& in, int f, int a, int b, int c, std::vector<int>& ring,
                     Vec3& dir) {
  const MeshGeometry& g = in.g;
  ring.clear();
  for (int k = 0; k < 3; ++k)
    for (int o : g.topo.vertex_faces(g.mesh.faces[f][k])) ring.push_back(o);
  std::sort(ring.begin(), ring.end());
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());

  const Vec3& n = g.normal[f];
  Eigen::Matrix3d t1 = Eigen::Matrix3d::Zero(), t2 = Eigen::Matrix3d::Zero(),
                  tb = Eigen::Matrix3d::Zero();
  int used = 0;
  for (int o : ring) {
    if (in.labels[o] == c) {
      for (int k = 0; k < 3; ++k) {
        const int v = g.mesh.faces[o][k];
        if (!in.reliable[v]) continue;
        const VertexCurvature& vc = in.curvature.vertices[v];
        const Vec3 p1 = vc.d1 - vc.d1.dot(n) * n, p2 = vc.d2 - vc.d2.dot(n) * n;
        t1 += p1 * p1.transpose();
        t2 += p2 * p2.transpose();
        ++used;
      }
    }
    // Border edges between a and b around f: the local border direction.
    if (in.labels[o] != a && in.labels[o] != b) continue;
    for (int i = 0; i < 3; ++i) {
      const int e = g.topo.face_edges(o)[i];
      if (e < 0) continue;
      const int q = g.across(e, o);
      if (q < 0 || q < o) continue;  // each edge once
      if (!((in.labels[o] == a && in.labels[q] == b) || (in.labels[o] == b && in.labels[q] == a)))
        continue;
      const Edge& ed = g.topo.edges()[e];
      Vec3 d = g.mesh.positions[ed.v1] - g.mesh.positions[ed.v0];
      d -= d.dot(n) * n;
      tb += d * d.transpose();  // length-weighted (|d|^2 / |d|)
    }
  }
  if (used == 0 || tb.trace() <= 0.0) return false;
  const Vec3 border = main_axis(tb);
  const Vec3 e1 = main_axis(t1), e2 = main_axis(t2);
  dir = std::abs(e1.dot(border)) >= std::abs(e2.dot(border)) ? e1 : e2;
  dir -= dir.dot(n) * n;
  if (dir.squaredNorm() < 1e-12) return false;
  dir.normalize();
  return true;
}

//! The label of face f after one sweep: b when the curvature line traced through f's centroid
//! runs longer through the other region b than through f's own region a, else a.
int rectified_label(const SweepInput& in, int f, std::vector<int>& ring) {
  const MeshGeometry& g = in.g;
  const int a = in.labels[f];
  if (g.normal[f].squaredNorm() == 0.0) return a;
  const int b = other_side(in, f, a);
  if (b < 0) return a;
  const int c = in.anisotropy(b) > in.anisotropy(a) ? b : a;
  if (in.anisotropy(c) < in.options.min_anisotropy) return a;
  Vec3 dir;
  if (!trace_direction(in, f, a, b, c, ring, dir)) return a;
  double wa = 0.0, wb = 0.0;
  auto visit = [&](int face, double len) {
    if (in.labels[face] == a)
      wa += len;
    else if (in.labels[face] == b)
      wb += len;
  };
  trace(g, f, g.centroid[f], dir, in.trace_len, visit);
  trace(g, f, g.centroid[f], -dir, in.trace_len, visit);
  return wb > wa ? b : a;
}

void check_arguments(const Surface& mesh, const MeshTopology& topology,
                     const CurvatureField& curvature, const std::vector<unsigned char>& sharp_edge,
                     const std::vector<unsigned char>& reliable_vertex,
                     const std::vector<Eigen::Vector2d>& label_descriptor,
                     const std::vector<int>& labels) {
  if (static_cast<int>(labels.size()) != mesh.num_faces() ||
      curvature.size() != mesh.num_vertices() ||
      static_cast<int>(reliable_vertex.size()) != mesh.num_vertices() ||
      static_cast<int>(sharp_edge.size()) != topology.num_edges())
    throw UsageError("rectify_boundaries: sizes do not match the mesh");
  for (int l : labels)
    if (l < 0 || l >= static_cast<int>(label_descriptor.size()))
      throw UsageError("rectify_boundaries: a label has no descriptor");
}

//! The sweeps, on arguments already checked.
int rectify(const MeshGeometry& g, const CurvatureField& curvature,
            const std::vector<unsigned char>& reliable_vertex,
            const std::vector<Eigen::Vector2d>& label_descriptor, std::vector<int>& labels,
            const RectifyOptions& options, int threads) {
  const int nf = g.mesh.num_faces();
  if (options.iterations <= 0 || nf == 0) return 0;
  double edge_sum = 0.0;
  for (double l : g.edge_length) edge_sum += l;
  const double h = g.topo.num_edges() > 0 ? edge_sum / g.topo.num_edges() : 0.0;
  const double trace_len = options.trace_length * h;
  if (!(trace_len > 0.0)) return 0;

  // Jacobi sweeps: every face reads `labels` and writes `next`.
  const SweepInput in{g, curvature, reliable_vertex, label_descriptor, labels, options, trace_len};
  int moves = 0;
  std::vector<int> next(labels);
  for (int it = 0; it < options.iterations; ++it) {
    parallel_for(nf, threads, 1024, [&](int begin, int end) {
      std::vector<int> ring;
      for (int f = begin; f < end; ++f) next[f] = rectified_label(in, f, ring);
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

}  // namespace

}  // namespace curv::segment

namespace curv::detail {

int rectify_boundaries(const MeshGeometry& geometry, const CurvatureField& curvature,
                       const std::vector<unsigned char>& reliable_vertex,
                       const std::vector<Eigen::Vector2d>& label_descriptor,
                       std::vector<int>& labels, const segment::RectifyOptions& options,
                       int threads) {
  segment::check_arguments(geometry.mesh, geometry.topo, curvature, geometry.sharp, reliable_vertex,
                           label_descriptor, labels);
  return segment::rectify(geometry, curvature, reliable_vertex, label_descriptor, labels, options,
                          threads);
}

}  // namespace curv::detail

namespace curv::segment {

int rectify_boundaries(const Surface& mesh, const MeshTopology& topology,
                       const CurvatureField& curvature,
                       const std::vector<unsigned char>& sharp_edge,
                       const std::vector<unsigned char>& reliable_vertex,
                       const std::vector<Eigen::Vector2d>& label_descriptor,
                       std::vector<int>& labels, const RectifyOptions& options, int threads) {
  check_arguments(mesh, topology, curvature, sharp_edge, reliable_vertex, label_descriptor, labels);
  if (options.iterations <= 0 || mesh.num_faces() == 0) return 0;  // before building the geometry
  const MeshGeometry g(mesh, topology, sharp_edge);
  return rectify(g, curvature, reliable_vertex, label_descriptor, labels, options, threads);
}

}  // namespace curv::segment
