#pragma once
//! \file
//! The per-mesh data the segmentation steps (segment.cpp) and the boundary rectification
//! (rectify.cpp) share (private): the mesh with its connectivity, its sharp edges and the face
//! and edge measures both read, computed once.
#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/segment/rectify.h"

#include <Eigen/Core>

#include <vector>

namespace curv::detail {

//! Refers to the mesh, its topology and its sharp-edge flags (which must outlive it) and holds
//! the measures computed from them.
struct MeshGeometry {
  //! \pre `sharp` holds one flag per edge of `topo`, the topology of `mesh`.
  MeshGeometry(const Surface& mesh, const MeshTopology& topo,
               const std::vector<unsigned char>& sharp);

  const Surface& mesh;
  const MeshTopology& topo;
  const std::vector<unsigned char>& sharp;  //!< per edge
  std::vector<double> face_area;
  std::vector<double> edge_length;
  std::vector<unsigned char> convex;  //!< per edge: the surface bends outward across it
  std::vector<Vec3> normal;           //!< unit face normals, zero on faces without area
  std::vector<Vec3> centroid;         //!< per face

  //! The face across edge e from face f through a non-sharp manifold edge, or -1 (also for
  //! e = -1, the edge of a degenerate corner).
  int across(int e, int f) const {
    if (e < 0) return -1;
    const Edge& ed = topo.edges()[e];
    if (ed.face_count != 2 || sharp[e]) return -1;
    return ed.f0 == f ? ed.f1 : ed.f0;
  }
  //! The other face of a manifold edge, sharp or not, or -1.
  int other(int e, int f) const {
    if (e < 0) return -1;
    const Edge& ed = topo.edges()[e];
    if (ed.face_count != 2) return -1;
    return ed.f0 == f ? ed.f1 : ed.f0;
  }
};

//! rectify_boundaries (rectify.h) on a geometry already built: segment_mesh's step 6. Checks
//! its arguments as the public function does. \throw UsageError if sizes do not match.
int rectify_boundaries(const MeshGeometry& geometry, const CurvatureField& curvature,
                       const std::vector<unsigned char>& reliable_vertex,
                       const std::vector<Eigen::Vector2d>& label_descriptor,
                       std::vector<int>& labels, const segment::RectifyOptions& options,
                       int threads);

}  // namespace curv::detail
