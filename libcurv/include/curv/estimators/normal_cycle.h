#pragma once
//! \file
//! Cohen-Steiner & Morvan (2003), "Restricted Delaunay triangulations and normal cycle":
//! the curvature measure of the polyhedral normal cycle over a region B around each vertex,
//!
//!     T = (1 / |B|) sum over edges e of beta(e) |e intersect B| e_hat e_hat^T,
//!
//! beta(e) the signed dihedral angle of e (the angle between the normals of its two faces,
//! positive on convex edges under outward normals, so a sphere of radius R gives +1/R), e_hat the
//! unit edge direction. T's two tangential eigenvalues are the principal curvatures with swapped
//! directions: the eigenvector of the larger one is the direction of the smaller curvature (on a
//! cylinder, the edges along the axis carry all the dihedral angle, while the curvature runs
//! around the circle). The convex/concave sign is kept (a torus's inner equator gets k2 < 0).
//!
//! Regions, one entry point each:
//! - the one-ring (normal_cycle_curvature, method `normal-cycle`): the edges of the faces incident
//!   to the vertex. The spokes (edges at the vertex)
//!   count with their full length, the outer edges (opposite the vertex, shared with faces outside
//!   the star) with half their length, and |B| is the area of the incident faces. The half weight
//!   keeps the density of edges per unit area right (1.5 edges per face in a triangulation): full
//!   outer edges overestimate every curvature by 4/3 and no outer edges underestimate it by 2/3
//!   (measured on the regular torus: k1 = 1.333 and 0.667); spokes at half length over a third of
//!   the star's area (the barycentric cell) converge too, a little less accurately (RMS k1 6.5e-4
//!   against 4.9e-4 on the 10K torus). On meshes with irregular local structure (the latitude
//!   ring stack of the regular sphere, random Delaunay meshes) the one-ring is exact only on
//!   average: it converges as a measure, not pointwise (errors up to 1/3 at the sphere's poles).
//! - a ball (normal_cycle_ball_curvature, method `normal-cycle-ball`): the part of the surface
//!   inside the Euclidean ball of radius r around the vertex,
//!   restricted to the vertices reached from it along edges within path length 2 r (so another
//!   sheet of the surface passing nearby is not picked up). Every edge incident to a reached vertex
//!   is clipped to the ball (|e intersect B| is the length of its segment inside the sphere of
//!   radius r); |B| is either pi r^2 or the area of the incident faces clipped to the ball
//!   (NormalCycleBallOptions::ball_area). Measured on the clean regular torus of 10K vertices,
//!   r = 2 x mean edge length: RMS (k1, k2) = (4.8e-2, 1.6e-2) with `faces`, (5.0e-2, 1.6e-2)
//!   with `disc`. The edge sum over a ball only a few edges wide carries a lattice bias (~5%)
//!   that does not shrink under refinement at a fixed radius-to-edge ratio, only with a larger
//!   ratio or a fixed absolute radius. Under noise the ball is far more stable than the one-ring
//!   (RMS 0.10 against 0.45 at 10% noise).
//!
//! The tangent plane: by default T is restricted to the tangent plane of the given vertex normal
//! (robust when two eigenvalues of T are close: on a cylinder T has rank one and its eigenvectors
//! in the plane (circle direction, normal) are arbitrary). With `tensor_normal`, the normal is
//! instead the eigenvector of T best aligned with the given normal, when its eigenvalue is
//! separated from the other two, as in the original method. Measured on the regular torus: the
//! same curvatures, but a mean normal error of 0.6 degrees against ~0 for Max's normals when
//! clean, 9.8 against 2.7 degrees at 10% noise; hence the default.
//!
//! Edges with one face (boundary) or more than two faces (non-manifold), or next to a zero-area
//! face, have no dihedral angle and contribute nothing: boundary vertices get an estimate, less
//! accurate.
#include "curv/core/curvature.h"
#include "curv/core/topology.h"
#include "curv/estimators/run.h"
#include "curv/export.h"

#include <cstdint>
#include <vector>

namespace curv {

//! What |B| is in the ball region.
enum class NormalCycleBallArea : std::uint8_t {
  disc,   //!< pi r^2
  faces,  //!< area of the faces around the vertex clipped to the ball (exact triangle-ball area)
};

//! `normal-cycle`: the one-ring region.
struct NormalCycleOptions {
  //! Take the normal from T's eigenvector best aligned with the given normal (when separated)
  //! instead of the given normal; see the file comment.
  bool tensor_normal = false;
};

//! `normal-cycle-ball`: the ball region.
struct NormalCycleBallOptions {
  //! Ball radius as a multiple of the mesh's mean edge length. Finite, > 0.
  double radius = 2.0;
  //! Absolute ball radius; overrides `radius` when > 0. Finite, >= 0.
  double radius_abs = 0.0;
  //! |B|: the area of the faces clipped to the ball, or of the disc.
  NormalCycleBallArea ball_area = NormalCycleBallArea::faces;
  //! As NormalCycleOptions::tensor_normal.
  bool tensor_normal = false;
  //! Bound on a ball's work, as a multiple of the edges (the incidences of its vertices) that
  //! the ball of the same radius holds on a regular triangulation of the mean edge length,
  //! 6 (1 + 8 pi rho^2 / sqrt 3) for a radius of rho mean edges (~350 at the default). A ball
  //! that would pass it (a hub whose fan spans the mesh, edges far shorter than the mean) is cut
  //! to the vertices nearer than the first one that would, the clipping radius to half that
  //! distance, and the vertex gets the status `truncated`. Finite, >= 0; 0: no bound (the
  //! work per vertex then grows with the ball's size).
  double ball_bound = 16.0;
};

//! Normal-cycle curvature at every vertex of a triangle mesh, over the one-ring. `normals` (unit,
//! outward, one per vertex) choose the tangent plane and the outward side; the result's normal is
//! that normal (or T's eigenvector with `tensor_normal`), and (d1, d2, normal) is right-handed
//! with k1 >= k2. Statuses: `unreferenced` for vertices without faces; `degenerate` for a zero or
//! non-finite normal, a zero region area or a non-finite tensor; `too_few_samples` when no edge
//! of the region has a dihedral angle (an isolated triangle, a fan of boundary edges only).
//! \throw UsageError if `mesh` is a point cloud, `run.derivatives` is asked (the normal cycle gives
//! no derivatives), the normals' count differs from the vertices', or `topology` was built for
//! another vertex count.
CURV_API CurvatureField normal_cycle_curvature(const Surface& mesh, const MeshTopology& topology,
                                               const std::vector<Vec3>& normals,
                                               const NormalCycleOptions& options = {},
                                               const RunOptions& run = {});

//! The same over a ball (see the file comment). \throw UsageError also if the radius options are
//! not finite, `radius` not positive or `radius_abs` negative.
CURV_API CurvatureField normal_cycle_ball_curvature(const Surface& mesh,
                                                    const MeshTopology& topology,
                                                    const std::vector<Vec3>& normals,
                                                    const NormalCycleBallOptions& options = {},
                                                    const RunOptions& run = {});

}  // namespace curv
