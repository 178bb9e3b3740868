// The targets of the render issue: noise robustness of suggestive contours (the paper's Fig. 13)
// and, as a disabled timing run, the cost of a 1M-triangle drawing once curvature is known.
#include "render/render_test_util.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

namespace curv::test {
namespace {

using render::LineType;

// A sphere of ~10K vertices with 10% noise (displacements of 0.1 x the median edge length), the
// default view at 820x668, the feature size fixed to the clean sphere's: every suggestive-contour
// pixel is spurious (a sphere has none). The robust estimator draws at most 10% of what
// Rusinkiewicz's draws with the same normals, camera and thresholds, and its contour circle stays
// within 1% of the clean one's radius. (The reference renderer rtsc draws about 6,900 spurious
// pixels there with Rusinkiewicz's estimate.)
TEST(RenderTargets, NoisySphereRobustDrawsAtMostATenthOfTheSpuriousSuggestiveContours) {
  constexpr int kW = 820, kH = 668;
  constexpr double kMaxRatio = 0.10, kRadiusTol = 0.01;
  render::Renderer r;
  const Surface clean = generate(AnalyticSurface::sphere, 10000).mesh;
  const Surface noisy = generate(AnalyticSurface::sphere, 10000, 0.1).mesh;
  const Scene clean_sc = estimated_scene(clean);
  const double fs =
      render::feature_size(clean_sc.field, render::bounding_sphere(clean.positions, clean.faces));
  EXPECT_NEAR(fs, 0.01, 1e-6);  // 0.01 / k10 with k = 1
  render::RenderSettings s;     // contours, suggestive contours, boundaries; rtsc's thresholds
  s.lines.feature_size = fs;
  // One camera for all: the clean sphere's default framing.
  const auto cam = default_camera(clean, kW, kH);
  const Vec3 c = cam.project(Vec3::Zero());
  const auto contour_radius = [&](const render::RenderOutput& o) {
    return radial(coverage(o, LineType::contour), kW, kH, c.x(), c.y()).mean;
  };
  const double clean_r = contour_radius(render_scene(r, clean_sc, cam, s));
  long long px[2] = {0, 0};
  const char* methods[2] = {"robust", "rusinkiewicz"};
  for (int k = 0; k < 2; ++k) {
    const Scene sc = estimated_scene(noisy, methods[k]);
    const auto out = render_scene(r, sc, cam, s);
    px[k] = out.draw.pixels[static_cast<int>(LineType::suggestive)];
    const double rad = contour_radius(out);
    std::printf(
        "noisy sphere, %s: %lld suggestive-contour pixels (ink %.0f), contour radius %.2f px "
        "(clean %.2f, %+.2f%%)\n",
        methods[k], px[k], out.draw.ink[static_cast<int>(LineType::suggestive)], rad, clean_r,
        100.0 * (rad / clean_r - 1.0));
    if (k == 0) {
      EXPECT_NEAR(rad / clean_r, 1.0, kRadiusTol);
    }
  }
  ASSERT_GT(px[1], 500)
      << "the noise must give Rusinkiewicz's estimate spurious contours to compare";
  EXPECT_LE(static_cast<double>(px[0]), kMaxRatio * static_cast<double>(px[1]));
}

// The 1M-triangle budget of the issue (under 3 s for a 1024x1024 PNG once curvature is known).
// Run with --gtest_also_run_disabled_tests; prints the times, asserts nothing about them.
TEST(RenderTargets, DISABLED_MillionTriangleRenderTiming) {
  using clock = std::chrono::steady_clock;
  const GeneratedSurface g = generate(AnalyticSurface::torus, 500000);
  const Scene sc = truth_scene(g);
  const auto t0 = clock::now();
  const MeshTopology topo(sc.mesh);
  const double t_topo = std::chrono::duration<double>(clock::now() - t0).count();
  render::Renderer r;
  const auto cam = default_camera(sc.mesh, 1024, 1024, render::kDefaultAzimuth, 15.0);
  const auto path = (temp_dir() / "million.png").string();
  for (int run = 0; run < 3; ++run) {
    const auto t1 = clock::now();
    const auto out = render::render_lines(r, sc.mesh, sc.normals, sc.field, cam,
                                          render::RenderSettings{}, &topo);
    const auto t2 = clock::now();
    render::write_png(path, out.draw.image);
    const auto t3 = clock::now();
    const double render_s = std::chrono::duration<double>(t2 - t1).count();
    const double png_s = std::chrono::duration<double>(t3 - t2).count();
    std::printf(
        "%d triangles at 1024x1024, run %d: topology %.3f s (once), fields %.3f s, lines %.3f s, "
        "draw %.3f s, compose %.3f s, png %.3f s; render + png %.3f s\n",
        sc.mesh.num_faces(), run, t_topo, out.stats.fields_seconds, out.stats.lines_seconds,
        out.stats.draw_seconds, out.stats.compose_seconds, png_s, render_s + png_s);
    EXPECT_GT(out.draw.pixels[static_cast<int>(LineType::contour)], 1000);
  }
  EXPECT_GE(sc.mesh.num_faces(), 1000000);
}

}  // namespace
}  // namespace curv::test
