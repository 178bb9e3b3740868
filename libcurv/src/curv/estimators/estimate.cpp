#include "curv/estimators/estimate.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/core/topology_access.h"
#include "curv/estimators/rusinkiewicz.h"

#include <optional>
#include <string>

namespace curv {

const std::vector<MethodInfo>& available_methods() {
  static const std::vector<MethodInfo> methods = {
      {Method::robust, "robust", true, true, true,
       "Kalogerakis et al. 2007: robust M-estimation over all sample pairs of a region"},
      {Method::robust_edge, "robust-edge", true, false, true,
       "Kalogerakis et al. 2007: robust M-estimation over mesh-edge samples (meshes)"},
      {Method::rusinkiewicz, "rusinkiewicz", true, false, true,
       "Rusinkiewicz 2004: per-face tensor fit, area-weighted average (meshes)"},
      {Method::normal_cycle, "normal-cycle", true, false, false,
       "Cohen-Steiner & Morvan 2003: normal-cycle tensor over the one-ring (meshes)"},
      {Method::normal_cycle_ball, "normal-cycle-ball", true, false, false,
       "Cohen-Steiner & Morvan 2003: normal-cycle tensor over a ball of radius r (meshes)"},
      {Method::cubic, "cubic", true, true, true,
       "Goldfeather & Interrante 2004: cubic fit to positions and normals (two-ring / kNN)"},
  };
  return methods;
}

const MethodInfo& method_info(Method m) {
  const auto& methods = available_methods();
  const auto i = static_cast<size_t>(m);
  if (i >= methods.size()) throw UsageError("method_info: not a Method");
  return methods[i];
}

std::string_view name_of(Method m) { return method_info(m).name; }

Method parse_method(std::string_view name) {
  for (const auto& m : available_methods())
    if (m.name == name) return m.method;
  std::string known;
  for (const auto& m : available_methods())
    known += (known.empty() ? "" : ", ") + std::string(m.name);
  throw UsageError("unknown method '" + std::string(name) + "' (known: " + known + ")");
}

CurvatureField estimate_curvature(const Surface& surface, const EstimateOptions& options,
                                  const RunOptions& run, const MeshTopology* given) {
  const MethodInfo& info = method_info(options.method);
  const std::string name(info.name);
  if (surface.is_mesh() && !info.meshes)
    throw UsageError("method '" + name + "' does not handle triangle meshes");
  if (!surface.is_mesh() && !info.point_clouds)
    throw UsageError("method '" + name + "' needs a triangle mesh; the input is a point cloud");
  if (run.derivatives && !info.derivatives)
    throw UsageError("method '" + name + "' does not estimate curvature derivatives");

  std::optional<MeshTopology> built;
  const MeshTopology* topology = nullptr;
  if (surface.is_mesh()) {
    if (given != nullptr && given->num_vertices() != surface.num_vertices())
      throw UsageError("estimate_curvature: the topology given is not this mesh's");
    topology = given != nullptr ? given : &built.emplace(surface);
  }
  const bool is_robust = options.method == Method::robust || options.method == Method::robust_edge;
  const bool robust_input =
      !is_robust && options.robust_input_normals && options.robust.refine_normals > 0;
  // Every method but rusinkiewicz, and the section 3 normals, use the edge structures (the
  // vertex normals need only the vertex -> face lists): built first, before this call's arrays.
  if (topology != nullptr && (options.method != Method::rusinkiewicz || robust_input))
    detail::TopologyAccess::ensure_edges(*topology);
  NormalOptions normal_options = options.normals;
  if (is_robust && normal_options.method == NormalMethod::automatic && surface.is_mesh() &&
      !surface.has_normals())
    normal_options.method = options.robust.mesh_normals;
  std::vector<Vec3> normals = vertex_normals(surface, topology, normal_options);
  if (robust_input) {
    RunOptions rn;  // the threads; the derivatives and the progress are the method's
    rn.threads = run.threads;
    normals = robust_normals(surface, topology, normals, options.robust, rn);
  }

  switch (options.method) {
    case Method::robust:
    case Method::robust_edge: {
      RobustOptions ro = options.robust;
      ro.sampling =
          options.method == Method::robust ? RobustSampling::all_pairs : RobustSampling::edges;
      return robust_curvature(surface, topology, normals, ro, run);
    }
    case Method::rusinkiewicz: return rusinkiewicz_curvature(surface, *topology, normals, run);
    case Method::normal_cycle:
      return normal_cycle_curvature(surface, *topology, normals, options.normal_cycle, run);
    case Method::normal_cycle_ball:
      return normal_cycle_ball_curvature(surface, *topology, normals, options.normal_cycle_ball,
                                         run);
    case Method::cubic: return cubic_curvature(surface, topology, normals, options.cubic, run);
  }
  throw UsageError("estimate_curvature: not a Method");
}

}  // namespace curv
