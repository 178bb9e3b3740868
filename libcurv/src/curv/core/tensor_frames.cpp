#include "curv/core/tensor_frames.h"

#include <Eigen/Geometry>

#include <cmath>

namespace curv {

void rotate_frame(Vec3& u, Vec3& v, const Vec3& new_normal) {
  const Vec3 old_normal = u.cross(v);
  const double ndot = old_normal.dot(new_normal);
  if (ndot <= -1.0 + 1e-12) {
    // Opposite normals: a half turn about u keeps u and flips v.
    v = -v;
    return;
  }
  // Smallest rotation taking old_normal to new_normal, applied to both axes.
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(old_normal, new_normal);
  u = q * u;
  v = q * v;
}

PreparedFrame prepare_frame(const Vec3& u, const Vec3& v) {
  PreparedFrame f;
  f.u = u;
  f.v = v;
  f.normal = u.cross(v);
  f.unit_normal = f.normal.normalized();
  return f;
}

namespace {
struct Coeffs {
  double u1, v1, u2, v2;
};

// rotate_frame(from.u, from.v, to.normal) with the normals' normalisations (the first two steps of
// Eigen's Quaternion::setFromTwoVectors) taken from the prepared frames; the rest of that function
// is repeated operation for operation, and its rare nearly-opposite branch is the call itself.
void rotate_prepared(const PreparedFrame& from, const PreparedFrame& to, Vec3& u, Vec3& v) {
  u = from.u;
  v = from.v;
  const double ndot = from.normal.dot(to.normal);
  if (ndot <= -1.0 + 1e-12) {
    v = -v;
    return;
  }
  const Vec3& v0 = from.unit_normal;
  const Vec3& v1 = to.unit_normal;
  const double c = v1.dot(v0);
  Eigen::Quaterniond q;
  if (c < -1.0 + Eigen::NumTraits<double>::dummy_precision()) {
    q = Eigen::Quaterniond::FromTwoVectors(from.normal, to.normal);
  } else {
    const Vec3 axis = v0.cross(v1);
    const double s = std::sqrt((1.0 + c) * 2.0);
    const double invs = 1.0 / s;
    q.vec() = axis * invs;
    q.w() = s * 0.5;
  }
  u = q * u;
  v = q * v;
}

Coeffs frame_coeffs(const PreparedFrame& from, const PreparedFrame& to) {
  Vec3 ru, rv;
  rotate_prepared(from, to, ru, rv);
  return {to.u.dot(ru), to.u.dot(rv), to.v.dot(ru), to.v.dot(rv)};
}

Coeffs frame_coeffs(const Vec3& old_u, const Vec3& old_v, const Vec3& new_u, const Vec3& new_v) {
  Vec3 ru = old_u, rv = old_v;
  rotate_frame(ru, rv, new_u.cross(new_v));
  return {new_u.dot(ru), new_u.dot(rv), new_v.dot(ru), new_v.dot(rv)};
}

Tensor2 transform2(const Tensor2& t, double u1, double v1, double u2, double v2) {
  return {t.e * u1 * u1 + 2.0 * t.f * u1 * v1 + t.g * v1 * v1,
          t.e * u1 * u2 + t.f * (u1 * v2 + u2 * v1) + t.g * v1 * v2,
          t.e * u2 * u2 + 2.0 * t.f * u2 * v2 + t.g * v2 * v2};
}
}  // namespace

Tensor2 project_tensor(const Tensor2& t, const Vec3& old_u, const Vec3& old_v, const Vec3& new_u,
                       const Vec3& new_v) {
  const auto [u1, v1, u2, v2] = frame_coeffs(old_u, old_v, new_u, new_v);
  return transform2(t, u1, v1, u2, v2);
}

Tensor2 project_tensor(const Tensor2& t, const PreparedFrame& from, const PreparedFrame& to) {
  const auto [u1, v1, u2, v2] = frame_coeffs(from, to);
  return transform2(t, u1, v1, u2, v2);
}

namespace {
// New components of a symmetric 3-tensor whose new axes have old coordinates (u1, v1), (u2, v2).
Tensor3 transform3(const Tensor3& c, double u1, double v1, double u2, double v2) {
  return {c[0] * u1 * u1 * u1 + 3.0 * c[1] * u1 * u1 * v1 + 3.0 * c[2] * u1 * v1 * v1 +
              c[3] * v1 * v1 * v1,
          c[0] * u1 * u1 * u2 + c[1] * (u1 * u1 * v2 + 2.0 * u2 * u1 * v1) +
              c[2] * (u2 * v1 * v1 + 2.0 * u1 * v1 * v2) + c[3] * v1 * v1 * v2,
          c[0] * u1 * u2 * u2 + c[1] * (u2 * u2 * v1 + 2.0 * u1 * u2 * v2) +
              c[2] * (u1 * v2 * v2 + 2.0 * u2 * v2 * v1) + c[3] * v1 * v2 * v2,
          c[0] * u2 * u2 * u2 + 3.0 * c[1] * u2 * u2 * v2 + 3.0 * c[2] * u2 * v2 * v2 +
              c[3] * v2 * v2 * v2};
}
}  // namespace

Tensor3 project_tensor(const Tensor3& c, const Vec3& old_u, const Vec3& old_v, const Vec3& new_u,
                       const Vec3& new_v) {
  const auto [u1, v1, u2, v2] = frame_coeffs(old_u, old_v, new_u, new_v);
  return transform3(c, u1, v1, u2, v2);
}

Tensor3 project_tensor(const Tensor3& c, const PreparedFrame& from, const PreparedFrame& to) {
  const auto [u1, v1, u2, v2] = frame_coeffs(from, to);
  return transform3(c, u1, v1, u2, v2);
}

Tensor3 rotate_tensor(const Tensor3& c, double cu, double cv) {
  return transform3(c, cu, cv, -cv, cu);
}

}  // namespace curv
