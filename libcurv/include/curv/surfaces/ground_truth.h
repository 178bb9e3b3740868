#pragma once
//! \file
//! Analytic test surfaces with exact curvature, normals, principal directions and the
//! curvature derivative tensor, their tessellations and the project's noise model
//! (docs/algorithms.md, section "Conventions").
#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/export.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace curv {

//! The surfaces. "Outward" for the open ones: the cylinders' normals point away from the axis,
//! the graphs' (monkey saddle, bump) to +z, the helicoid's along X_u x X_v =
//! (c sin v, -c cos v, u). Exact values come from the surface's fundamental forms (implicit for
//! sphere and ellipsoid); the derivative tensor from 5-point central differences of k1 and k2
//! along d1 and d2 (step 2e-4, error ~1e-10).
enum class AnalyticSurface : std::uint8_t {
  sphere,         //!< radius 1
  ellipsoid,      //!< semi-axes (1.5, 1.0, 0.75) along x, y, z; 4 umbilics in the xz plane
  torus,          //!< ((R + r cos t) cos p, (R + r cos t) sin p, r sin t), R = 4, r = 1; outer
                  //!< equator (k1, k2) = (1.0, 0.2), d1 along the tube; inner equator k2 = -1/3
  cylinder,       //!< radius 1, axis z, z in [-2, 2], open (both rings are boundary)
  helicoid,       //!< (u cos v, u sin v, c v), u in [-1, 1], v in [-pi, pi], c = 0.5:
                  //!< k1 = -k2 = c / (u^2 + c^2), from 2 on the axis to 0.4 at the rim
  monkey_saddle,  //!< z = x^3 - 3 x y^2 on the unit disc; the origin is a flat umbilic
  cylinder_cone,  //!< cylinder of radius 1, z in [-2, 0], joined at the crease circle z = 0 to a
                  //!< 45-degree cone (apex would be at z = 1) cut open at radius 0.2 (z = 0.8)
                  //!< (paper Fig. 7); crease vertices take the cylinder's values
  gaussian_bump,  //!< z = exp(-rho^2 / (2 s^2)), s = 0.25, on the square [-1, 1]^2 (k = 16 on top)
  box,            //!< axis-aligned box [-1, 1] x [-0.75, 0.75] x [-0.5, 0.5]: flat faces, sharp
                  //!< edges (creases); edge and corner vertices take the mean of the face normals
  rounded_box,    //!< the same box with its edges rounded to radius 0.25: flat faces, quarter
                  //!< cylinders (k1 = 4 across the edge, k2 = 0) and sphere octants (k = 4) at
                  //!< the corners; the curvature jumps on the seams between these pieces
};

//! Tessellations. Regular and mixed ones ignore the seed.
//! - regular: torus, cylinder, helicoid, bump: a parameter grid, each cell split along the same
//!   diagonal (the torus periodic in both directions: the vertices t = 0 and t = pi lie on the
//!   equators); sphere and ellipsoid: single pole vertices and latitude rings equally spaced in
//!   polar angle, with vertex counts proportional to the circumference (no polar slivers; the
//!   ellipsoid is the sphere's lattice scaled by the axes); monkey saddle: a centre vertex and
//!   rings equally spaced in radius, ~6 i vertices on ring i; cylinder-cone: rings equally spaced
//!   along the profile (one on the crease), counts proportional to the radius.
//! - irregular: points uniformly random by surface area; sphere and ellipsoid: their convex hull;
//!   the others: a Delaunay triangulation (qhull) in a conformal or near-conformal chart (torus
//!   (p, w(t)) doubly periodic, cylinder (theta, z) and cone (theta, w(s)) periodic, helicoid
//!   (asinh(u / c), v), graphs (x, y)); boundaries and the crease carry evenly spaced points and
//!   random points keep 0.3 spacings away from them; cylinder and cone are triangulated apart.
//! - mixed: monkey saddle (paper Fig. 4b): rings graded in radius, the inner ones (rho <= 0.6)
//!   with one fixed count, aligned (polar slivers, aspect ~ count / 2 pi at the centre), the outer
//!   ones with 1.5 x as many, unevenly spaced vertices; sphere and ellipsoid: the UV grid (fixed
//!   longitude count ~ 2 x the latitude count, polar slivers). Other surfaces: UsageError.
//! - box and rounded box: regular is a lattice on each side (shared edge vertices), irregular a
//!   Delaunay triangulation of random points on each side with evenly spaced points on the edges.
//!   The rounded box is tessellated on the sharp box and moved to the nearest point of the rounded
//!   surface (the strips of width 0.25 beside each edge bend onto the cylinders); its seams are
//!   lattice lines (strip nodes at equal angles of the rounded edge) or borders of separately
//!   triangulated cells, so no triangle crosses a seam or a crease.
//! - slivers (every surface): what breaks estimators on scans and CAD tessellations. The
//!   irregular tessellation with n - k vertices, k = round(sliver_fraction x n), then k
//!   near-duplicates inserted one at a time, each of a different vertex of it (its source, taken
//!   in random order), at r x the median edge length of the final noise-free mesh from the
//!   source, r log-uniform in [0.01, 0.05]. Half the time (drawn; the other kind when the drawn
//!   one has no valid split) an edge split: the new vertex on an interior edge of the source
//!   (valence 4, two slivers); otherwise a face split: inside a triangle of the source, towards a
//!   random point of the middle half of the opposite edge (valence 3, two slivers). The new
//!   vertex is the image of a parameter-space point (the shorter way round periodic parameters,
//!   projected radially onto the ellipsoid), so it lies on the surface and its truth is exact.
//!   Only triangles with every edge at least 0.2 median edges of the irregular mesh are split
//!   (no sliver of a sliver), and only if every new triangle's normal is within 60 degrees of
//!   the exact normal at its corners; a source without such a split is passed over. No inserted
//!   vertex is a source, so 2k vertices have a neighbour closer than 0.05 median edges (besides
//!   the ~1% of close pairs the random points bring). The inserted vertices are the last k, in
//!   insertion order; sliver_fraction 0 gives the irregular tessellation.
enum class Tessellation : std::uint8_t {
  regular,    //!< parameter grid / rings of evenly spaced vertices
  irregular,  //!< random parameter points, Delaunay in the parameter domain (periodic where the
              //!< surface is), by qhull
  mixed,      //!< polar grid with bad-aspect and polar-distorted triangles (the saddle of Fig. 4b)
  slivers,    //!< irregular with near-duplicate vertices, slivers and valence-3 vertices
};

//! Share of the vertices of the slivers tessellation that are inserted near-duplicates, when
//! GenerateOptions::sliver_fraction is not set.
inline constexpr double kDefaultSliverFraction = 0.05;

//! Vertices closer than this many mean edge lengths (of the noise-free mesh) to an open boundary
//! are not `interior` (the distance is a lower bound of the distance along the surface: exact on
//! the cylinders and the helicoid's helices, the planar distance on the graphs).
inline constexpr double kBoundaryMarginEdges = 3.0;
//! Vertices closer than this many mean edge lengths to a crease (cylinder-cone's circle, the box's
//! edges) or to a seam where the curvature jumps (the rounded box's) are neither `interior` nor
//! have a derivative tensor.
inline constexpr double kCreaseMarginEdges = 2.0;

//! Parse/print names: "sphere", "ellipsoid", "torus", "cylinder", "helicoid", "monkey-saddle",
//! "cylinder-cone", "gaussian-bump", "box", "rounded-box"; "regular", "irregular", "mixed",
//! "slivers".
//! \throw UsageError on an unknown name.
CURV_API AnalyticSurface parse_analytic_surface(std::string_view name);
CURV_API Tessellation parse_tessellation(std::string_view name);
CURV_API std::string_view name_of(AnalyticSurface s);
CURV_API std::string_view name_of(Tessellation t);

//! Exact differential geometry at one surface point, in the conventions of curvature.h
//! (outward normal, k1 >= k2, (d1, d2, n) right-handed, derivative tensor in the (d1, d2) frame).
struct TruthVertex {
  double k1 = 0, k2 = 0;
  Vec3 normal = Vec3::Zero(), d1 = Vec3::Zero(), d2 = Vec3::Zero();
  std::array<double, 4> dcurv{0, 0, 0, 0};  //!< (a, b, c, d); valid when has_dcurv
  //! False near creases and seams (kCreaseMarginEdges) and within 0.05 of an isolated umbilic (the
  //! ellipsoid's four, the monkey saddle's origin), where k1 and k2 are not differentiable. On the
  //! sphere it is true with C = 0: the second fundamental form is parallel, so C vanishes in any
  //! frame even though d1, d2 are arbitrary there.
  bool has_dcurv = false;
  bool interior = true;  //!< away from open boundaries, creases and curvature seams
};

struct GenerateOptions {
  AnalyticSurface surface = AnalyticSurface::torus;
  Tessellation tessellation = Tessellation::regular;
  int vertices = 10000;  //!< target vertex count (the result is within a few percent)
  double noise = 0.0;    //!< displacement = noise x median edge length, uniform random direction
  std::uint64_t seed = 1;
  //! slivers only: share of the vertices that are inserted near-duplicates, in [0, 0.5] (0.5: one
  //! for every vertex of the irregular mesh); unset: kDefaultSliverFraction.
  std::optional<double> sliver_fraction;
};

struct GeneratedSurface {
  Surface mesh;                    //!< outward-oriented triangle mesh (positions after noise)
  std::vector<TruthVertex> truth;  //!< exact values at each vertex's point before noise
  //! Per-face id of the surface piece the triangle lies on (segmentation truth), size == faces:
  //! 0 for one-piece surfaces; cylinder-cone 0 cylinder, 1 cone; box: the side, 2 a + (normal
  //! negative) for the normal axis a (x 0, y 1, z 2), so +x 0, -x 1, +y 2, -y 3, +z 4, -z 5;
  //! rounded box: sides 0-5 as the box, edge cylinders 6 + 4 a + 2 [first other coordinate > 0]
  //! + [second > 0] for the edge's axis a (6-17), corners 18 + 4 [x > 0] + 2 [y > 0] + [z > 0]
  //! (18-25). No triangle crosses a piece border; the id is the piece of the triangle's centroid.
  std::vector<int> face_region;
};

//! Tessellates an analytic surface. Deterministic for the same options (any platform with IEEE
//! doubles: the random generator and its distributions are the project's own). The vertex count
//! is within a few percent of `vertices` (exact for irregular, and for slivers unless sources run
//! out: fewer near-duplicates then). Applies add_noise(mesh, noise, seed) when noise > 0.
//! `mesh.normals` stays empty.
//! \throw UsageError for combinations that do not exist (vertices < 16, negative or non-finite
//! noise, mixed on a surface without it, sliver_fraction set for another tessellation than
//! slivers or outside [0, 0.5]), or when the count is too small for a valid mesh of the surface's
//! topology (checked: oriented 2-manifold, no degenerate triangle, Euler characteristic).
CURV_API GeneratedSurface generate_surface(const GenerateOptions& options);

//! Moves every vertex by `noise x median edge length` along a uniform random unit direction
//! (the project's noise model; the median is taken before any vertex moves). Deterministic for
//! the seed (a random stream of its own: the same seed as the tessellation is fine).
//! \throw UsageError if `mesh` has no faces or noise is negative or non-finite.
CURV_API void add_noise(Surface& mesh, double noise, std::uint64_t seed);

}  // namespace curv
