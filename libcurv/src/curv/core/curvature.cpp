// The curvature conventions of curvature.h: status names and counts, the tangent frame, the
// principal curvatures and directions of a 2x2 tensor.
#include "curv/core/curvature.h"

#include <cmath>
#include <utility>

namespace curv {

std::string_view status_name(VertexStatus status) {
  switch (status) {
    case VertexStatus::ok: return "ok";
    case VertexStatus::not_converged: return "not_converged";
    case VertexStatus::unreferenced: return "unreferenced";
    case VertexStatus::too_few_samples: return "too_few_samples";
    case VertexStatus::ill_conditioned: return "ill_conditioned";
    case VertexStatus::degenerate: return "degenerate";
    case VertexStatus::truncated: return "truncated";
  }
  return "unknown";
}

std::array<int, kVertexStatusCount> CurvatureField::status_counts() const {
  std::array<int, kVertexStatusCount> counts{};
  for (const auto& v : vertices) ++counts[static_cast<int>(v.status)];
  return counts;
}

void tangent_frame(const Vec3& n, Vec3& u, Vec3& v) {
  // Project out the coordinate axis least aligned with n: well conditioned for every n.
  int axis = 0;
  if (std::abs(n.y()) < std::abs(n[axis])) axis = 1;
  if (std::abs(n.z()) < std::abs(n[axis])) axis = 2;
  const Vec3 e = Vec3::Unit(axis);
  u = (e - e.dot(n) * n).normalized();
  v = n.cross(u);
}

void set_principal_from_tensor(double e, double f, double g, const Vec3& u, const Vec3& v,
                               const Vec3& normal, VertexCurvature& out) {
  // Closed-form symmetric 2x2 eigen-decomposition (Jacobi rotation), accurate when f ~ 0.
  double c = 1.0, s = 0.0;
  if (f != 0.0) {
    const double tau = (g - e) / (2.0 * f);
    const double t = (tau >= 0 ? 1.0 : -1.0) / (std::abs(tau) + std::sqrt(1.0 + tau * tau));
    c = 1.0 / std::sqrt(1.0 + t * t);
    s = t * c;
  }
  const double t = (f != 0.0) ? s / c : 0.0;
  double ka = e - t * f;  // eigenvalue for direction c u - s v
  double kb = g + t * f;  // eigenvalue for direction s u + c v
  Vec3 da = c * u - s * v;
  Vec3 db = s * u + c * v;
  if (ka < kb) {
    std::swap(ka, kb);
    std::swap(da, db);
  }
  out.k1 = ka;
  out.k2 = kb;
  out.d1 = da;
  out.d2 = normal.cross(da);  // right-handed: cross(d1, d2) = n
  out.normal = normal;
}

}  // namespace curv
