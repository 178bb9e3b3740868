#pragma once
//! \file
//! View-dependent per-vertex fields and per-face line extraction for line drawings of
//! meshes: occluding contours, suggestive contours (DeCarlo, Finkelstein, Rusinkiewicz & Santella,
//! SIGGRAPH 2003), ridges and valleys (Ohtake, Belyaev & Seidel 2004) and boundaries, computed the
//! way the reference renderer rtsc computes them (docs/algorithms.md, section "Line drawings"),
//! and apparent ridges (Judd, Durand & Adelson, SIGGRAPH 2007).
//! Pure CPU, double precision, no OpenGL: testable on its own.
//!
//! Per vertex p with unit normal n, camera at e: v = unit(e - p); (u, v') = components of v along
//! (d1, d2); u^2 + v'^2 = sin^2(theta), n.v = cos(theta).
//! - kr_s = k1 u^2 + k2 v'^2: the radial curvature times sin^2(theta) (same zero set, bounded).
//! - tau = (k2 - k1) u v' / (u^2 + v'^2), the radial torsion;
//!   D = [u^2 (u a + 3 v' b) + v'^2 (3 u c + v' d)] / (u^2 + v'^2) - 2 (n.v) tau^2, which is
//!   sin(theta) times the derivative of the radial curvature along the unit projected view
//!   direction w (camera fixed), with (a, b, c, d) the derivative tensor in the (d1, d2) frame.
//!
//! Apparent ridges (Judd et al. 2007) use the view-dependent curvature: with the local
//! orthographic projection P along the view ray v (tangent plane -> image plane,
//! P x = x - (x.v) v), Q = S P^-1 maps an image-plane vector to the change of the normal;
//! q1 = max |Q s| over unit
//! image vectors s (the largest singular value of Q) and t1 = P^-1 s1, the tangent vector whose
//! image is the unit vector s1 of that maximum. For a sphere of radius R, q1 = 1 / (R |n.v|).
//! Apparent ridges are where the image-space derivative Dt1 q1 = grad q1 . t1 vanishes with q1 a
//! maximum along t1, and q1 exceeds a threshold.
#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/export.h"
#include "curv/render/camera.h"

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace curv::render {

enum class LineType : std::uint8_t {
  contour = 0,  //!< zero set of n.v (trimmed where kr_s < 0)
  suggestive,   //!< zero set of kr_s where D / (n.v) > t / fs^2
  ridge,        //!< maxima of the largest positive principal curvature along its direction
  valley,       //!< minima of the most negative principal curvature along its direction
  apparent,     //!< maxima of the view-dependent curvature q1 along t1 where q1 > ar / fs
  boundary,     //!< mesh edges with one incident face
};
inline constexpr int kLineTypeCount = 6;

//! "contours", "suggestive", "ridges", "valleys", "apparent", "boundaries" (the --lines names).
CURV_API std::string_view name_of(LineType t);
//! Accepts the names above (and the singular forms). \throw UsageError on an unknown name.
CURV_API LineType parse_line_type(std::string_view name);

//! The three per-vertex quantities of one vertex for one camera position.
struct VertexView {
  double ndotv = 0.0;  //!< n.v = cos(theta)
  double kr = 0.0;     //!< kr_s = k1 u^2 + k2 v'^2
  double D = 0.0;      //!< sin(theta) x D_w kr (0 when the view is along the normal)
};

//! kr_s and D at one vertex from its curvature (k1, k2, d1, d2 and the derivative tensor),
//! normal `n` (unit) and position `p`, camera at `eye`. When u^2 + v'^2 underflows (view along
//! the normal) D is 0.
CURV_API VertexView vertex_view(const Vec3& p, const Vec3& n, const VertexCurvature& c,
                                const Vec3& eye);

//! Smallest |cos(theta)| the view-dependent curvature uses: at the contour (n.v = 0) P^-1 is
//! singular and q1 infinite; there q1 is evaluated as if |n.v| were this (q1 <= |k| / 1e-3).
inline constexpr double kApparentMinCos = 1e-3;

//! View-dependent curvature of one vertex (Judd et al. 2007).
struct ApparentVertex {
  double q1 = 0.0;         //!< the largest singular value of Q = S P^-1 (>= 0, 1 / length)
  Vec3 t1 = Vec3::Zero();  //!< P^-1 s1: tangent (in span(d1, d2)), its image is a unit vector
                           //!< (so |t1| >= 1); sign arbitrary
  double cos_theta = 0.0;  //!< |v . (d1 x d2)|, clamped below at kApparentMinCos
};

//! q1 and t1 at a vertex at `p` with principal curvatures and directions `c` (k1, k2, d1, d2),
//! seen from `eye` with the local orthographic approximation along the ray (eye - p). In the
//! (d1, d2) frame, with (u, w) the components of the unit view vector, the image metric of a
//! tangent vector is G = I - (u, w)^T (u, w) (det G = cos^2 theta) and q1^2 is the largest
//! root of det(S^2 - q^2 G) = 0. Returns q1 = 0 and t1 = 0 when eye == p.
CURV_API ApparentVertex apparent_curvature(const Vec3& p, const VertexCurvature& c,
                                           const Vec3& eye);

//! Per-vertex fields for the whole mesh (index = vertex).
struct ViewFields {
  std::vector<double> ndotv, kr, D;
  //! 1 where the curvature estimate is usable (status_has_estimate) and the normal is non-zero.
  std::vector<std::uint8_t> valid;
};

//! Computes vertex_view() at every vertex, in parallel (`threads` 0: all cores; the result does
//! not depend on it). `normals` are the rendering normals (unit; zero marks an unusable vertex).
//! \throw UsageError if the sizes of positions, normals and field differ.
CURV_API ViewFields view_fields(const std::vector<Vec3>& positions,
                                const std::vector<Vec3>& normals, const CurvatureField& field,
                                const Vec3& eye, int threads = 0);

//! Per-vertex apparent-ridge fields for the whole mesh (index = vertex).
struct ApparentFields {
  std::vector<double> q1;  //!< apparent_curvature().q1
  std::vector<Vec3> t1;    //!< apparent_curvature().t1
  //! Dt1 q1 = g . t1, g the least-squares gradient of q1 over the one-ring in the vertex's
  //! (d1, d2) plane (q_j - q_i ~ g . (p_j - p_i) over usable neighbours j): the derivative of q1
  //! per unit image length along t1. Flips sign with t1.
  std::vector<double> Dt1q1;
  //! 1 where the vertex is usable (ViewFields::valid), q1 finite and the one-ring gives a
  //! gradient (at least two usable neighbours spanning the tangent plane).
  std::vector<std::uint8_t> valid;
};

//! Computes the apparent-ridge fields at every vertex, in parallel (`threads` 0: all cores; the
//! result does not depend on it). `fields` gives the usable vertices (view_fields() for the same
//! eye). \throw UsageError if the sizes of the mesh, topology, fields and curvature differ.
CURV_API ApparentFields apparent_fields(const Surface& mesh, const MeshTopology& topology,
                                        const ViewFields& fields, const CurvatureField& field,
                                        const Vec3& eye, int threads = 0);

//! The reference renderer's feature size: 0.01 / k10 capped at 0.05 x the bounding-sphere radius,
//! k10 the 10th percentile of |k1| and |k2| over min(n, 500) vertices drawn by the LCG
//! x <- 1664525 x + 1013904223 (32 bits, x0 = 0), index x mod n (rtsc's compute_feature_size,
//! whose source says "1% of the reciprocal of the 10-th percentile curvature"). Vertices without
//! a usable estimate are skipped (their draws are not replaced). When k10 is 0 (a plane) or no
//! vertex is usable, the cap is returned. \throw UsageError when the sphere's radius is not
//! positive.
CURV_API double feature_size(const CurvatureField& field, const BoundingSphere& sphere);

struct LineOptions {
  //! Which line types to extract, indexed by LineType. Default: contours, suggestive contours
  //! and boundaries.
  std::array<bool, kLineTypeCount> enabled{true, true, false, false, false, true};
  double feature_size = 0.0;   //!< fs, world units; must be > 0 for suggestive, ridges, valleys
  double sc_threshold = 0.01;  //!< t: keep suggestive contours where D / (n.v) > t / fs^2
  double sc_fade = 0.03;       //!< F x fs^2: alpha = (q - T) / (q - T + F), q = D / (n.v)
  double rv_threshold = 0.1;   //!< ridges/valleys (rtsc): keep |k| > rv / fs, alpha = k' / (k' + rv
                               //!< / fs) with k' = |k| - rv / fs
  double ar_threshold = 0.1;   //!< apparent ridges: keep q1 > ar / fs
  double ar_fade = 0.1;        //!< A: alpha = q' / (q' + A / fs), q' = q1 - ar / fs
  bool fade = true;            //!< false: alpha 1 wherever the test passes
  bool trim_contours = true;   //!< keep contours only where kr_s >= 0 (where they are visible)
  bool ridge_test = true;      //!< ridges/valleys: keep only extrema of the right flavour
  int threads = 0;             //!< 0: all cores; the result does not depend on it
};

//! One straight piece of a line inside one face. `key` identifies where an endpoint lies, so
//! pieces can be chained: a mesh edge index (0 .. num_edges-1), num_edges + face for a face
//! centre (ridges meeting in a face), num_edges + num_faces + vertex for a mesh vertex
//! (boundaries), or -1 for a point inside a face where a test clipped the line.
struct Segment {
  std::array<Vec3, 2> p;
  std::array<double, 2> alpha{1.0, 1.0};  //!< in [0, 1]
  std::array<std::int64_t, 2> key{-1, -1};
  int face = -1;  //!< the face it lies in (for boundaries: the face of the boundary edge)
  LineType type = LineType::contour;
};

struct LineSet {
  std::vector<Segment> segments;  //!< grouped by type in LineType order, faces in increasing order
  std::array<int, kLineTypeCount> count{};      //!< segments per type
  std::array<double, kLineTypeCount> length{};  //!< total 3D length per type (world units)
};

//! Extracts the enabled line types from a triangle mesh (rtsc's draw_isolines, draw_face_ridges
//! and draw_boundaries, with linear interpolation):
//! - contours: per face, the zero crossings of n.v on its edges; with trim_contours the kr_s test
//!   is interpolated along the segment and the segment clipped where it changes sign;
//! - suggestive: faces with at least one vertex of n.v > 0; zero set of kr_s; the test
//!   (D - T n.v) / (n.v) > 0 interpolated as numerator and denominator along the segment, clipped
//!   at their zeros; alpha per endpoint as above;
//! - ridges / valleys: Ohtake's zero crossings of the derivative of the largest-magnitude
//!   curvature along its direction, k1 (d1, C111) for ridges where it is positive, k2 (d2, C222)
//!   for valleys where it is negative; faces wholly back-facing skipped;
//! - apparent: per face with an n.v > 0 corner, the corners' t1 oriented along the first
//!   corner's (t1 and Dt1 q1 flipped where t1 . t1_0 < 0); the zero set of the oriented Dt1 q1,
//!   kept where q1 is a maximum along t1 (with ridge_test: the face gradient of Dt1 q1 has a
//!   negative component along the mean oriented t1) and, interpolated along the segment and
//!   clipped at its zero, where q1 - ar / fs > 0; alpha as above. Needs `apparent`;
//! - boundaries: edges with one face.
//! Faces with an unusable vertex (ViewFields::valid == 0) are skipped for every type but
//! boundaries. Deterministic, whatever the thread count.
//! \throw UsageError if suggestive/ridge/valley/apparent lines are asked for without a positive
//! feature size, if suggestive contours, ridges or valleys are asked for and the field has no
//! derivatives, if apparent ridges are asked for without `apparent` fields, or sizes differ.
CURV_API LineSet extract_lines(const Surface& mesh, const MeshTopology& topology,
                               const ViewFields& fields, const CurvatureField& field,
                               const LineOptions& options,
                               const ApparentFields* apparent = nullptr);

}  // namespace curv::render
