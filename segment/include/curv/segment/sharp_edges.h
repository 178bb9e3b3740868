#pragma once
//! \file
//! Sharp-edge detection for segmentation: edges where the surface folds (dihedral angle above
//! a threshold), plus boundary and non-manifold edges, which always separate regions.
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/export.h"

#include <vector>

namespace curv::segment {

struct SharpEdgeOptions {
  //! An interior edge is sharp when the angle between its two face normals exceeds this many
  //! degrees (convex and concave alike). >= 180 disables the angle test.
  double angle_degrees = 30.0;
  //! Angle-sharp edges connected through shared vertices form feature lines; lines with fewer
  //! edges than this are dropped as noise (a lone spike, a few noisy edges). 1 keeps every edge.
  int min_line_edges = 4;
};

//! One flag per edge of `topology` (1: sharp). An interior edge is angle-sharp when both the
//! angle between its two face normals and the angle between its two wing normals (area-weighted
//! normal of a face and its other two edge neighbours) exceed the threshold: noise on a thin
//! sliver tilts its normal but hardly its wing's. Boundary edges (one face) and non-manifold edges
//! (three or more) are always sharp; edges between two triangles of the same input polygon
//! (Surface::face_source) never are; an edge next to a degenerate face (zero normal) is not
//! angle-sharp. Deterministic and independent of vertex and face order.
//! \throw UsageError if `topology` does not describe `mesh`, or the angle is not finite or < 0.
CURV_API std::vector<unsigned char> detect_sharp_edges(const Surface& mesh,
                                                       const MeshTopology& topology,
                                                       const SharpEdgeOptions& options = {});

}  // namespace curv::segment
