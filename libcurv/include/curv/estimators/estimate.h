#pragma once
//! \file
//! One entry point for every curvature estimator of the suite, by name, so the apps and the
//! comparisons treat them alike. Method names (a contract of the `curv` command):
//! `robust` (the paper's dense estimator, meshes and clouds), `robust-edge` (its edge sampling,
//! meshes), `rusinkiewicz` (meshes), `normal-cycle`, `normal-cycle-ball` (meshes), `cubic`
//! (meshes and clouds).
#include "curv/core/curvature.h"
#include "curv/estimators/cubic.h"
#include "curv/estimators/normal_cycle.h"
#include "curv/estimators/robust.h"
#include "curv/estimators/run.h"
#include "curv/estimators/rusinkiewicz.h"
#include "curv/export.h"
#include "curv/normals/normals.h"

#include <string>
#include <string_view>
#include <vector>

namespace curv {

struct EstimateOptions {
  std::string method = "robust";
  NormalOptions normals;     //!< how the input normals of the estimator are obtained
  //! Section 3 re-estimation of the input normals (`--normals robust:N`): -1 leaves each method
  //! as configured (robust: `robust.refine_normals` passes; the others: none); N >= 0 makes robust
  //! run N passes and gives every other method the normals after N passes of robust_normals()
  //! (with the `robust` options), so all estimators can be compared on the same normals.
  int robust_normal_passes = -1;
  //! `normal-cycle` / `normal-cycle-ball` (region set from the method name).
  NormalCycleOptions normal_cycle;
  CubicOptions cubic;  //!< `cubic`
  //! `robust` / `robust-edge` (sampling set from the method name).
  RobustOptions robust;
};

struct MethodInfo {
  std::string_view name;
  bool meshes = false;          //!< handles triangle meshes
  bool point_clouds = false;    //!< handles point clouds
  bool derivatives = false;     //!< can estimate the derivative tensor
  std::string_view summary;     //!< one line for --help
};

//! All methods, in a fixed order.
CURV_API const std::vector<MethodInfo>& available_methods();
//! \throw UsageError for an unknown name.
CURV_API const MethodInfo& method_info(std::string_view name);

//! Estimates curvature at every vertex/point of `surface` with the method of `options`, with
//! the derivatives, threads and progress of `run`. The normals are computed by `options.normals`
//! first (they are returned in each vertex's `normal` unless the method re-estimates them).
//! `topology`: the mesh's topology when the caller has it (`MeshTopology(surface)`, e.g. the
//! reader's), so it is not built again; null (the default) builds it here; not used for point
//! clouds.
//! \throw UsageError for an unknown method, a method that cannot handle this kind of surface or
//! give the derivatives asked, `--normals input` on a surface without normals, or a topology of
//! another mesh.
CURV_API CurvatureField estimate_curvature(const Surface& surface,
                                           const EstimateOptions& options = {},
                                           const RunOptions& run = {},
                                           const MeshTopology* topology = nullptr);

}  // namespace curv
