#pragma once
//! \file
//! Mixed Voronoi areas (Meyer, Desbrun, Schroeder & Barr 2002) per face corner and per vertex.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <array>
#include <vector>

namespace curv {

//! Area of face f attributed to each of its corners: the Voronoi region of the corner inside the
//! triangle, or for obtuse triangles the barycentric split of Meyer et al. (half the area to the
//! obtuse corner, a quarter to each other). Zero for degenerate faces. Sums to the face area.
CURV_API std::vector<std::array<double, 3>> corner_areas(const Surface& mesh);

//! Sum of corner areas around each vertex.
CURV_API std::vector<double> vertex_areas(const Surface& mesh,
                                          const std::vector<std::array<double, 3>>& corners);

}  // namespace curv
