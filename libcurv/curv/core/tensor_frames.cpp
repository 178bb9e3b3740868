#include "curv/core/tensor_frames.h"

#include <Eigen/Geometry>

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

namespace {
struct Coeffs {
  double u1, v1, u2, v2;
};
Coeffs frame_coeffs(const Vec3& old_u, const Vec3& old_v, const Vec3& new_u, const Vec3& new_v) {
  Vec3 ru = old_u, rv = old_v;
  rotate_frame(ru, rv, new_u.cross(new_v));
  return {new_u.dot(ru), new_u.dot(rv), new_v.dot(ru), new_v.dot(rv)};
}
}  // namespace

Tensor2 project_tensor(const Tensor2& t, const Vec3& old_u, const Vec3& old_v, const Vec3& new_u,
                       const Vec3& new_v) {
  const auto [u1, v1, u2, v2] = frame_coeffs(old_u, old_v, new_u, new_v);
  return {t.e * u1 * u1 + 2.0 * t.f * u1 * v1 + t.g * v1 * v1,
          t.e * u1 * u2 + t.f * (u1 * v2 + u2 * v1) + t.g * v1 * v2,
          t.e * u2 * u2 + 2.0 * t.f * u2 * v2 + t.g * v2 * v2};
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

Tensor3 rotate_tensor(const Tensor3& c, double cu, double cv) { return transform3(c, cu, cv, -cv, cu); }

}  // namespace curv
