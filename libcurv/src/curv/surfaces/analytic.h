#pragma once
//! \file
//! The analytic surfaces behind generate_surface (private to curv/surfaces): exact
//! position, outward normal, principal curvatures and directions at a parameter point, a curve
//! through the point with a given tangent (for finite differences of the curvatures along the
//! surface), and the distances to open boundaries and creases used by the `interior` flag.
#include "curv/surfaces/ground_truth.h"

#include <limits>
#include <memory>

namespace curv::detail {

//! Parameter of a point: (u, v, 0) for parametric surfaces, the point itself for implicit ones.
using Param = Eigen::Vector3d;

// Dimensions of the surfaces (ground_truth.h documents them).
inline constexpr double kTorusR = 4.0, kTorusr = 1.0;
inline constexpr double kEllipsoidA = 1.5, kEllipsoidB = 1.0, kEllipsoidC = 0.75;
inline constexpr double kCylinderHalfHeight = 2.0;  //!< cylinder: z in [-2, 2], radius 1
inline constexpr double kHelicoidPitch = 0.5;       //!< helicoid c: (u cos v, u sin v, c v)
inline constexpr double kBumpSigma = 0.25;
//! cylinder-cone: profile arc length s; s in [-2, 0] is the cylinder of radius 1 (z = s), s >= 0
//! the cone rho(s) = 1 - s sin(alpha), z(s) = s cos(alpha), alpha = 45 degrees (apex at z = 1),
//! cut at radius 0.2 (z = 0.8).
inline constexpr double kConeSinAlpha = 0.70710678118654752440;
inline constexpr double kConeTopRadius = 0.2;
inline constexpr double kConeSMax = (1.0 - kConeTopRadius) / kConeSinAlpha;
inline constexpr double kConeSMin = -2.0;

//! box: half extents; rounded box: the same outer box, edges rounded to this radius.
inline const Vec3 kBoxHalf{1.0, 0.75, 0.5};
inline constexpr double kRoundRadius = 0.25;

//! Radius of the neighbourhood of an isolated umbilic in which has_dcurv is false.
inline constexpr double kUmbilicRadius = 0.05;
//! Step (surface length) of the 5-point central differences of the principal curvatures.
inline constexpr double kDerivativeStep = 2e-4;

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct SurfacePoint {
  Vec3 position = Vec3::Zero(), normal = Vec3::Zero(), d1 = Vec3::Zero(), d2 = Vec3::Zero();
  double k1 = 0, k2 = 0;
};

class AnalyticModel {
 public:
  virtual ~AnalyticModel() = default;
  virtual Vec3 position(const Param& q) const = 0;
  //! Exact geometry at q, in the conventions of curvature.h.
  virtual SurfacePoint evaluate(const Param& q) const = 0;
  //! The parameter at time t of a smooth curve on the surface through q with unit velocity
  //! `tangent` at t = 0 (a tangent vector at q).
  virtual Param step(const Param& q, const Vec3& tangent, double t) const = 0;
  //! The parameter-space vector from `from` to `to`, the shorter way round periodic parameters
  //! (the torus's two angles, the cylinders' theta): to - from where there are none.
  virtual Param chart_offset(const Param& from, const Param& to) const { return to - from; }
  //! The parameter of the surface point that a parameter-space point q next to the surface
  //! stands for: q itself where every parameter is a surface point (parametric surfaces, and the
  //! boxes' points of one side plane), the radial projection onto the ellipsoid.
  virtual Param on_surface(const Param& q) const { return q; }
  //! Area element |X_u x X_v| of the parametrisation (parametric surfaces; 1 for implicit ones).
  virtual double area_element(const Param&) const { return 1.0; }
  //! Lower bound of the distance along the surface to the open boundary (infinity when closed).
  //! It is also a lower bound of the Euclidean distance to every boundary point.
  virtual double boundary_distance(const Param&) const { return kInfinity; }
  //! Distance to a crease or to a seam where the curvature jumps (infinity when there is none).
  virtual double crease_distance(const Param&) const { return kInfinity; }
  //! False within kUmbilicRadius of an isolated umbilic, where the principal curvatures are not
  //! differentiable.
  virtual bool derivative_defined(const Param&) const { return true; }
  //! The derivative tensor vanishes identically (the sphere: every point is umbilic, but the
  //! second fundamental form is parallel, so C = 0 in every frame).
  virtual bool zero_derivative() const { return false; }
};

std::unique_ptr<AnalyticModel> make_model(AnalyticSurface surface);

//! The rounded box's point nearest to a point of the sharp box (the rounded box's parameter).
Vec3 round_box_point(const Vec3& box_point);
//! Piece of the rounded box a point of it lies on (the ids of GeneratedSurface::face_region).
int rounded_box_piece(const Vec3& p);

//! Truth at q: curvatures, frame, and the derivative tensor by 5-point central differences of
//! k1 and k2 along d1 and d2 when `want_derivative` and the model allows it. `interior` is left
//! true (the caller sets it).
TruthVertex truth_at(const AnalyticModel& model, const Param& q, bool want_derivative);

// Helicoid and cone conformal coordinates (used for Delaunay triangulations).
//! w(t) = integral of r / (R + r cos t) from 0 to t, for t in [-pi, pi).
double torus_conformal(double t);
//! Period of torus_conformal: 2 pi r / sqrt(R^2 - r^2).
double torus_conformal_period();
//! w(s) for the cylinder-cone profile: s for s <= 0, -ln(1 - s sin a) / sin a for s > 0.
double cone_conformal(double s);
//! Radius of the cylinder-cone at profile parameter s.
double cone_radius(double s);

}  // namespace curv::detail
