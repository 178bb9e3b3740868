// The pieces of the report's pictures: the diverging colour map (the PLY's), the colour-bar legend
// (each gradient row has the colour of the value it stands for), contact-sheet layout, and
// per-vertex colours in the renderer's mesh pass.
#include "render/render_test_util.h"

#include "curv/core/error.h"
#include "curv/io/colormap.h"
#include "curv/render/colormap.h"
#include "curv/render/sheet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace curv::test {
namespace {

// One 8-bit level: colours go through bytes, so they can be compared exactly or to a level.
constexpr double kByte = 1.0 / 255.0;

std::array<int, 3> rgb_at(const render::Image& im, int x, int y) {
  const auto* p = im.pixel(x, y);
  return {p[0], p[1], p[2]};
}
std::array<int, 3> bytes(render::Rgb c) {
  return {render::to_byte(c.r), render::to_byte(c.g), render::to_byte(c.b)};
}

TEST(Colormap, DivergingIsThePlyMap) {
  const double limit = 2.5;
  for (double v : {-10.0, -2.5, -1.0, -0.1, 0.0, 0.3, 1.7, 2.5, 40.0}) {
    const auto want = diverging_color(v, limit);
    EXPECT_EQ(bytes(render::diverging(v, limit)), (std::array<int, 3>{want[0], want[1], want[2]}))
        << v;
  }
  // Ends and middle: red (convex), white, blue (concave); saturated beyond the clamp.
  EXPECT_EQ(bytes(render::diverging(2.5, limit)), (std::array<int, 3>{181, 5, 38}));
  EXPECT_EQ(bytes(render::diverging(0.0, limit)), (std::array<int, 3>{247, 247, 247}));
  EXPECT_EQ(bytes(render::diverging(-2.5, limit)), (std::array<int, 3>{59, 77, 191}));
  EXPECT_EQ(bytes(render::diverging(100.0, limit)), bytes(render::diverging(2.5, limit)));
  const auto colors =
      render::diverging_colors({1.0, std::numeric_limits<double>::quiet_NaN()}, limit);
  EXPECT_EQ(bytes(colors[1]), bytes(render::kMissingColor));
  EXPECT_THROW(render::diverging(1.0, 0.0), UsageError);
  EXPECT_THROW(render::diverging(1.0, std::numeric_limits<double>::quiet_NaN()), UsageError);
}

TEST(Colormap, TickLabels) {
  EXPECT_EQ(render::tick_label(0.5), "0.5");
  EXPECT_EQ(render::tick_label(-0.0), "0");
  EXPECT_EQ(render::tick_label(2.597), "2.6");
  EXPECT_EQ(render::tick_label(-1.2985), "-1.3");
  EXPECT_EQ(render::tick_label(3.2e-5), "3.2e-05");
}

// Every gradient row shows exactly the colour of the value it stands for; the ticks sit at
// +-limit, +-limit/2 and 0; labels are drawn; the N/A swatch keeps the geometry unchanged.
TEST(Colormap, BarRowsShowTheirValues) {
  render::ColorBar bar;
  bar.limit = 0.8;
  bar.title = "H";
  const int w = render::color_bar_width(bar), h = 200;
  render::Image im(w, h, {0.3, 0.3, 0.3});
  const render::BarRect r = render::draw_color_bar(im, 0, 0, h, bar);
  ASSERT_GT(r.height, 100);
  ASSERT_LE(r.x + r.width, w);
  for (int row = 0; row < r.height; ++row) {
    const double v = bar.limit * (1.0 - 2.0 * (row + 0.5) / r.height);
    for (int x = r.x; x < r.x + r.width; ++x)
      ASSERT_EQ(rgb_at(im, x, r.y + row), bytes(render::diverging(v, bar.limit))) << row;
  }
  // The frame and the ticks are black.
  EXPECT_EQ(rgb_at(im, r.x - 1, r.y + r.height / 2), (std::array<int, 3>{0, 0, 0}));
  const int tick_x = r.x + r.width + 2;
  for (double frac : {0.0, 0.25, 0.5, 0.75}) {
    const int row = static_cast<int>(std::floor(frac * r.height));
    EXPECT_EQ(rgb_at(im, tick_x, r.y + row), (std::array<int, 3>{0, 0, 0})) << frac;
  }
  EXPECT_EQ(rgb_at(im, tick_x, r.y + r.height - 1), (std::array<int, 3>{0, 0, 0}));
  // Labels: black pixels right of the ticks, and a different limit draws different labels over
  // the very same gradient.
  int ink = 0;
  for (int y = 0; y < h; ++y)
    for (int x = tick_x + 5; x < w; ++x) ink += rgb_at(im, x, y) == std::array<int, 3>{0, 0, 0};
  EXPECT_GT(ink, 50);
  render::ColorBar other = bar;
  other.limit = 0.4;
  other.show_missing = true;
  render::Image im2(w, h, {0.3, 0.3, 0.3});
  const render::BarRect r2 = render::draw_color_bar(im2, 0, 0, h, other);
  EXPECT_EQ(r2.y, r.y);
  EXPECT_EQ(r2.height, r.height);
  EXPECT_NE(im.rgba, im2.rgba);
  for (int row = 0; row < r.height; ++row)
    EXPECT_EQ(rgb_at(im, r.x + 3, r.y + row), rgb_at(im2, r.x + 3, r.y + row));
  // The swatch is grey under the gradient.
  bool grey = false;
  for (int y = r.y + r.height + 2; y < h; ++y)
    grey |= rgb_at(im2, r.x + 3, y) == bytes(render::kMissingColor);
  EXPECT_TRUE(grey);
  render::Image tiny(w, 30);
  EXPECT_THROW(render::draw_color_bar(tiny, 0, 0, 30, bar), UsageError);
  other.limit = -1.0;
  EXPECT_THROW(render::draw_color_bar(im2, 0, 0, h, other), UsageError);
}

TEST(Colormap, WithColorBarKeepsTheMap) {
  render::Image map(120, 100, {0.0, 1.0, 0.0});
  render::ColorBar bar;
  bar.limit = 1.0;
  render::BarRect r;
  const render::Image out = render::with_color_bar(map, bar, &r);
  EXPECT_EQ(out.width, 120 + render::color_bar_width(bar));
  EXPECT_EQ(out.height, 100);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 120; ++x) ASSERT_EQ(rgb_at(out, x, y), (std::array<int, 3>{0, 255, 0}));
  EXPECT_GE(r.x, 120);
  EXPECT_EQ(rgb_at(out, r.x, r.y),
            bytes(render::diverging(bar.limit * (1.0 - 1.0 / r.height), 1.0)));
}

TEST(Sheet, GridLayoutAndLabels) {
  std::vector<render::Image> panels;
  std::vector<std::string> labels;
  for (int i = 0; i < 5; ++i) {
    panels.emplace_back(50 + 10 * i, 40 + 5 * i, render::Rgb{0.1 * i, 0.5, 0.9});
    labels.push_back("P" + std::to_string(i));
  }
  render::SheetOptions o;
  o.columns = 2;
  const render::Sheet s = render::contact_sheet(panels, labels, o);
  ASSERT_EQ(s.panels.size(), 5u);
  // Columns as wide as their widest panel, rows as tall as their tallest.
  EXPECT_EQ(s.panels[0].x, s.panels[2].x);
  EXPECT_EQ(s.panels[1].x, s.panels[3].x);
  EXPECT_EQ(s.panels[0].y, s.panels[1].y);
  EXPECT_EQ(s.panels[1].x, o.gap + 90 + o.gap);  // column 0 holds panels 0, 2, 4 (widest 90)
  const int strip = render::text_height(o.label_scale) + 4 * o.label_scale;
  EXPECT_EQ(s.panels[2].y, s.panels[0].y + 45 + o.gap + strip);  // row 0's tallest: panel 1, 45
  EXPECT_EQ(s.image.width, o.gap + 90 + o.gap + 80 + o.gap);
  for (size_t i = 0; i < panels.size(); ++i) {
    const auto& p = s.panels[i];
    EXPECT_EQ(p.width, panels[i].width);
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x)
        ASSERT_EQ(rgb_at(s.image, p.x + x, p.y + y), rgb_at(panels[i], x, y));
    // The label: dark pixels in the strip above the panel.
    int ink = 0;
    for (int y = p.y - strip; y < p.y; ++y)
      for (int x = p.x; x < p.x + p.width; ++x) ink += rgb_at(s.image, x, y)[0] == 0;
    EXPECT_GT(ink, 10) << i;
  }
  labels.pop_back();
  EXPECT_THROW(render::contact_sheet(panels, labels, o), UsageError);
  EXPECT_THROW(render::contact_sheet({}, {}, o), UsageError);
}

// Vertex colours are interpolated across the triangles; flat colours stay exact with shading
// `none`, and Lambert shading is 1 where the surface faces the eye.
TEST(VertexColors, DrawnAndInterpolated) {
  const Scene sc = truth_scene(AnalyticSurface::sphere, 2000);
  render::Renderer renderer;
  const render::Camera cam = default_camera(sc.mesh, 200, 200);
  render::DrawOptions d;
  d.shading = render::Shading::none;
  const render::Rgb red{1.0, 0.0, 0.0}, blue{0.0, 0.0, 1.0};
  for (const Vec3& p : sc.mesh.positions) d.vertex_colors.push_back(p.x() > 0.0 ? red : blue);
  const render::DrawResult r = renderer.draw(sc.mesh, sc.normals, {}, cam, d);
  // The default view looks down -z with +x to the right: left half blue, right half red.
  EXPECT_EQ(rgb_at(r.image, 60, 100), (std::array<int, 3>{0, 0, 255}));
  EXPECT_EQ(rgb_at(r.image, 140, 100), (std::array<int, 3>{255, 0, 0}));
  // Along the middle column the colours blend (interpolation, not nearest vertex).
  bool blended = false;
  for (int y = 60; y < 140; ++y) {
    const auto c = rgb_at(r.image, 100, y);
    blended |= c[0] > 40 && c[2] > 40;
  }
  EXPECT_TRUE(blended);
  // Lambert: full brightness at the centre, darker toward the silhouette.
  d.shading = render::Shading::lambert;
  d.vertex_colors.assign(sc.mesh.positions.size(), render::Rgb{0.8, 0.6, 0.4});
  const render::DrawResult l = renderer.draw(sc.mesh, sc.normals, {}, cam, d);
  const auto centre = rgb_at(l.image, 100, 100);
  EXPECT_NEAR(centre[0] / 255.0, 0.8, 2 * kByte);
  EXPECT_NEAR(centre[1] / 255.0, 0.6, 2 * kByte);
  EXPECT_LT(rgb_at(l.image, 100, 100 - 85)[0], centre[0] - 40);
  // Sizes are checked; face and vertex colours exclude each other.
  d.vertex_colors.pop_back();
  EXPECT_THROW(renderer.draw(sc.mesh, sc.normals, {}, cam, d), UsageError);
  d.vertex_colors.assign(sc.mesh.positions.size(), red);
  d.face_colors.assign(sc.mesh.faces.size(), blue);
  EXPECT_THROW(renderer.draw(sc.mesh, sc.normals, {}, cam, d), UsageError);
  // Without them, the surface colour as before.
  d.vertex_colors.clear();
  d.face_colors.clear();
  d.shading = render::Shading::none;
  const render::DrawResult plain = renderer.draw(sc.mesh, sc.normals, {}, cam, d);
  EXPECT_EQ(rgb_at(plain.image, 100, 100), (std::array<int, 3>{255, 255, 255}));
}

}  // namespace
}  // namespace curv::test
