#pragma once
//! \file
//! Rusinkiewicz (2004), "Estimating curvatures and their derivatives on triangle meshes":
//! per face, a least-squares fit of the symmetric 2x2 shape operator to the normal differences
//! along its three edges; face tensors rotated into each vertex frame and averaged with the
//! Voronoi (mixed) area weights of Meyer et al. 2002; the derivative tensor fitted the same way to
//! the differences of the vertex tensors. Double precision throughout, full symmetric 3x3 / 4x4
//! normal equations (the reference implementation's solver bias of ~7% on a clean torus does not
//! arise), k1 >= k2 signed (the reference orders by magnitude).
#include "curv/core/curvature.h"
#include "curv/core/parallel.h"
#include "curv/core/topology.h"
#include "curv/export.h"

#include <vector>

namespace curv {

struct RusinkiewiczOptions {
  bool derivatives = false;  //!< also fit the curvature derivative tensor (a, b, c, d)
  int threads = 0;           //!< 0: all cores; results do not depend on it
  ProgressFn progress;
};

//! Curvature at every vertex of a triangle mesh from the given unit vertex normals (outward).
//! Vertices without faces get `unreferenced`; a zero normal gives `degenerate`; vertices whose
//! incident faces are all degenerate get `too_few_samples`.
//! \throw UsageError if `mesh` is a point cloud or the normals' count differs from the vertices'.
CURV_API CurvatureField rusinkiewicz_curvature(const Surface& mesh, const MeshTopology& topology,
                                               const std::vector<Vec3>& normals,
                                               const RusinkiewiczOptions& options = {});

}  // namespace curv
