#pragma once
// Private to the robust estimator (robust.cpp): the wide normal step. A re-estimation pass fits
// each point over region_scale spacings; its normals are then re-estimated once more over a ball
// of radius R_c chosen per point from that fit (RobustOptions::wide_region_scale and after): a
// weighted least-squares quadratic regression of the pass's normals on the tangent position,
//   n_p ~ a + B (x, y) + C (x^2, xy, y^2)  (components in c's frame, (x, y) = tangent part of p -
//   c),
// whose intercept a, normalised, is the new n_c, with the kernel weight (1 - (d / R)^2)^2 of the
// Euclidean distance d = |p - c|. Points whose normal opposes n_c are left out, and the ball stops
// where the surface bends: it reaches no point p farther than d(c, p) + R_p, so a crease, a fillet
// or a tight bend (where the pass's fit chose a small R_p) bounds the balls of the points beside
// it. The inputs are the passes' M-estimates; a Geman-McLure reweighting of the regression on top
// measured no more accurate on the irregular torus and helicoid and cost 11% of the time on the
// 1M-vertex torus.
//
// Why: a region of a fixed number of spacings sees a fixed number of samples whose normal noise,
// under noise proportional to the edge length, is a fixed angle; the curvature error it leaves is
// that angle over the region's radius, and it grows as the sampling gets finer (docs/results.md:
// irregular helicoid with 2% noise, 32K -> 128K vertices: 0.030 -> 0.048). A ball fixed in size
// relative to the surface (radii of curvature, noise over curvature) averages ever more normals.
// The quadratic term makes the intercept free of the normal field's second-order variation on a
// symmetric ball, where a plain mean of the normals is biased by it.
//
// Cost is bounded: the ball is queried in a subsample of the points (level L holds each point with
// probability 2^-L, nested, chosen by a hash of its index), the coarsest level that still leaves
// about 80-160 points, so a ball of 24 spacings costs about what one of 6 does. Balls below 1.5
// pass radii keep the pass's normal; between 1.5 and 3 the two are blended (continuity).
//
// Deterministic: the same result for any thread count (each point reads only the inputs; the
// subsample depends on the point indices only).
#include "curv/core/surface.h"

#include <vector>

namespace curv::detail {

struct WideNormalsInput {
  const std::vector<Vec3>* positions = nullptr;
  //! The unit normals to re-estimate (the pass's); zero where unknown.
  const std::vector<Vec3>* normals = nullptr;
  //! Per point, the ball's radius R; 0 where the pass's fit failed (the point is then neither
  //! re-estimated nor used).
  const std::vector<float>* radius = nullptr;
  //! Per point, the mean distance to its 6 nearest other points.
  const std::vector<double>* spacing = nullptr;
  double region_scale = 3.0;  //!< the passes' radius in spacings
  int threads = 0;
};

//! The re-estimated normals into `out` (resized to the point count; must not be *in.normals).
//! A point keeps its normal where its ball is at most 1.5 pass radii, holds fewer than 16 usable
//! points, or its regression is singular.
void wide_normals(const WideNormalsInput& in, std::vector<Vec3>& out);

}  // namespace curv::detail
