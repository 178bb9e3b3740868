#pragma once
//! \file
//! Writers of the suite's file formats (a contract other tools rely on). All outputs are
//! written atomically (temporary file + rename, see atomic_file.h); numbers in text formats use the
//! shortest representation that reads back to the same double.
#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/export.h"
#include "curv/surfaces/ground_truth.h"

#include <string>
#include <vector>

namespace curv {

//! Triangle mesh as OFF (ascii). \throw OutputError.
CURV_API void write_off(const std::string& path, const Surface& mesh);

struct CurvaturePlyOptions {
  bool ascii = false;        //!< ascii instead of binary little-endian
  bool derivatives = false;  //!< add vertex properties a b c d
  //! Every vertex property as `float` (not only the positions, see write_curvature_ply): about
  //! half the size, and what trimesh2 and rtsc read as normals; values beyond the float range
  //! are clamped to it.
  bool single_precision = false;
};

//! Curvature as a PLY a person can open in MeshLab. Vertex properties:
//! `x y z nx ny nz k1 k2 d1x d1y d1z d2x d2y d2z` (+ `a b c d`) (+ `se_k1 se_k2`, the standard
//! errors, where the field has them), `quality` = mean curvature, and
//! `red green blue` (uchar) colouring mean curvature with a diverging map (blue concave, white
//! flat, red convex) clamped symmetrically at the 95th percentile of |H|. Faces of meshes follow
//! as `vertex_indices` in the input order (triangulated). Vertices without an estimate are written
//! with zero curvature, grey colour. Types: `x y z` are `float` when every coordinate of the
//! surface is a float exactly (a float PLY or STL input: nothing is lost, and trimesh2 and rtsc,
//! which read only float positions, can open the file), else `double`; the other properties are
//! `double`; with `single_precision` all are `float`. \throw OutputError.
CURV_API void write_curvature_ply(const std::string& path, const Surface& surface,
                                  const CurvatureField& field,
                                  const CurvaturePlyOptions& options = {});

struct CurvatureCsvOptions {
  //! Significant digits of every number, 1..17; 0: the shortest text that reads back as the same
  //! double (the same float for se_k1, se_k2).
  int precision = 0;
};

//! CSV, header `k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,nx,ny,nz[,a,b,c,d][,se_k1,se_k2],status`, one row
//! per vertex in input order (se_k1, se_k2 where the field has standard errors); status is
//! status_name(). \throw OutputError; UsageError for a precision outside 0..17.
CURV_API void write_curvature_csv(const std::string& path, const CurvatureField& field,
                                  const CurvatureCsvOptions& options = {});

//! Per-vertex diagnostics of iterative estimators as CSV, header
//! `iterations,sigma,mean_weight,samples,status`. \throw UsageError if the field has none.
CURV_API void write_diagnostics_csv(const std::string& path, const CurvatureField& field);

//! The surface with the given normals as a PLY (`x y z nx ny nz`; faces for meshes). Types as
//! write_curvature_ply's: `x y z` float where that loses nothing, else double; `nx ny nz` double;
//! everything float with `single_precision`.
CURV_API void write_normals_ply(const std::string& path, const Surface& surface,
                                const std::vector<Vec3>& normals, bool ascii = false,
                                bool single_precision = false);

//! A scalar per vertex as a PLY a person can look at: `x y z` (double), `quality` = the value
//! (double), `red green blue` on a sequential map from `lo` (dark blue) to `hi` (yellow); vertices
//! whose value is NaN are grey with quality 0 (e.g. outside a region). Faces for meshes.
CURV_API void write_scalar_ply(const std::string& path, const Surface& surface,
                               const std::vector<double>& values, double lo, double hi);

//! Ground truth CSV, header `k1,k2,nx,ny,nz,d1x,d1y,d1z,d2x,d2y,d2z,interior,a,b,c,d,dcurv_valid`
//! (interior and dcurv_valid are 0/1). \throw OutputError.
CURV_API void write_truth_csv(const std::string& path, const std::vector<TruthVertex>& truth);

//! Shortest round-trip text of a double ("nan"/"inf" never occur in the suite's outputs: callers
//! must not pass them). Appends to `out`.
CURV_API void append_number(std::string& out, double x);

}  // namespace curv
