// Camera geometry, PNG output, the bitmap font and comparison sheets.
#include "curv/core/error.h"
#include "curv/render/camera.h"
#include "curv/render/image.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace curv::test {
namespace {

using namespace curv::render;

TEST(RenderCamera, TargetProjectsToTheImageCentreAndUpIsUp) {
  const BoundingSphere s{Vec3(1, 2, 3), 2.0};
  for (double el : {90.0, 45.0, 0.0, -30.0, -90.0}) {
    const Camera c = orbit_camera(s, 20.0, el, 0.0, 640, 480);
    const Vec3 q = c.project(s.center);
    EXPECT_NEAR(q.x(), 320.0, 1e-9);
    EXPECT_NEAR(q.y(), 240.0, 1e-9);
    EXPECT_GT(q.z(), 0.0);
    EXPECT_LT(q.z(), 1.0);
    // A point above the centre along the screen's up vector appears above it (smaller y).
    EXPECT_LT(c.project(s.center + 0.5 * c.up.normalized()).y(), 240.0);
    EXPECT_NEAR((c.eye - s.center).norm(), framing_distance(s, 640, 480, kDefaultFovY), 1e-12);
    // The whole sphere is between the near and far planes.
    const double along = (s.center - c.eye).dot(c.forward());
    EXPECT_LT(c.near_plane, along - s.radius);
    EXPECT_GT(c.far_plane, along + s.radius);
  }
  // Default view: from +z, +x to the right, +y up (rtsc's start).
  const Camera d = orbit_camera(s, kDefaultAzimuth, kDefaultElevation, 0.0, 640, 480);
  EXPECT_NEAR((d.eye - s.center).normalized().z(), 1.0, 1e-12);
  EXPECT_GT(d.project(s.center + Vec3(0.5, 0, 0)).x(), 320.0);
  EXPECT_LT(d.project(s.center + Vec3(0, 0.5, 0)).y(), 240.0);
}

TEST(RenderCamera, FramingPutsTheSilhouetteAtTheRequestedRadius) {
  const BoundingSphere s{Vec3::Zero(), 3.0};
  const Camera c = orbit_camera(s, 0.0, 0.0, 0.0, 500, 300);
  // The silhouette's tangent point at angle asin(R / d) from the axis.
  const double d = (c.eye - s.center).norm();
  const double a = std::asin(s.radius / d);
  const Vec3 f = c.forward(), side = f.cross(c.up).normalized();
  const Vec3 tangent =
      c.eye + std::sqrt(d * d - s.radius * s.radius) * (std::cos(a) * f + std::sin(a) * side);
  EXPECT_NEAR(std::abs(c.project(tangent).x() - 250.0), kDefaultFraming * 300, 1e-6);
  EXPECT_THROW(orbit_camera({Vec3::Zero(), 0.0}, 0, 0, 0, 10, 10), InputError);  // zero extent
  EXPECT_THROW(orbit_camera(s, 0, 0, 0, 0, 10), UsageError);
}

TEST(RenderCamera, LookAt) {
  const BoundingSphere s{Vec3::Zero(), 1.0};
  const Camera c = lookat_camera(Vec3(5, 0, 1), Vec3(0, 0, 1), s, 200, 100);
  const Vec3 q = c.project(Vec3(0, 0, 1));
  EXPECT_NEAR(q.x(), 100.0, 1e-9);
  EXPECT_NEAR(q.y(), 50.0, 1e-9);
  EXPECT_LT(c.project(Vec3(0, 0, 1.5)).y(), 50.0);  // z is up
  const Camera top = lookat_camera(Vec3(0, 0, 5), Vec3::Zero(), s, 200, 100);
  EXPECT_LT(top.project(Vec3(0, 0.5, 0)).y(), 50.0);  // straight down: +y is up
  EXPECT_THROW(lookat_camera(Vec3(1, 1, 1), Vec3(1, 1, 1), s, 10, 10), UsageError);
}

TEST(RenderCamera, BoundingSphereIgnoresUnreferencedVertices) {
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(100, 100, 100)};
  const BoundingSphere all = bounding_sphere(p);
  EXPECT_GT(all.radius, 80.0);
  const BoundingSphere used = bounding_sphere(p, {Face{0, 1, 2}});
  EXPECT_NEAR(used.center.x(), 1.0, 1e-15);
  EXPECT_NEAR(used.radius, std::sqrt(2.0), 1e-15);
}

TEST(RenderImage, PngRoundTripIsExactAndAtomic) {
  Image img(37, 21, {1, 1, 1});
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(7 * x), p[1] = static_cast<std::uint8_t>(11 * y),
      p[2] = static_cast<std::uint8_t>(x ^ y), p[3] = 255;
    }
  const auto dir = temp_dir();
  const std::string path = (dir / "a.png").string();
  write_png(path, img);
  const Image back = read_png(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgba, img.rgba);
  // Only the PNG in the directory: no temporary left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(write_png((dir / "no" / "such" / "dir.png").string(), img), OutputError);
  EXPECT_THROW(read_png((dir / "missing.png").string()), InputError);
}

TEST(RenderImage, TextAndSheets) {
  Image a(60, 40, {1, 1, 1}), b(50, 30, {0, 0, 0});
  const Image sheet = side_by_side({a, b}, {"robust", "rusinkiewicz"}, 8, 1);
  EXPECT_EQ(sheet.width, 60 + 8 + 50);
  EXPECT_EQ(sheet.height, 40 + text_height(1) + 4);
  // The second image is copied below the label strip.
  EXPECT_EQ(sheet.pixel(68 + 10, 11 + 5)[0], 0);
  // Labels are drawn in black in the strip: "robust" is 6 glyphs wide.
  int dark = 0;
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 60; ++x) dark += sheet.pixel(x, y)[0] < 128;
  EXPECT_GT(dark, 30);
  EXPECT_EQ(text_width("robust", 2), 6 * 12 - 2);
  // A glyph has the shape drawn: 'I' is a vertical bar with serifs at scale 1.
  Image t(5, 7, {1, 1, 1});
  draw_text(t, 0, 0, "I", 1, {0, 0, 0});
  EXPECT_EQ(t.pixel(2, 3)[0], 0);
  EXPECT_EQ(t.pixel(0, 3)[0], 255);
  EXPECT_EQ(t.pixel(1, 0)[0], 0);
}

}  // namespace
}  // namespace curv::test
