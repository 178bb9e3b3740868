#pragma once
//! \file
//! Results as Eigen matrices, one row per vertex, for callers that hold their mesh as matrices:
//! a libigl-shaped principal_curvature(V, F, PD1, PD2, PV1, PV2), and the whole curvature field
//! (normals, derivative tensor, statuses, standard errors) as matrices.
#include "curv/core/curvature.h"
#include "curv/core/make_surface.h"
#include "curv/estimators/estimate.h"
#include "curv/export.h"

#include <Eigen/Core>

#include <utility>

namespace curv {

//! A CurvatureField as matrices, row i = vertex i. The rows of a vertex without an estimate
//! (status_has_estimate false: see `status`) are NaN in PD1, PD2, PV1, PV2, D and SE; its normal
//! is the one the estimator was given, or zero.
struct CurvatureMatrices {
  Eigen::MatrixXd PD1, PD2;  //!< n x 3: unit principal directions of k1 and of k2
  Eigen::VectorXd PV1, PV2;  //!< n: the principal curvatures, k1 >= k2, signed as in curvature.h
  Eigen::MatrixXd N;         //!< n x 3: the unit outward normals the estimates were made with
  Eigen::MatrixXd D;         //!< n x 4: the derivative tensor (a, b, c, d); n x 0 without it
  Eigen::VectorXi status;    //!< n: the VertexStatus of each vertex, as its integer value
  Eigen::MatrixXd SE;        //!< n x 2: standard errors of (k1, k2); n x 0 where not estimated
};

//! The field's values as matrices (see CurvatureMatrices).
CURV_API CurvatureMatrices to_matrices(const CurvatureField& field);

//! Principal curvature of the triangle mesh (V n x 3 of any arithmetic type, F m x 3 of any
//! integer type), shaped as libigl's igl::principal_curvature: PD1 / PD2 the directions of the
//! larger / smaller curvature, PV1 >= PV2 the curvatures. The estimator is options.method
//! (default Method::robust, the project's defaults), run as `run` says. NaN rows where a vertex
//! has no estimate.
//! \throw InputError for malformed matrices (make_mesh), UsageError as estimate_curvature.
template <class DV, class DF>
void principal_curvature(const Eigen::MatrixBase<DV>& V, const Eigen::MatrixBase<DF>& F,
                         Eigen::MatrixXd& PD1, Eigen::MatrixXd& PD2, Eigen::VectorXd& PV1,
                         Eigen::VectorXd& PV2, const EstimateOptions& options = {},
                         const RunOptions& run = {}) {
  CurvatureMatrices m = to_matrices(estimate_curvature(make_mesh(V, F), options, run));
  PD1 = std::move(m.PD1);
  PD2 = std::move(m.PD2);
  PV1 = std::move(m.PV1);
  PV2 = std::move(m.PV2);
}

}  // namespace curv
