#pragma once
//! \file
//! Goldfeather & Interrante (2004), "A novel cubic-order algorithm for approximating
//! principal direction vectors": in the tangent frame (u, v, n) of each vertex c, a least-squares
//! fit of the height function
//!
//!     z = A/2 x^2 + B x y + C/2 y^2 + D x^3 + E x^2 y + F x y^2 + G y^3
//!
//! to the neighbours' local positions (x, y, z) and to their normals (n_x, n_y, n_z) in the same
//! frame, through the slopes dz/dx = -n_x / n_z and dz/dy = -n_y / n_z: three equations per
//! neighbour, seven unknowns, unweighted. The Weingarten matrix of the fitted graph at c gives the
//! shape operator S = -[[A, B], [B, C]] under outward normals (a sphere of radius R with outward
//! normal n curves away from n, z = -(x^2 + y^2) / 2R, so k = +1/R), and its cubic terms the
//! curvature derivative tensor, C = -grad [[A, B], [B, C]]: (C111, C112, C122, C222) =
//! -(6D, 2E, 2F, 6G) in (u, v), re-expressed in (d1, d2).
//!
//! Conditioning: x and y are divided by the neighbourhood's RMS tangential distance s and the
//! position equations by s, so every row is dimensionless and O(1); the result is then exactly
//! scale-covariant (the literal formulation mixes length and slope units in one least-squares
//! problem, so its relative weighting of positions and normals depends on the model's units).
//! The 7x7 normal equations are solved through their eigen-decomposition; a system whose smallest
//! eigenvalue is below 1e-10 times the largest (cond(A) > 1e5) gives `ill_conditioned`.
//!
//! Accuracy: the model cannot represent the quartic terms of the surface, so on clean meshes the
//! curvature carries an O(h^2) bias, an overestimate of about (1/2) sum x^4 / sum x^2 ~ 1.7 h^2
//! for a circle of unit curvature sampled every h over a two-ring: on the regular torus of 10K
//! vertices (tube sampled every 0.126) RMS k1 = 2.4e-2, k2 = 5.2e-4; a quarter of that at 40K.
//!
//! Neighbourhoods: the `rings`-ring (default two) on meshes, the `k` nearest points on clouds.
//! The sign of a neighbour normal does not matter (the slopes are ratios), so PCA normals with
//! an orientation flip are harmless; a neighbour normal nearly perpendicular to c's normal
//! (|n_z| < min_normal_z, or a zero normal) makes the slope unbounded: that neighbour keeps its
//! position equation and drops its two slope equations. When most neighbour normals disagree with
//! c's (the median |n_z| is below 0.5, i.e. c's normal is more than 60 degrees from most of its
//! neighbours'; seen with Max normals at near-coincident vertices of noisy irregular meshes), the
//! neighbourhood is not a graph over c's tangent plane and the vertex gets `degenerate`.
#include "curv/core/curvature.h"
#include "curv/core/topology.h"
#include "curv/estimators/run.h"
#include "curv/export.h"

#include <vector>

namespace curv {

struct CubicOptions {
  int rings = 2;  //!< mesh neighbourhood: vertices within this many edge hops (>= 1)
  int k = 20;     //!< point-cloud neighbourhood: this many nearest points (>= 3)
  //! Neighbours whose normal has |n_z| below this in c's frame (normal more than ~78 degrees from
  //! c's) contribute no slope equations. In [0, 1).
  double min_normal_z = 0.2;
};

//! Cubic-patch curvature at every vertex of a mesh or point of a cloud, from the given unit
//! outward normals (one per vertex; they define each local frame and the slope equations).
//! The result's normal is the given normal; k1 >= k2, (d1, d2, normal) right-handed. With
//! `run.derivatives`, also the derivative tensor from the cubic terms.
//! Statuses: `unreferenced` for mesh vertices without faces; `degenerate` for a zero or
//! non-finite normal, neighbours all at c's position along the tangent plane, or a normal at odds
//! with the neighbours' (see above);
//! `too_few_samples` with fewer than 3 neighbours or fewer than 7 equations;
//! `ill_conditioned` when the neighbours do not determine the seven coefficients; `truncated`
//! (estimate valid) where a mesh's rings hold more than 256 vertices (around a hub of a
//! fan-triangulated polygon) and the fit took the 256 nearest in hops.
//! \throw UsageError if the normals' count differs from the points', `topology` is null (or built
//! for another vertex count) for a mesh, rings < 1, k < 3, or min_normal_z is not in [0, 1).
CURV_API CurvatureField cubic_curvature(const Surface& surface, const MeshTopology* topology,
                                        const std::vector<Vec3>& normals,
                                        const CubicOptions& options = {},
                                        const RunOptions& run = {});

}  // namespace curv
