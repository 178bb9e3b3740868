#pragma once
//! \file
//! The colour map of the curvature PLY (write_curvature_ply): mean curvature on a diverging map,
//! blue (concave) - white (flat) - red (convex), linear in each half and clamped symmetrically.
//! The renderer's maps (curv/render/colormap.h) quantise to the same colours.
#include "curv/core/curvature.h"
#include "curv/export.h"

#include <array>

namespace curv {

//! The RGB colour of a mean curvature h with the clamp value `limit` > 0.
CURV_API std::array<unsigned char, 3> diverging_color(double h, double limit);

//! The PLY's clamp: the 95th percentile of |mean curvature| over the vertices with an estimate.
CURV_API double robust_curvature_limit(const CurvatureField& field);

}  // namespace curv
