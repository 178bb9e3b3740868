#pragma once
//! \file Tessellations of the analytic surfaces in their parameter domains (private to
//! curv/surfaces). ground_truth.h documents what each tessellation is.
#include "curv/surfaces/detail/analytic.h"
#include "curv/surfaces/detail/random.h"

#include <vector>

namespace curv::detail {

//! Vertices as surface parameters, triangles counter-clockwise seen from outside.
struct ParamMesh {
  std::vector<Param> params;
  std::vector<Face> faces;
  std::vector<int> face_region;  //!< per face (box sides), or empty
};

//! \throw UsageError for a tessellation the surface does not have (mixed: monkey-saddle, sphere
//! and ellipsoid only).
ParamMesh tessellate(const AnalyticModel& model, AnalyticSurface surface, Tessellation tessellation,
                     int vertices, Rng& rng);

}  // namespace curv::detail
