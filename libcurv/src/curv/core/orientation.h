#pragma once
// Consistent face orientation: adjacent triangles must traverse their shared edge in opposite
// directions, or every normal-based estimate near the seam is wrong (a fandisk with half its faces
// flipped kept status ok with k1 off by more than 25% at half its vertices).
#include "curv/core/surface.h"
#include "curv/core/topology.h"

namespace curv::detail {

struct OrientationResult {
  int inconsistent_edges = 0;  //!< manifold edges both of whose faces run the same way, before
  int flipped_faces = 0;       //!< faces whose corner order was reversed
  int components = 0;          //!< edge-connected components of faces
  int nonorientable = 0;       //!< components with no consistent orientation (left as they were)
};

//! Counts the inconsistent edges of `mesh` (its topology `topology`) and, when `fix`, orients each
//! edge-connected component consistently (faces reversed as (c0, c2, c1)): a closed component so
//! that its signed volume is positive (outward), an open one as most of its faces already were.
//! Non-manifold edges do not connect components; a non-orientable component is left as it is.
//! The topology's vertex -> face lists stay valid; its corner order does not (rebuild it when
//! flipped_faces > 0). Deterministic.
OrientationResult orient_faces(Surface& mesh, const MeshTopology& topology, bool fix);

}  // namespace curv::detail
