#pragma once
//! \file
//! The validating front door for surfaces: triangle meshes from OFF, OBJ, PLY (ascii and
//! binary) and STL (ascii and binary); point clouds from PLY (vertex element only, optional
//! nx ny nz) and XYZ (x y z [nx ny nz]).
//!
//! Every malformed input throws InputError with one line "<file>:<line>: <reason>" (ascii formats)
//! or "<file>: <element> <index>: <reason>" (binary), within a time linear in the file size:
//! headers and declared counts are checked against the file size before anything is allocated,
//! numbers must be finite, indices in range. Guarantees on success:
//! - vertex i of the Surface is vertex i of the file (unreferenced vertices are kept; they are
//!   counted in the report, and MeshTopology marks them);
//! - polygons are fan-triangulated, face_source maps each triangle to its input polygon;
//! - PLY triangle strips (element `tristrips`, list `vertex_indices`, -1 ending a strip, as
//!   trimesh2 and rtsc write them) are unpacked with every second triangle flipped, so the strip
//!   keeps one winding; a strip triangle repeating an index (the glue joining strips) is dropped
//!   and counted (ReadReport::strip_glue), every other one is an input face of its own. The input
//!   faces are numbered in file order (a `face` element's polygons and the strip triangles, by
//!   which element comes first): face_source[t] is that number;
//! - non-manifold configurations are kept as they are and counted, never rewritten;
//! - STL (a triangle soup) is welded by exact position equality, in order of first appearance.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <cstddef>
#include <memory>
#include <string>

namespace curv {

class MeshTopology;

struct ReadOptions {
  //! Refuse inputs whose file size or declared element counts would need more memory than this
  //! many bytes (0: the machine's available memory, MemAvailable of /proc/meminfo). Checked
  //! before allocation.
  std::size_t memory_limit = 0;
  //! A PLY without faces is a point cloud; with `require_mesh` it is an error instead.
  bool require_mesh = false;
  //! Refuse meshes (read only point clouds).
  bool require_point_cloud = false;
  //! Keep the MeshTopology the report's counts come from in ReadReport::topology, so the caller
  //! need not build it again (meshes, with a report only).
  bool keep_topology = false;
  //! Threads for parsing large OFF files (0: all cores); the result does not depend on it.
  int threads = 0;
  //! Meshes whose adjacent faces traverse a shared edge the same way (inconsistent winding,
  //! which makes every normal-based estimate wrong near the seam) are oriented consistently per
  //! edge-connected component: a closed component outward, an open one as most of its faces
  //! were (ReadReport::flipped_faces). Point clouds: given normals that disagree with their
  //! neighbours' are reversed so that each piece keeps the orientation most of its normals have
  //! (ReadReport::flipped_normals; the rule is in normals/cloud_orientation.h). False: kept as
  //! given, only counted.
  bool orient = true;
};

//! What the reader saw besides the surface itself.
struct ReadReport {
  std::string format;  //!< "off", "obj", "ply-ascii", "ply-binary-le", "stl-binary", "xyz", ...
  int polygons = 0;    //!< input faces (polygons and PLY strip triangles)
  int triangulated_polygons = 0;  //!< input faces with more than three corners
  int strip_triangles = 0;        //!< input faces read from PLY triangle strips
  int strip_glue = 0;             //!< strip triangles repeating an index (joins of strips), dropped
  int unreferenced_vertices = 0;
  int degenerate_faces = 0;  //!< faces repeating a vertex index (kept; estimators skip them)
  int nonmanifold_edges = 0;
  int nonmanifold_vertices = 0;
  int boundary_edges = 0;
  int duplicate_positions = 0;  //!< vertices whose exact position repeats an earlier vertex
  bool normals_read = false;
  //! Manifold edges whose two faces traversed them the same way, as read.
  int inconsistent_edges = 0;
  //! Faces whose corner order the reader reversed (ReadOptions::orient).
  int flipped_faces = 0;
  //! Components with no consistent orientation (a Moebius strip), left as read.
  int nonorientable_components = 0;
  //! Point clouds: given normals opposite to the orientation their neighbours agree on, as read.
  int inconsistent_normals = 0;
  //! Of those, the ones the reader reversed (ReadOptions::orient).
  int flipped_normals = 0;
  //! The mesh's topology, with ReadOptions::keep_topology (otherwise null).
  std::shared_ptr<const MeshTopology> topology;
};

//! Reads a mesh or a point cloud, choosing the format by extension (.off .obj .ply .stl .xyz,
//! case-insensitive) and, for PLY, by content (faces or not).
//! \throw InputError on any malformed, truncated, non-finite or unusable input.
CURV_API Surface read_surface(const std::string& path, const ReadOptions& options = {},
                              ReadReport* report = nullptr);

//! Parses from memory; `name` is used in messages and to pick the format by extension.
CURV_API Surface read_surface_from_memory(const std::string& name, const std::string& bytes,
                                          const ReadOptions& options = {},
                                          ReadReport* report = nullptr);

}  // namespace curv
