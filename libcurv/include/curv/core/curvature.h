#pragma once
//! \file
//! The per-vertex curvature result every estimator returns, and its conventions.
//!
//! Conventions (docs/algorithms.md, section "Conventions"; the same for every method):
//! - Normals point outward (consistent with the faces' counter-clockwise winding on meshes;
//! oriented
//!   normals on point clouds). The shape operator S satisfies dn = S dp.
//! - Principal curvatures are signed and ordered k1 >= k2 (not by magnitude). A sphere of radius R
//!   with outward normals has k1 = k2 = +1/R: convex is positive.
//! - d1 and d2 are unit tangent directions of k1 and k2, and (d1, d2, normal) is right-handed:
//!   cross(d1, d2) = normal. On a torus (R = 4, r = 1) at the outer equator k1 = 1 along the tube
//!   circle and k2 = 0.2 along the big circle; on the inner equator k2 = -1/3.
//! - The curvature derivative tensor C is the symmetric 2x2x2 tensor of derivatives of the second
//!   fundamental form in the (d1, d2) frame; (a, b, c, d) = (C111, C112, C122, C222), so that for
//!   w = u d1 + v d2, C(w, w, w) = a u^3 + 3 b u^2 v + 3 c u v^2 + d v^3.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace curv {

//! What happened at one vertex. Anything but `ok` and `not_converged` means k1, k2, d1, d2 are
//! set to 0 / an arbitrary tangent frame and must not be used.
enum class VertexStatus : std::uint8_t {
  ok = 0,           //!< estimate valid
  not_converged,    //!< robust IRLS hit its iteration cap; estimate valid but flagged
  unreferenced,     //!< mesh vertex used by no face
  too_few_samples,  //!< not enough neighbours or samples to fit the tensor
  ill_conditioned,  //!< the fit's normal equations were (near) singular
  degenerate,       //!< zero normal, zero-area neighbourhood or non-finite input around the vertex
  truncated,        //!< the neighbourhood was cut at its size bound (a hub's fan, a far outlier);
                    //!< estimate valid but flagged
};
inline constexpr int kVertexStatusCount = 7;

//! Stable lowercase names used in CSV files and summaries ("ok", "too_few_samples", ...).
CURV_API std::string_view status_name(VertexStatus status);
//! Whether k1, k2, d1, d2 of a vertex with this status are meaningful.
inline bool status_has_estimate(VertexStatus s) {
  return s == VertexStatus::ok || s == VertexStatus::not_converged || s == VertexStatus::truncated;
}

struct VertexCurvature {
  double k1 = 0.0, k2 = 0.0;  //!< k1 >= k2, signed
  Vec3 d1 = Vec3::Zero(), d2 = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  //!< the normal the estimate was made with (unit, outward)
  std::array<double, 4> dcurv{0.0, 0.0, 0.0, 0.0};  //!< (a, b, c, d) when derivatives were asked
  VertexStatus status = VertexStatus::ok;

  double mean() const { return 0.5 * (k1 + k2); }
  double gaussian() const { return k1 * k2; }
};

//! Optional per-vertex diagnostics of iterative estimators (empty vectors when not requested).
struct Diagnostics {
  std::vector<int> iterations;      //!< IRLS iterations
  std::vector<double> sigma;        //!< final scale estimate
  std::vector<double> mean_weight;  //!< mean final weight of the samples containing the vertex
  std::vector<int> samples;         //!< number of samples used
};

struct CURV_API CurvatureField {
  std::vector<VertexCurvature> vertices;
  bool has_derivatives = false;
  Diagnostics diagnostics;
  //! Per vertex, the standard errors of (k1, k2) from the final weighted fit, where the method
  //! estimates them (robust, robust-edge; see robust.h); empty otherwise. Zero where the vertex
  //! has no estimate. Single precision: 8 bytes a vertex (the figures hold 2-3 digits).
  std::vector<std::array<float, 2>> standard_error;

  int size() const { return static_cast<int>(vertices.size()); }
  //! Number of vertices with each status, indexed by the enum's value.
  std::array<int, kVertexStatusCount> status_counts() const;
};

//! Builds (k1, k2, d1, d2) from a symmetric 2x2 tensor [[e, f], [f, g]] expressed in the
//! orthonormal tangent frame (u, v) of `normal`: eigen-decomposes it, orders k1 >= k2, and makes
//! (d1, d2, normal) right-handed.
CURV_API void set_principal_from_tensor(double e, double f, double g, const Vec3& u, const Vec3& v,
                                        const Vec3& normal, VertexCurvature& out);

//! An orthonormal tangent frame (u, v) with cross(u, v) = n, for unit n; deterministic in n.
CURV_API void tangent_frame(const Vec3& n, Vec3& u, Vec3& v);

}  // namespace curv
