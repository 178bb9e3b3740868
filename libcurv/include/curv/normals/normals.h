#pragma once
//! \file
//! Vertex normals for meshes and point clouds, all unit length and outward.
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/export.h"

#include <string_view>
#include <vector>

namespace curv {

enum class NormalMethod : std::uint8_t {
  automatic,  //!< input normals when the file has them, else max1999 (meshes) / pca (clouds)
  input,      //!< the normals stored in the file (\throw UsageError if there are none)
  max1999,    //!< Max (1999): each corner adds cross(e1, e2) / (|e1|^2 |e2|^2)
  area,       //!< face normals weighted by face area
  angle,      //!< face normals weighted by corner angle (Thuermer & Wuethrich)
  pca,        //!< PCA plane over k nearest neighbours, oriented along a minimum spanning tree
};

//! "auto", "input", "max", "area", "angle", "pca". \throw UsageError on an unknown name.
CURV_API NormalMethod parse_normal_method(std::string_view name);
CURV_API std::string_view name_of(NormalMethod m);

struct NormalOptions {
  NormalMethod method = NormalMethod::automatic;
  int pca_neighbors = 12;  //!< k of the PCA plane fit: the point and its k - 1 nearest others
};

//! Computes unit normals for every vertex. A vertex with no usable neighbourhood gets the zero
//! vector: callers give it a status. Unusable means: on meshes, no non-degenerate incident face
//! (unreferenced, or only faces with a repeated index or zero area), or contributions that cancel;
//! for PCA, a neighbourhood that is collinear or coincident; for `input`, a zero or non-finite
//! input normal.
//!
//! `topology` may be null (it must describe `surface` when given: then the mesh methods run per
//! vertex in parallel; without it, in one face loop; the results are bitwise identical).
//! Meshes: normals follow the faces' winding (max1999, area, angle by construction; pca takes each
//! vertex's sign from its Max normal).
//! Clouds: PCA normals are oriented consistently by propagation along a minimum spanning tree of
//! the symmetric kNN graph with cost 1 - |n_i . n_j| (Hoppe et al. 1992), one tree per connected
//! component, grown from the point farthest from the component's centroid. Each component's
//! global sign is then chosen by, in order: the majority of the input normals when the surface
//! has them; else the sign of the flux sum_i n_i . (p_i - c) about the centroid c (positive for
//! outward normals of a closed surface: it is 3 x its volume); else (flat patches) the seed
//! pointing away from the centroid; else the mean normal's largest coordinate positive.
//! Results do not depend on the number of threads. 1M points take about 3.5 s on two cores.
//! \throw UsageError for `input` without normals (or with a normal count that differs from the
//! vertex count), for max1999/area/angle on a point cloud, for pca_neighbors < 3, or for a
//! topology of another size; InputError for a face index out of range (a caller-built mesh).
CURV_API std::vector<Vec3> vertex_normals(const Surface& surface, const MeshTopology* topology,
                                          const NormalOptions& options = {});

//! Unit face normals following the winding (zero for degenerate faces: a repeated index, or
//! |e1 x e2| <= 1e-12 x (longest edge)^2).
CURV_API std::vector<Vec3> face_normals(const Surface& mesh);

}  // namespace curv
