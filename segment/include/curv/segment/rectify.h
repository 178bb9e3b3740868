#pragma once
//! \file
//! Boundary rectification along principal directions (step 6 of segment.h). On CAD parts a
//! border between two regions follows a curvature line of the curved side (a fillet meets a plane
//! along a ruling, its minimum-curvature direction; it meets a corner along a cross-section, its
//! maximum-curvature direction). For each triangle on a non-sharp border between regions A and B:
//! the curved side is the one whose mean descriptor is more anisotropic (k1 - k2); its principal
//! directions around the triangle give two candidate lines, and the one closer to the local border
//! direction is traced as a straightest geodesic (Polthier & Schmies 1998: unfold across each
//! edge) for `trace_length` mean edge lengths both ways from the triangle's centroid. The
//! triangle takes whichever of A and B covers more of the traced line, so the faces between the
//! traced line and a jagged border are re-assigned. Jacobi sweeps: every decision reads the
//! labels of the previous sweep, so the result does not depend on the order or the thread count.
#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/export.h"

#include <Eigen/Core>

#include <vector>

namespace curv::segment {

struct RectifyOptions {
  double trace_length = 5.0;  //!< half-length of the traced line, in mean edge lengths
  int iterations = 3;         //!< Jacobi sweeps
  //! A border is rectified only when the curved side's mean descriptor anisotropy (k1 - k2 in
  //! descriptor units, 0..2) reaches this: below it principal directions are noise.
  double min_anisotropy = 0.3;
};

//! Rectifies `labels` (per triangle) in place; returns the number of triangle moves.
//! `sharp_edge` per topology edge (borders across sharp edges are never moved, traces stop at
//! them); `reliable_vertex` marks the vertices whose principal directions may be used;
//! `label_descriptor[l]` is the mean descriptor of label l (segment.h).
//! \throw UsageError if sizes do not match.
CURV_API int rectify_boundaries(const Surface& mesh, const MeshTopology& topology,
                                const CurvatureField& curvature,
                                const std::vector<unsigned char>& sharp_edge,
                                const std::vector<unsigned char>& reliable_vertex,
                                const std::vector<Eigen::Vector2d>& label_descriptor,
                                std::vector<int>& labels, const RectifyOptions& options = {},
                                int threads = 0);

}  // namespace curv::segment
