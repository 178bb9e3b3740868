#include "curv/render/render.h"

#include "curv/core/error.h"

#include <chrono>
#include <optional>

namespace curv::render {

RenderOutput render_lines(Renderer& renderer, const Surface& mesh, const std::vector<Vec3>& normals,
                          const CurvatureField& field, const Camera& camera,
                          const RenderSettings& settings, const MeshTopology* given) {
  using clock = std::chrono::steady_clock;
  if (!mesh.is_mesh()) throw UsageError("line drawings need a triangle mesh, not a point cloud");
  if (normals.size() != mesh.positions.size())
    throw UsageError("render: one normal per vertex expected");
  if (given != nullptr && given->num_vertices() != mesh.num_vertices())
    throw UsageError("render: the topology given is not this mesh's");
  std::optional<MeshTopology> built;
  const MeshTopology& topology = given != nullptr ? *given : built.emplace(mesh);
  RenderOutput out;
  LineOptions lo = settings.lines;
  out.stats.feature_size_auto = !(lo.feature_size > 0.0);
  if (out.stats.feature_size_auto)
    lo.feature_size = feature_size(field, bounding_sphere(mesh.positions, mesh.faces));
  const double fs2 = lo.feature_size * lo.feature_size;
  out.stats.feature_size = lo.feature_size;
  out.stats.sc_threshold = lo.sc_threshold;
  out.stats.sc_test_threshold = lo.sc_threshold / fs2;
  out.stats.sc_fade = lo.fade ? lo.sc_fade / fs2 : 0.0;
  out.stats.rv_threshold = lo.rv_threshold / lo.feature_size;
  out.stats.ar_threshold = lo.ar_threshold / lo.feature_size;
  out.stats.ar_fade = lo.fade ? lo.ar_fade / lo.feature_size : 0.0;

  const auto t0 = clock::now();
  const ViewFields vf = view_fields(mesh.positions, normals, field, camera.eye, lo.threads);
  ApparentFields af;
  const bool want_ar = lo.enabled[static_cast<int>(LineType::apparent)];
  if (want_ar) af = apparent_fields(mesh, topology, vf, field, camera.eye, lo.threads);
  const auto t1 = clock::now();
  out.lines = extract_lines(mesh, topology, vf, field, lo, want_ar ? &af : nullptr);
  const auto t2 = clock::now();
  out.draw = renderer.draw(mesh, normals, out.lines, camera, settings.draw);
  out.stats.fields_seconds = std::chrono::duration<double>(t1 - t0).count();
  out.stats.lines_seconds = std::chrono::duration<double>(t2 - t1).count();
  out.stats.draw_seconds = out.draw.draw_seconds;
  out.stats.compose_seconds = out.draw.compose_seconds;
  for (int t = 0; t < kLineTypeCount; ++t) {
    LineTypeStats& s = out.stats.types[t];
    s.segments = out.lines.count[t];
    s.length = out.lines.length[t];
    s.ink = out.draw.ink[t];
    s.pixels = out.draw.pixels[t];
  }
  return out;
}

}  // namespace curv::render
