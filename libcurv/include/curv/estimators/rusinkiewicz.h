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
#include "curv/core/topology.h"
#include "curv/estimators/run.h"
#include "curv/export.h"

#include <vector>

namespace curv {

//! Curvature at every vertex of a triangle mesh from the given unit vertex normals (outward).
//! Vertices without faces get `unreferenced`; a zero normal gives `degenerate`; vertices whose
//! incident faces are all degenerate get `too_few_samples`. The method has no parameters of its
//! own; with `run.derivatives` it also fits the curvature derivative tensor (a, b, c, d).
//! \throw UsageError if `mesh` is a point cloud or the normals' count differs from the vertices'.
CURV_API CurvatureField rusinkiewicz_curvature(const Surface& mesh, const MeshTopology& topology,
                                               const std::vector<Vec3>& normals,
                                               const RunOptions& run = {});

}  // namespace curv
