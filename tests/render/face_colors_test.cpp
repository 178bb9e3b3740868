// Per-face colours (segmentation pictures): each region of a box shows in its own colour, flat
// shading keeps a face uniform, and a wrong-sized colour array is refused.
#include "render_test_util.h"

#include "curv/core/error.h"

#include <gtest/gtest.h>

#include <set>

namespace curv::test {
namespace {

TEST(RenderFaceColors, RegionsOfABoxShowInTheirColours) {
  const GeneratedSurface g = generate(AnalyticSurface::box, 3000);
  Scene sc;
  sc.mesh = g.mesh;
  sc.field.vertices.resize(g.mesh.positions.size());
  for (const auto& t : g.truth) sc.normals.push_back(t.normal);
  // Six pure colours, one per side of the box.
  const render::Rgb palette[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
  render::RenderSettings settings;
  settings.lines.enabled = {};
  for (int region : g.face_region) settings.draw.face_colors.push_back(palette[region]);
  settings.draw.flat_shading = true;
  render::Renderer renderer;
  // Looking at a corner shows three sides.
  const auto cam = default_camera(sc.mesh, 300, 300, 35.0, 30.0);
  const auto out = render_scene(renderer, sc, cam, settings);
  std::set<std::array<int, 3>> hues;
  int colored = 0;
  for (int y = 0; y < out.draw.image.height; ++y)
    for (int x = 0; x < out.draw.image.width; ++x) {
      const auto* p = out.draw.image.pixel(x, y);
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;  // background
      ++colored;
      // Unshaded colours: each channel is either 0 or the full value of the face's colour.
      hues.insert({p[0] > 127, p[1] > 127, p[2] > 127});
    }
  EXPECT_GT(colored, 10000);
  EXPECT_EQ(hues.size(), 3u) << "three sides of the box, three colours";
  settings.draw.face_colors.pop_back();
  EXPECT_THROW(render_scene(renderer, sc, cam, settings), UsageError);
}

}  // namespace
}  // namespace curv::test
