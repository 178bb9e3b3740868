#include "curv/estimators/rusinkiewicz.h"

#include "curv/core/areas.h"
#include "curv/core/error.h"
#include "curv/core/huge_page_hint.h"
#include "curv/core/progress.h"
#include "curv/core/tensor_frames.h"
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

// Corner of vertex v in face f.
inline int corner_of(const Face& f, int v) { return f[0] == v ? 0 : f[1] == v ? 1 : 2; }

//! What every step reads.
struct Input {
  const Surface& mesh;
  const MeshTopology& topology;
  const std::vector<Vec3>& normals;
  const std::vector<std::array<double, 3>>& corners;  //!< Voronoi (mixed) area of each corner
  int threads;
};

//! The face tensors (e, f, g) of step 1, each in its face's frame. With derivatives they are kept
//! in the first three entries of a Tensor3 per face, which step 3 then overwrites with the face
//! derivative tensors (the face tensors are not read any more by then): one face-sized array
//! instead of two, for a lower peak.
class FaceTensors {
 public:
  FaceTensors(int nf, bool shared_with_derivatives) : shared_(shared_with_derivatives) {
    if (shared_)
      detail::resize_huge(buffer_, static_cast<size_t>(nf));
    else
      detail::resize_huge(tensor_, static_cast<size_t>(nf));
  }
  void set(int fi, const Eigen::Vector3d& x) {
    if (shared_)
      buffer_[fi] = {x(0), x(1), x(2), 0.0};
    else
      tensor_[fi] = {x(0), x(1), x(2)};
  }
  Tensor2 operator[](int fi) const {
    return shared_ ? Tensor2{buffer_[fi][0], buffer_[fi][1], buffer_[fi][2]} : tensor_[fi];
  }
  //! The per-face array step 3 takes over for the derivative tensors (with derivatives only).
  std::vector<Tensor3>& derivative_storage() { return buffer_; }

 private:
  bool shared_;
  std::vector<Tensor2> tensor_;
  std::vector<Tensor3> buffer_;
};

//! Step 1 for one face: the least-squares shape operator (e, f, g) in the face frame from the
//! normal differences along the three edges. False where the face or the fit is degenerate.
bool fit_face_tensor(const Input& in, const Face& f, Eigen::Vector3d& x) {
  const FaceFrame fr = face_frame(in.mesh, f);
  if (!fr.valid) return false;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = in.mesh.positions[f[corner_to(i)]] - in.mesh.positions[f[corner_from(i)]];
    const Vec3 dn = in.normals[f[corner_to(i)]] - in.normals[f[corner_from(i)]];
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
  if (ldlt.info() != Eigen::Success || !detail::rcond_above(ldlt, ata.trace(), 1e-12)) return false;
  x = ldlt.solve(atb);
  return x.allFinite();
}

//! Step 1, per face: the shape operator of every face with positive area (face_ok marks them).
void compute_face_curvatures(const Input& in, FaceTensors& face_tensor,
                             std::vector<unsigned char>& face_ok, const ProgressFn& progress) {
  parallel_for(
      in.mesh.num_faces(), in.threads, 4096,
      [&](int begin, int end) {
        for (int fi = begin; fi < end; ++fi) {
          const std::array<double, 3>& c = in.corners[fi];
          if (c[0] + c[1] + c[2] <= 0.0) continue;
          Eigen::Vector3d x;
          if (!fit_face_tensor(in, in.mesh.faces[fi], x)) continue;
          face_tensor.set(fi, x);
          face_ok[fi] = 1;
        }
      },
      progress);
}

//! Step 2 for one vertex: the tensors of its usable faces re-expressed in the vertex frame and
//! averaged with corner-area weights, then principal curvatures and directions. Sets out's
//! status (and its estimate where it is ok); `tv` gets the mean tensor when it is ok.
void vertex_curvature(const Input& in, const FaceTensors& face_tensor,
                      const std::vector<unsigned char>& face_ok, const std::vector<double>& areas,
                      int v, FaceFrameCache& face_frames, VertexCurvature& out, Tensor2& tv) {
  const Vec3& n = in.normals[v];
  if (!in.topology.is_referenced(v)) {
    out.status = VertexStatus::unreferenced;
    return;
  }
  const double nn = n.norm();
  if (!(std::abs(nn - 1.0) < 1e-6)) {
    out.status = VertexStatus::degenerate;
    return;
  }
  Vec3 fu, fv;
  tangent_frame(n, fu, fv);
  const PreparedFrame vertex_frame = prepare_frame(fu, fv);
  Tensor2 sum;
  double weight = 0.0;
  for (int fi : in.topology.vertex_faces(v)) {
    if (!face_ok[fi]) continue;
    const double w = in.corners[fi][corner_of(in.mesh.faces[fi], v)];
    const Tensor2 t = project_tensor(face_tensor[fi], face_frames.frame(fi), vertex_frame);
    sum.e += w * t.e;
    sum.f += w * t.f;
    sum.g += w * t.g;
    weight += w;
  }
  if (!(weight > 0.0) || !(areas[v] > 0.0)) {
    out.status = VertexStatus::too_few_samples;
    out.normal = n;
    return;
  }
  tv = {sum.e / weight, sum.f / weight, sum.g / weight};
  set_principal_from_tensor(tv.e, tv.f, tv.g, fu, fv, n, out);
  out.status = VertexStatus::ok;
}

//! Step 2, per vertex, into field.vertices; with derivatives the mean tensors go to
//! vertex_tensor (left at zero where the status is not ok).
void compute_vertex_curvatures(const Input& in, const FaceTensors& face_tensor,
                               const std::vector<unsigned char>& face_ok,
                               const std::vector<double>& areas, CurvatureField& field,
                               std::vector<Tensor2>& vertex_tensor, const ProgressFn& progress) {
  const bool keep = field.has_derivatives;
  parallel_for(
      in.mesh.num_vertices(), in.threads, kVertexChunk,
      [&](int begin, int end) {
        FaceFrameCache face_frames(in.mesh);
        for (int v = begin; v < end; ++v) {
          VertexCurvature& out = field.vertices[v];
          Tensor2 tv;
          vertex_curvature(in, face_tensor, face_ok, areas, v, face_frames, out, tv);
          if (keep && out.status == VertexStatus::ok) vertex_tensor[v] = tv;
        }
      },
      progress);
}

//! Step 3 for one face whose three vertices have an estimate: the derivative tensor (a, b, c, d)
//! in the face frame, fitted to the differences of the vertex tensors (re-expressed in the face
//! frame) along the three edges. False where the fit is degenerate.
bool fit_face_derivative(const Input& in, const std::vector<Tensor2>& vertex_tensor, const Face& f,
                         Tensor3& dcurv) {
  const FaceFrame fr = face_frame(in.mesh, f);
  const PreparedFrame face = prepare_frame(fr.t, fr.b);
  Tensor2 local[3];
  for (int i = 0; i < 3; ++i) {
    Vec3 fu, fv;
    tangent_frame(in.normals[f[i]], fu, fv);
    local[i] = project_tensor(vertex_tensor[f[i]], prepare_frame(fu, fv), face);
  }
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = in.mesh.positions[f[corner_to(i)]] - in.mesh.positions[f[corner_from(i)]];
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
  if (ldlt.info() != Eigen::Success || !detail::rcond_above(ldlt, ata.trace(), 1e-12)) return false;
  const Eigen::Vector4d x = ldlt.solve(atb);
  if (!x.allFinite()) return false;
  dcurv = {x(0), x(1), x(2), x(3)};
  return true;
}

//! Step 3, per face: the derivative tensor of every face of step 1 whose vertices all have an
//! estimate (dface_ok marks them).
void compute_face_derivatives(const Input& in, const CurvatureField& field,
                              const std::vector<unsigned char>& face_ok,
                              const std::vector<Tensor2>& vertex_tensor,
                              std::vector<Tensor3>& face_dcurv,
                              std::vector<unsigned char>& dface_ok, const ProgressFn& progress) {
  parallel_for(
      in.mesh.num_faces(), in.threads, 4096,
      [&](int begin, int end) {
        for (int fi = begin; fi < end; ++fi) {
          if (!face_ok[fi]) continue;
          const Face& f = in.mesh.faces[fi];
          bool usable = true;
          for (int i = 0; i < 3; ++i)
            usable = usable && status_has_estimate(field.vertices[f[i]].status);
          if (!usable) continue;
          if (fit_face_derivative(in, vertex_tensor, f, face_dcurv[fi])) dface_ok[fi] = 1;
        }
      },
      progress);
}

//! Step 4, per vertex with an estimate: the derivative tensors of its faces re-expressed in the
//! vertex frame, averaged with corner-area weights, then rotated into the principal frame
//! (d1, d2). Left at zero where no face around has one.
void compute_vertex_derivatives(const Input& in, const std::vector<Tensor3>& face_dcurv,
                                const std::vector<unsigned char>& dface_ok, CurvatureField& field,
                                const ProgressFn& progress) {
  parallel_for(
      in.mesh.num_vertices(), in.threads, kVertexChunk,
      [&](int begin, int end) {
        FaceFrameCache face_frames(in.mesh);
        for (int v = begin; v < end; ++v) {
          VertexCurvature& out = field.vertices[v];
          if (!status_has_estimate(out.status)) continue;
          Vec3 fu, fv;
          tangent_frame(in.normals[v], fu, fv);
          const PreparedFrame vertex_frame = prepare_frame(fu, fv);
          Tensor3 sum{0, 0, 0, 0};
          double weight = 0.0;
          for (int fi : in.topology.vertex_faces(v)) {
            if (!dface_ok[fi]) continue;
            const double w = in.corners[fi][corner_of(in.mesh.faces[fi], v)];
            const Tensor3 c = project_tensor(face_dcurv[fi], face_frames.frame(fi), vertex_frame);
            for (int k = 0; k < 4; ++k) sum[k] += w * c[k];
            weight += w;
          }
          if (!(weight > 0.0)) continue;
          for (auto& s : sum) s /= weight;
          out.dcurv = rotate_tensor(sum, out.d1.dot(fu), out.d1.dot(fv));
        }
      },
      progress);
}

}  // namespace

// The stages of trimesh2's need_curvatures (1. per face, 2. per vertex) and need_dcurv (3. per
// face, 4. per vertex). Face frames are recomputed where needed (the same function of the
// positions: the same values) instead of being kept (48 bytes a face); so are the vertex frames
// of the derivative steps (48 bytes a vertex).
CurvatureField rusinkiewicz_curvature(const Surface& mesh, const MeshTopology& topology,
                                      const std::vector<Vec3>& normals, const RunOptions& run) {
  if (!mesh.is_mesh()) throw UsageError("rusinkiewicz needs a triangle mesh, not a point cloud");
  if (normals.size() != mesh.positions.size())
    throw UsageError("rusinkiewicz: one normal per vertex is required");
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  const auto corners = corner_areas(mesh);
  const auto areas = vertex_areas(mesh, corners);
  const Input in{mesh, topology, normals, corners, run.threads};
  auto progress_part = [&](double lo, double hi) {
    return detail::progress_part(run.progress, lo, hi);
  };
  const double pass = run.derivatives ? 0.25 : 0.5;

  FaceTensors face_tensor(nf, run.derivatives);
  std::vector<unsigned char> face_ok(nf, 0);
  compute_face_curvatures(in, face_tensor, face_ok, progress_part(0.0, pass));

  CurvatureField field;
  detail::resize_huge(field.vertices, static_cast<size_t>(nv));
  field.has_derivatives = run.derivatives;
  std::vector<Tensor2> vertex_tensor;  // kept only for the derivative steps
  if (run.derivatives) detail::resize_huge(vertex_tensor, static_cast<size_t>(nv));
  compute_vertex_curvatures(in, face_tensor, face_ok, areas, field, vertex_tensor,
                            progress_part(pass, 2 * pass));
  if (!run.derivatives) return field;

  std::vector<Tensor3>& face_dcurv = face_tensor.derivative_storage();  // read where dface_ok
  std::vector<unsigned char> dface_ok(nf, 0);
  compute_face_derivatives(in, field, face_ok, vertex_tensor, face_dcurv, dface_ok,
                           progress_part(0.5, 0.75));
  compute_vertex_derivatives(in, face_dcurv, dface_ok, field, progress_part(0.75, 1.0));
  return field;
}

}  // namespace curv
