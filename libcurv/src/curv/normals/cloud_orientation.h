#pragma once
// Private to libcurv: the reader's check of a point cloud's given normals. A cloud whose normals
// are partly reversed (a scanner or an earlier tool's unoriented PCA) gives every normal-based
// estimate the wrong sign where they flip; the reader finds the normals that disagree with their
// neighbours and, unless told not to, reverses them.
#include "curv/core/surface.h"

namespace curv::detail {

struct CloudOrientationResult {
  int disagreeing = 0;  //!< given normals their trusted neighbours oppose (see below)
  int flipped = 0;      //!< of those, the ones reversed (all of them when fixing, else 0)
};

//! Finds the given normals of `cloud` that point against their neighbours' and reverses them.
//! - An edge of the symmetric 8-nearest-neighbour graph is trusted when its two normals are
//!   within 60 degrees of parallel or antiparallel (|n_i . n_j| >= 0.5) and each point lies
//!   within about 14 degrees of the other's tangent plane (|d . n| <= 0.25 |d|): a neighbour
//!   across a thin sheet, along the normal, is not trusted.
//! - A normal is reversed when more of its trusted neighbours oppose it (n_i . n_j < 0) than
//!   agree with it, point by point in a fixed (Morton) order until none is: scattered reversed
//!   normals are outvoted by their neighbours, while no decision travels beyond a point's
//!   neighbours, so a thin sheet keeps its two opposite sides and a whole region reversed
//!   consistently is left as it is (the PCA normals' spanning-tree orientation is the tool for
//!   that).
//! With `fix` false only counts. Zero or non-finite normals are left alone. Deterministic.
CloudOrientationResult orient_cloud_normals(Surface& cloud, bool fix);

}  // namespace curv::detail
