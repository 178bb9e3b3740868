#pragma once
//! \file Vertex normals for meshes and point clouds, all unit length and outward.
#include "curv/core/surface.h"
#include "curv/core/topology.h"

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
NormalMethod parse_normal_method(std::string_view name);
std::string_view name_of(NormalMethod m);

struct NormalOptions {
  NormalMethod method = NormalMethod::automatic;
  int pca_neighbors = 12;  //!< k of the PCA plane fit
};

//! Computes unit normals for every vertex. A vertex with no usable neighbourhood (unreferenced,
//! only zero-area faces, coincident neighbours) gets the zero vector: callers give it a status.
//! `topology` may be null for point clouds. Meshes: normals follow the faces' winding.
//! Clouds: PCA normals are oriented consistently by propagation along a minimum spanning tree of
//! the kNN graph (Hoppe et al. 1992), each component's seed pointing away from the centroid; input
//! normals, when present, choose the global sign instead.
std::vector<Vec3> vertex_normals(const Surface& surface, const MeshTopology* topology,
                                 const NormalOptions& options = {});

//! Unit face normals (zero for zero-area faces).
std::vector<Vec3> face_normals(const Surface& mesh);

}  // namespace curv
