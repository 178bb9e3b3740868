#pragma once
//! \file
//! libcurv-internal access to MeshTopology's lazily built parts (never installed).
#include "curv/core/topology.h"

#include <array>
#include <span>

namespace curv::detail {

struct TopologyAccess {
  //! Builds the boundary and non-manifold flags and counts of `t` from `faces`, the faces of the
  //! mesh it was built from, through a transient copy of its edges (freed on return), unless they
  //! are built: for a caller of the counts alone (the reader's report), whose topology then keeps
  //! no edge structures until they are used.
  static void make_flags(const MeshTopology& t, std::span<const std::array<int, 3>> faces);
  //! Builds the edge structures of `t` now, if not built yet: before the allocations of a call
  //! that will use them (so they take the place the reader's transient copy left, as a topology
  //! built in full at once would), and outside its parallel regions.
  static void ensure_edges(const MeshTopology& t) { (void)t.edge_data(); }
  //! Whether the edge structures of `t` have been built (for tests).
  static bool edges_built(const MeshTopology& t);
};

}  // namespace curv::detail
