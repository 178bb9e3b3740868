#include "curv/estimators/estimate.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/core/topology_access.h"
#include "curv/estimators/rusinkiewicz.h"

#include <optional>

namespace curv {

const std::vector<MethodInfo>& available_methods() {
  static const std::vector<MethodInfo> methods = {
      {"robust", true, true, true,
       "Kalogerakis et al. 2007: robust M-estimation over all sample pairs of a region"},
      {"robust-edge", true, false, true,
       "Kalogerakis et al. 2007: robust M-estimation over mesh-edge samples (meshes)"},
      {"rusinkiewicz", true, false, true,
       "Rusinkiewicz 2004: per-face tensor fit, area-weighted average (meshes)"},
      {"normal-cycle", true, false, false,
       "Cohen-Steiner & Morvan 2003: normal-cycle tensor over the one-ring (meshes)"},
      {"normal-cycle-ball", true, false, false,
       "Cohen-Steiner & Morvan 2003: normal-cycle tensor over a ball of radius r (meshes)"},
      {"cubic", true, true, true,
       "Goldfeather & Interrante 2004: cubic fit to positions and normals (two-ring / kNN)"},
  };
  return methods;
}

const MethodInfo& method_info(std::string_view name) {
  for (const auto& m : available_methods())
    if (m.name == name) return m;
  std::string known;
  for (const auto& m : available_methods()) known += (known.empty() ? "" : ", ") + std::string(m.name);
  throw UsageError("unknown method '" + std::string(name) + "' (known: " + known + ")");
}

CurvatureField estimate_curvature(const Surface& surface, const EstimateOptions& options,
                                  const RunOptions& run, const MeshTopology* given) {
  const MethodInfo& info = method_info(options.method);
  if (surface.is_mesh() && !info.meshes)
    throw UsageError("method '" + options.method + "' does not handle triangle meshes");
  if (!surface.is_mesh() && !info.point_clouds)
    throw UsageError("method '" + options.method +
                     "' needs a triangle mesh; the input is a point cloud");
  if (run.derivatives && !info.derivatives)
    throw UsageError("method '" + options.method + "' does not estimate curvature derivatives");

  std::optional<MeshTopology> built;
  const MeshTopology* topology = nullptr;
  if (surface.is_mesh()) {
    if (given != nullptr && given->num_vertices() != surface.num_vertices())
      throw UsageError("estimate_curvature: the topology given is not this mesh's");
    topology = given != nullptr ? given : &built.emplace(surface);
    // Every method but rusinkiewicz, and the section 3 normals, use the edge structures (the
    // vertex normals need only the vertex -> face lists): built first, before this call's arrays.
    if (options.method != "rusinkiewicz" || options.robust_normal_passes > 0)
      detail::TopologyAccess::ensure_edges(*topology);
  }
  const bool is_robust = options.method == "robust" || options.method == "robust-edge";
  NormalOptions normal_options = options.normals;
  if (is_robust && normal_options.method == NormalMethod::automatic && surface.is_mesh() &&
      !surface.has_normals())
    normal_options.method = options.robust.mesh_normals;
  std::vector<Vec3> normals = vertex_normals(surface, topology, normal_options);
  if (options.robust_normal_passes > 0 && !is_robust) {
    RobustOptions ro = options.robust;
    ro.refine_normals = options.robust_normal_passes;
    ro.diagnostics = false;
    RunOptions rn;
    rn.threads = run.threads;
    normals = robust_normals(surface, topology, normals, ro, rn);
  }

  if (options.method == "rusinkiewicz") return rusinkiewicz_curvature(surface, *topology, normals, run);
  if (options.method == "normal-cycle" || options.method == "normal-cycle-ball") {
    NormalCycleOptions no = options.normal_cycle;
    no.region = options.method == "normal-cycle" ? NormalCycleRegion::one_ring : NormalCycleRegion::ball;
    return normal_cycle_curvature(surface, *topology, normals, no, run);
  }
  if (options.method == "cubic") return cubic_curvature(surface, topology, normals, options.cubic, run);
  if (is_robust) {
    RobustOptions ro = options.robust;
    if (options.robust_normal_passes >= 0) ro.refine_normals = options.robust_normal_passes;
    ro.sampling = options.method == "robust" ? RobustSampling::all_pairs : RobustSampling::edges;
    return robust_curvature(surface, topology, normals, ro, run);
  }
  throw UsageError("method '" + options.method + "' is not implemented");
}

}  // namespace curv
