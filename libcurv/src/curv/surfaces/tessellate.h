#pragma once
//! \file
//! Tessellations of the analytic surfaces in their parameter domains (private to
//! curv/surfaces). ground_truth.h documents what each tessellation is.
#include "curv/surfaces/analytic.h"
#include "curv/surfaces/random.h"

#include <vector>

namespace curv::detail {

//! Vertices as surface parameters, triangles counter-clockwise seen from outside.
struct ParamMesh {
  std::vector<Param> params;
  std::vector<Face> faces;
  std::vector<int> face_region;  //!< per face (box sides), or empty
};

//! `sliver_fraction` is used by the slivers tessellation only.
//! \throw UsageError for a tessellation the surface does not have (mixed: monkey-saddle, sphere
//! and ellipsoid only).
ParamMesh tessellate(const AnalyticModel& model, AnalyticSurface surface, Tessellation tessellation,
                     int vertices, double sliver_fraction, Rng& rng);

//! The slivers step of the slivers tessellation (ground_truth.h): inserts up to `count`
//! near-duplicate vertices into `mesh` (an irregular tessellation), appended after its vertices.
//! Returns how many were inserted (fewer only when no source is left that admits a split).
int insert_slivers(const AnalyticModel& model, ParamMesh& mesh, int count, Rng& rng);

}  // namespace curv::detail
