#pragma once
//! \file
//! Synthetic CAD-like shapes with exact region truth, for testing segmentation: a box, a box
//! with rounded edges (flat faces, cylindrical fillets, spherical corners), and the region truth
//! of the cylinder-cone of ground_truth.h (cylinder side, cone side).
//!
//! Every triangle lies inside exactly one region (region borders are mesh edges), so the truth is
//! exact per face.
#include "curv/core/surface.h"
#include "curv/export.h"
#include "curv/surfaces/ground_truth.h"

#include <cstdint>
#include <string>
#include <vector>

namespace curv {

enum class RegionKind : std::uint8_t { plane, cylinder, sphere, cone };

//! One region of a shape's truth.
struct RegionTruth {
  RegionKind kind = RegionKind::plane;
  //! Exact principal curvatures (outward normals, k1 >= k2) when `constant_curvature`; the cone's
  //! k1 varies along it (k1 = cos 45 deg / radius) and is left 0 here.
  double k1 = 0.0, k2 = 0.0;
  bool constant_curvature = true;
  std::string name;  //!< "face +x", "fillet y+z-", "corner +x-y+z", "cylinder", "cone"
};

//! A mesh with the region of every triangle.
struct LabeledSurface {
  Surface mesh;                      //!< outward-oriented closed (box) or open triangle mesh
  std::vector<int> face_region;      //!< per triangle, index into `regions`
  std::vector<RegionTruth> regions;  //!< every region has at least one triangle
};

struct BoxOptions {
  Vec3 half_extents{1.0, 0.8, 0.6};
  //! 0: a box with sharp 90-degree edges (6 regions). > 0: edges rounded by quarter cylinders of
  //! this radius and corners by sphere octants (6 + 12 + 8 = 26 regions, tangent-continuous, so
  //! only curvature separates them). Must be below the smallest half extent.
  double fillet_radius = 0.0;
  //! Target edge length. Faces are gridded with this spacing; each fillet's quarter arc gets
  //! 2 round(pi r / 4 / spacing) segments of equal arc length (at least 4).
  double spacing = 0.05;
};

//! Tessellates the box: a grid on each side of the outer box (grid lines on every region border),
//! each cell split in two triangles along alternating diagonals, then (rounded box) every point q
//! mapped to c + r (q - c) / |q - c| with c the nearest point of the inner box shrunk by r.
//! Regions: the 6 faces first (-x, +x, -y, +y, -z, +z), then 12 fillets, then 8 corners.
//! Deterministic. \throw UsageError for non-positive or non-finite sizes, a radius >= the smallest
//! half extent, or more than 20 million triangles.
CURV_API LabeledSurface make_box(const BoxOptions& options = {});

//! Region truth of a cylinder-cone from generate_surface (any tessellation, with or without noise:
//! the truth normals are those before noise): region 0 the cylinder side (all three vertices'
//! exact normals horizontal; crease vertices take the cylinder's values), region 1 the cone side.
//! The surface is open at both ends, so it has no caps. Copies the mesh.
//! \throw UsageError if `surface` is not a cylinder-cone (truth normals neither horizontal nor at
//! 45 degrees, or sizes that do not match).
CURV_API LabeledSurface cylinder_cone_regions(const GeneratedSurface& surface);

}  // namespace curv
