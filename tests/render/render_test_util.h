#pragma once
// Helpers shared by the render tests: analytic meshes with exact or estimated curvature, and
// measurements on coverage images.
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/normals/normals.h"
#include "curv/render/render.h"
#include "curv/surfaces/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace curv::test {

// The analytic surfaces of ground_truth.h: torus R = 4, r = 1; bump sigma = 0.25.
inline constexpr double kTorusR = 4.0, kTorusr = 1.0, kBumpSigma = 0.25;

// A mesh with the curvature field and normals the renderer takes.
struct Scene {
  Surface mesh;
  CurvatureField field;
  std::vector<Vec3> normals;
};

// The exact curvature, frames and derivative tensor of a generated surface as a field.
inline CurvatureField truth_field(const GeneratedSurface& g) {
  CurvatureField f;
  f.has_derivatives = true;
  f.vertices.resize(g.truth.size());
  for (size_t i = 0; i < g.truth.size(); ++i) {
    const TruthVertex& t = g.truth[i];
    VertexCurvature& v = f.vertices[i];
    v.k1 = t.k1;
    v.k2 = t.k2;
    v.d1 = t.d1;
    v.d2 = t.d2;
    v.normal = t.normal;
    v.dcurv = t.has_dcurv ? t.dcurv : std::array<double, 4>{0, 0, 0, 0};
    v.status = VertexStatus::ok;
  }
  return f;
}

inline GeneratedSurface generate(AnalyticSurface s, int vertices, double noise = 0.0) {
  GenerateOptions o;
  o.surface = s;
  o.vertices = vertices;
  o.noise = noise;
  return generate_surface(o);
}

// Exact geometry: truth curvature and truth normals.
inline Scene truth_scene(const GeneratedSurface& g) {
  Scene sc;
  sc.mesh = g.mesh;
  sc.field = truth_field(g);
  for (const auto& t : g.truth) sc.normals.push_back(t.normal);
  return sc;
}
inline Scene truth_scene(AnalyticSurface s, int vertices) {
  return truth_scene(generate(s, vertices));
}

// What `curv render` does: Max (1999) normals and an estimator with derivatives.
inline Scene estimated_scene(const Surface& mesh, const std::string& method = "rusinkiewicz") {
  Scene sc;
  sc.mesh = mesh;
  const MeshTopology topo(mesh);
  sc.normals = vertex_normals(mesh, &topo);
  EstimateOptions eo;
  eo.method = parse_method(method);
  RunOptions run;
  run.derivatives = true;
  sc.field = estimate_curvature(mesh, eo, run);
  return sc;
}

inline render::RenderOutput render_scene(render::Renderer& r, const Scene& sc,
                                         const render::Camera& cam,
                                         const render::RenderSettings& settings) {
  return render::render_lines(r, sc.mesh, sc.normals, sc.field, cam, settings);
}

inline render::Camera default_camera(const Surface& mesh, int w, int h,
                                     double az = render::kDefaultAzimuth,
                                     double el = render::kDefaultElevation) {
  return render::orbit_camera(render::bounding_sphere(mesh.positions, mesh.faces), az, el, 0.0, w,
                              h);
}

// Settings with only the given line types.
inline render::RenderSettings only(std::initializer_list<render::LineType> types) {
  render::RenderSettings s;
  s.lines.enabled.fill(false);
  for (auto t : types) s.lines.enabled[static_cast<int>(t)] = true;
  return s;
}

inline const std::vector<float>& coverage(const render::RenderOutput& o, render::LineType t) {
  return o.draw.coverage[static_cast<int>(t)];
}

// Coverage-weighted mean distance of a coverage image's pixels (centres at +0.5) from (cx, cy),
// and the coverage-weighted fraction within [lo, hi].
struct RadialStats {
  double mean = 0.0, total = 0.0, fraction_in = 0.0;
  double min_r = 1e300, max_r = 0.0;  // over pixels above the PNG threshold
};
inline RadialStats radial(const std::vector<float>& cov, int w, int h, double cx, double cy,
                          double lo = 0.0, double hi = 1e300) {
  RadialStats s;
  double in = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double c = cov[static_cast<size_t>(y) * w + x];
      if (c <= 0.0) continue;
      const double r = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      s.mean += c * r;
      s.total += c;
      if (r >= lo && r <= hi) in += c;
      if (c > render::kPixelCoverageThreshold) {
        s.min_r = std::min(s.min_r, r);
        s.max_r = std::max(s.max_r, r);
      }
    }
  if (s.total > 0.0) {
    s.mean /= s.total;
    s.fraction_in = in / s.total;
  }
  return s;
}

//! Follows renders made with a rising threshold and fails where one adds ink of `type` to the
//! previous one: in total, in line length, or at any pixel (coverage up by more than 1e-3).
class NoInkAdded {
 public:
  explicit NoInkAdded(render::LineType type) : type_(type) {}
  void next(const render::RenderOutput& out) {
    const int t = static_cast<int>(type_);
    const std::vector<float>& cov = out.draw.coverage[t];
    EXPECT_LE(out.draw.ink[t], ink_);
    EXPECT_LE(out.lines.length[t], length_ + 1e-12);
    if (!coverage_.empty()) {
      int added = 0;
      for (size_t i = 0; i < cov.size(); ++i) added += cov[i] > coverage_[i] + 1e-3f;
      EXPECT_EQ(added, 0) << "pixels with more ink than at the lower threshold";
    }
    coverage_ = cov;
    ink_ = out.draw.ink[t];
    length_ = out.lines.length[t];
  }

 private:
  render::LineType type_;
  std::vector<float> coverage_;
  double ink_ = 1e300, length_ = 1e300;
};

}  // namespace curv::test
