#include "curv/estimators/rusinkiewicz.h"

#include "curv/core/areas.h"
#include "curv/core/error.h"
#include "curv/core/tensor_frames.h"
#include "curv/core/huge_pages.h"
#include "curv/estimators/robust_solve.h"

#include <Eigen/Dense>

#include <cmath>

namespace curv {

namespace {

struct FaceFrame {
  Vec3 t, b;
  bool valid = false;
};

// Orthonormal frame of face f: t along the edge opposite corner 0, b = n x t.
FaceFrame face_frame(const Surface& mesh, const Face& f) {
  FaceFrame fr;
  const Vec3 e0 = mesh.positions[f[2]] - mesh.positions[f[1]];
  const Vec3 e1 = mesh.positions[f[0]] - mesh.positions[f[2]];
  const Vec3 n = e0.cross(e1);
  const double nn = n.norm(), l0 = e0.norm();
  if (!(nn > 0.0) || !(l0 > 0.0) || !std::isfinite(nn)) return fr;
  fr.t = e0 / l0;
  fr.b = (n / nn).cross(fr.t);
  fr.valid = true;
  return fr;
}

// Face frames prepared for projection (prepare_frame), for the per-vertex passes: a vertex's
// neighbours, processed next to it, share its faces, so a direct-mapped table indexed by the face
// index's low bits computes most frames once instead of once per corner. The frames are the same
// function of the positions either way (only the time depends on the hits).
class FaceFrameCache {
 public:
  explicit FaceFrameCache(const Surface& mesh) : mesh_(mesh), slots_(kSlots) {}
  const PreparedFrame& frame(int fi) {
    Slot& s = slots_[static_cast<size_t>(fi) & (kSlots - 1)];
    if (s.face != fi) {
      const FaceFrame fr = face_frame(mesh_, mesh_.faces[fi]);
      s.frame = prepare_frame(fr.t, fr.b);
      s.face = fi;
    }
    return s.frame;
  }

 private:
  // 8192 slots (~850 KB): the faces of two rings of a 1M-vertex regular torus (~4000) fit.
  static constexpr size_t kSlots = 8192;
  struct Slot {
    int face = -1;
    PreparedFrame frame;
  };
  const Surface& mesh_;
  std::vector<Slot> slots_;
};

// Vertices per chunk of the per-vertex passes: large enough that the face frame cache's start-up
// is cheap against its hits.
constexpr int kVertexChunk = 16384;

// Edge i of face f runs from corner i+1 to corner i+2 (it is opposite corner i).
inline int corner_from(int i) { return (i + 1) % 3; }
inline int corner_to(int i) { return (i + 2) % 3; }

}  // namespace

CurvatureField rusinkiewicz_curvature(const Surface& mesh, const MeshTopology& topology,
                                      const std::vector<Vec3>& normals,
                                      const RusinkiewiczOptions& options) {
  if (!mesh.is_mesh()) throw UsageError("rusinkiewicz needs a triangle mesh, not a point cloud");
  if (normals.size() != mesh.positions.size())
    throw UsageError("rusinkiewicz: one normal per vertex is required");
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  const auto corners = corner_areas(mesh);
  const auto areas = vertex_areas(mesh, corners);

  // Face frames are recomputed where needed (the same function of the positions: the same
  // values) instead of being kept: 48 bytes per face.
  using detail::resize_huge;
  // With derivatives the face tensors are kept in the first three entries of a Tensor3 per face,
  // which step 3 then overwrites with the face derivative tensors (the face tensors are not read
  // any more by then): one face-sized array instead of two. The `curv` process never returns
  // freed heap memory, so a second array would not even reuse the first one's place.
  const bool two_passes = options.derivatives;
  std::vector<Tensor2> face_tensor;
  std::vector<Tensor3> face_buffer;
  if (two_passes) resize_huge(face_buffer, static_cast<size_t>(nf));
  else resize_huge(face_tensor, static_cast<size_t>(nf));
  std::vector<unsigned char> face_ok(nf, 0);
  auto progress_part = [&](double lo, double hi) -> ProgressFn {
    if (!options.progress) return {};
    return [&, lo, hi](double x) { options.progress(lo + (hi - lo) * x); };
  };
  const double pass = two_passes ? 0.25 : 0.5;

  // 1. Per-face shape operator from the normal differences along the three edges.
  parallel_for(nf, options.threads, 4096, [&](int begin, int end) {
    for (int fi = begin; fi < end; ++fi) {
      const Face& f = mesh.faces[fi];
      if (corners[fi][0] + corners[fi][1] + corners[fi][2] <= 0.0) continue;
      FaceFrame fr = face_frame(mesh, f);
      if (!fr.valid) continue;
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      Eigen::Vector3d atb = Eigen::Vector3d::Zero();
      for (int i = 0; i < 3; ++i) {
        const Vec3 e = mesh.positions[f[corner_to(i)]] - mesh.positions[f[corner_from(i)]];
        const Vec3 dn = normals[f[corner_to(i)]] - normals[f[corner_from(i)]];
        const double u = e.dot(fr.t), v = e.dot(fr.b);
        const double du = dn.dot(fr.t), dv = dn.dot(fr.b);
        // Rows [u v 0] . (e f g) = du and [0 u v] . (e f g) = dv.
        ata(0, 0) += u * u;
        ata(0, 1) += u * v;
        ata(1, 1) += u * u + v * v;
        ata(1, 2) += u * v;
        ata(2, 2) += v * v;
        atb(0) += u * du;
        atb(1) += v * du + u * dv;
        atb(2) += v * dv;
      }
      ata(1, 0) = ata(0, 1);
      ata(2, 1) = ata(1, 2);
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
      if (ldlt.info() != Eigen::Success || !robust_detail::rcond_above(ldlt, ata.trace(), 1e-12))
        continue;
      const Eigen::Vector3d x = ldlt.solve(atb);
      if (!x.allFinite()) continue;
      if (two_passes) face_buffer[fi] = {x(0), x(1), x(2), 0.0};
      else face_tensor[fi] = {x(0), x(1), x(2)};
      face_ok[fi] = 1;
    }
  }, progress_part(0.0, pass));

  // 2. Vertex tensors: face tensors in the vertex frame, weighted by corner area / vertex area.
  CurvatureField field;
  resize_huge(field.vertices, static_cast<size_t>(nv));
  field.has_derivatives = options.derivatives;
  // Vertex tensors are kept only for the derivative passes; their frames are recomputed there
  // (the same function of the same normal: the same values) instead of being kept: 48 bytes per
  // vertex.
  std::vector<Tensor2> vertex_tensor;
  if (options.derivatives) resize_huge(vertex_tensor, static_cast<size_t>(nv));
  parallel_for(nv, options.threads, kVertexChunk, [&](int begin, int end) {
    FaceFrameCache face_frames(mesh);
    for (int v = begin; v < end; ++v) {
      VertexCurvature& out = field.vertices[v];
      Vec3 fu, fv;
      Tensor2 tv;
      const Vec3& n = normals[v];
      if (!topology.is_referenced(v)) {
        out.status = VertexStatus::unreferenced;
        continue;
      }
      const double nn = n.norm();
      if (!(std::abs(nn - 1.0) < 1e-6)) {
        out.status = VertexStatus::degenerate;
        continue;
      }
      tangent_frame(n, fu, fv);
      const PreparedFrame vertex_frame = prepare_frame(fu, fv);
      Tensor2 sum;
      double weight = 0.0;
      for (int fi : topology.vertex_faces(v)) {
        if (!face_ok[fi]) continue;
        const Face& f = mesh.faces[fi];
        const int corner = f[0] == v ? 0 : f[1] == v ? 1 : 2;
        const double w = corners[fi][corner];
        const Tensor2 ft = two_passes ? Tensor2{face_buffer[fi][0], face_buffer[fi][1], face_buffer[fi][2]}
                                      : face_tensor[fi];
        const Tensor2 t = project_tensor(ft, face_frames.frame(fi), vertex_frame);
        sum.e += w * t.e;
        sum.f += w * t.f;
        sum.g += w * t.g;
        weight += w;
      }
      if (!(weight > 0.0) || !(areas[v] > 0.0)) {
        out.status = VertexStatus::too_few_samples;
        out.normal = n;
        continue;
      }
      tv = {sum.e / weight, sum.f / weight, sum.g / weight};
      set_principal_from_tensor(tv.e, tv.f, tv.g, fu, fv, n, out);
      out.status = VertexStatus::ok;
      if (options.derivatives) vertex_tensor[v] = tv;
    }
  }, progress_part(pass, 2 * pass));
  if (!options.derivatives) return field;

  // 3. Derivative tensor per face from the differences of the vertex tensors along the edges.
  std::vector<Tensor3>& face_dcurv = face_buffer;  // read only where dface_ok
  std::vector<unsigned char> dface_ok(nf, 0);
  parallel_for(nf, options.threads, 4096, [&](int begin, int end) {
    for (int fi = begin; fi < end; ++fi) {
      if (!face_ok[fi]) continue;
      const Face& f = mesh.faces[fi];
      bool usable = true;
      for (int i = 0; i < 3; ++i) usable = usable && status_has_estimate(field.vertices[f[i]].status);
      if (!usable) continue;
      const FaceFrame fr = face_frame(mesh, f);
      const PreparedFrame face = prepare_frame(fr.t, fr.b);
      Tensor2 local[3];
      for (int i = 0; i < 3; ++i) {
        Vec3 fu, fv;
        tangent_frame(normals[f[i]], fu, fv);
        local[i] = project_tensor(vertex_tensor[f[i]], prepare_frame(fu, fv), face);
      }
      Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
      Eigen::Vector4d atb = Eigen::Vector4d::Zero();
      for (int i = 0; i < 3; ++i) {
        const Vec3 e = mesh.positions[f[corner_to(i)]] - mesh.positions[f[corner_from(i)]];
        const Tensor2& a = local[corner_to(i)];
        const Tensor2& b = local[corner_from(i)];
        const double u = e.dot(fr.t), v = e.dot(fr.b);
        const double de = a.e - b.e, df = a.f - b.f, dg = a.g - b.g;
        // Rows [u v 0 0], [0 u v 0], [0 0 u v] against (de, df, dg).
        const Eigen::Vector4d r0(u, v, 0, 0), r1(0, u, v, 0), r2(0, 0, u, v);
        ata += r0 * r0.transpose() + r1 * r1.transpose() + r2 * r2.transpose();
        atb += de * r0 + df * r1 + dg * r2;
      }
      const Eigen::LDLT<Eigen::Matrix4d> ldlt(ata);
      if (ldlt.info() != Eigen::Success || !robust_detail::rcond_above(ldlt, ata.trace(), 1e-12))
        continue;
      const Eigen::Vector4d x = ldlt.solve(atb);
      if (!x.allFinite()) continue;
      face_dcurv[fi] = {x(0), x(1), x(2), x(3)};
      dface_ok[fi] = 1;
    }
  }, progress_part(0.5, 0.75));

  // 4. Vertex derivative tensors, re-expressed in the principal frame (d1, d2).
  parallel_for(nv, options.threads, kVertexChunk, [&](int begin, int end) {
    FaceFrameCache face_frames(mesh);
    for (int v = begin; v < end; ++v) {
      VertexCurvature& out = field.vertices[v];
      if (!status_has_estimate(out.status)) continue;
      Vec3 fu, fv;
      tangent_frame(normals[v], fu, fv);
      const PreparedFrame vertex_frame = prepare_frame(fu, fv);
      Tensor3 sum{0, 0, 0, 0};
      double weight = 0.0;
      for (int fi : topology.vertex_faces(v)) {
        if (!dface_ok[fi]) continue;
        const Face& f = mesh.faces[fi];
        const int corner = f[0] == v ? 0 : f[1] == v ? 1 : 2;
        const double w = corners[fi][corner];
        const Tensor3 c = project_tensor(face_dcurv[fi], face_frames.frame(fi), vertex_frame);
        for (int k = 0; k < 4; ++k) sum[k] += w * c[k];
        weight += w;
      }
      if (!(weight > 0.0)) continue;  // derivative left at zero: no usable face around
      for (auto& s : sum) s /= weight;
      out.dcurv = rotate_tensor(sum, out.d1.dot(fu), out.d1.dot(fv));
    }
  }, progress_part(0.75, 1.0));
  return field;
}

}  // namespace curv
