#pragma once
//! \file
//! One entry point for every curvature estimator of the suite, chosen by a Method, so the apps
//! and the comparisons treat them alike. The methods' names (name_of, parse_method) are a
//! contract of the `curv` command, which parses them; the library takes the enum.
#include "curv/core/curvature.h"
#include "curv/estimators/cubic.h"
#include "curv/estimators/normal_cycle.h"
#include "curv/estimators/robust.h"
#include "curv/estimators/run.h"
#include "curv/estimators/rusinkiewicz.h"
#include "curv/export.h"
#include "curv/normals/normals.h"

#include <cstdint>
#include <string_view>
#include <vector>

namespace curv {

//! The estimators of the suite.
enum class Method : std::uint8_t {
  robust,             //!< `robust`: the paper's estimator over all pairs (meshes and clouds)
  robust_edge,        //!< `robust-edge`: the same over mesh-edge samples (meshes)
  rusinkiewicz,       //!< `rusinkiewicz` (meshes)
  normal_cycle,       //!< `normal-cycle`: the normal cycle over the one-ring (meshes)
  normal_cycle_ball,  //!< `normal-cycle-ball`: the normal cycle over a ball (meshes)
  cubic,              //!< `cubic` (meshes and clouds)
};

//! "robust", "robust-edge", "rusinkiewicz", "normal-cycle", "normal-cycle-ball", "cubic".
//! \throw UsageError on an unknown name (the message lists the known ones).
CURV_API Method parse_method(std::string_view name);
CURV_API std::string_view name_of(Method m);

struct EstimateOptions {
  Method method = Method::robust;
  NormalOptions normals;  //!< how the input normals of the estimator are obtained
  //! The section 3 normals for every method (`--normals robust[:N]`): the methods other than
  //! robust and robust-edge take as input normals those of `robust.refine_normals` passes of
  //! robust_normals() (with the `robust` options) over the `normals` ones (none when it is 0),
  //! the passes robust and robust-edge run themselves before their final fit, so all estimators
  //! can be compared on the same normals. False: only robust and robust-edge run them.
  bool robust_input_normals = false;
  NormalCycleOptions normal_cycle;           //!< `normal-cycle`
  NormalCycleBallOptions normal_cycle_ball;  //!< `normal-cycle-ball`
  CubicOptions cubic;                        //!< `cubic`
  //! `robust` and `robust-edge`, which differ by their sampling only: the method gives it
  //! (all_pairs, edges); `sampling` as set here is that of the other methods' robust input
  //! normals. `refine_normals` counts the section 3 passes of both (see robust_input_normals).
  RobustOptions robust;
};

struct MethodInfo {
  Method method = Method::robust;
  std::string_view name;      //!< name_of(method)
  bool meshes = false;        //!< handles triangle meshes
  bool point_clouds = false;  //!< handles point clouds
  bool derivatives = false;   //!< can estimate the derivative tensor
  std::string_view summary;   //!< one line for --help
};

//! All methods, in the order of the enum.
CURV_API const std::vector<MethodInfo>& available_methods();
CURV_API const MethodInfo& method_info(Method m);

//! Estimates curvature at every vertex/point of `surface` with the method of `options`, with
//! the derivatives, threads and progress of `run`. The normals are computed by `options.normals`
//! first (they are returned in each vertex's `normal` unless the method re-estimates them).
//! `topology`: the mesh's topology when the caller has it (`MeshTopology(surface)`, e.g. the
//! reader's), so it is not built again; null (the default) builds it here; not used for point
//! clouds.
//! \throw UsageError for a method that cannot handle this kind of surface or
//! give the derivatives asked, `--normals input` on a surface without normals, or a topology of
//! another mesh.
CURV_API CurvatureField estimate_curvature(const Surface& surface,
                                           const EstimateOptions& options = {},
                                           const RunOptions& run = {},
                                           const MeshTopology* topology = nullptr);

}  // namespace curv
