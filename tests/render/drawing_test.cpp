// Rendered pictures of analytic meshes: facts of the theory (DeCarlo et al. 2003) checked on
// pixels and on the extracted lines, hidden lines, invariances.
#include "render/render_test_util.h"

#include "curv/core/error.h"
#include "curv/render/svg.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace curv::test {
namespace {

using render::LineType;

constexpr int kW = 400, kH = 300;  // small images keep the suite fast

long long pixels(const render::RenderOutput& o, LineType t) {
  return o.draw.pixels[static_cast<int>(t)];
}
double ink(const render::RenderOutput& o, LineType t) { return o.draw.ink[static_cast<int>(t)]; }

// Sphere, ellipsoid (several views) and the torus seen along its axis: convex everywhere along
// the view (kr > 0), so contours and no suggestive contours at all; with the exact curvature
// and with Rusinkiewicz's estimate on clean meshes.
TEST(RenderDrawing, ConvexAlongTheViewMeansNoSuggestiveContours) {
  render::Renderer r;
  struct Case {
    AnalyticSurface s;
    double az, el;
  };
  const Case cases[] = {
      {AnalyticSurface::sphere, render::kDefaultAzimuth, render::kDefaultElevation},
      {AnalyticSurface::sphere, 30.0, 10.0},
      {AnalyticSurface::ellipsoid, render::kDefaultAzimuth, render::kDefaultElevation},
      {AnalyticSurface::ellipsoid, 30.0, 20.0},
      {AnalyticSurface::ellipsoid, 120.0, -50.0},
      {AnalyticSurface::torus, render::kDefaultAzimuth, render::kDefaultElevation}};
  for (const Case& c : cases) {
    const GeneratedSurface g = generate(c.s, 10000);
    for (int est = 0; est < 2; ++est) {
      const Scene sc = est ? estimated_scene(g.mesh) : truth_scene(g);
      const auto cam = default_camera(sc.mesh, kW, kH, c.az, c.el);
      const auto out = render_scene(r, sc, cam, render::RenderSettings{});
      SCOPED_TRACE(std::string(name_of(c.s)) + " az " + std::to_string(c.az) + " el " +
                   std::to_string(c.el) + (est ? " rusinkiewicz" : " truth"));
      EXPECT_GT(pixels(out, LineType::contour), 500);
      EXPECT_EQ(out.lines.count[static_cast<int>(LineType::suggestive)], 0);
      EXPECT_EQ(pixels(out, LineType::suggestive), 0);
      EXPECT_EQ(ink(out, LineType::suggestive), 0.0);
    }
  }
}

// The unit sphere at the default view: the contour circle's radius in pixels is the camera's
// projection of the sphere's silhouette, f R / sqrt(d^2 - R^2), within 1%.
TEST(RenderDrawing, SphereContourRadiusMatchesProjection) {
  render::Renderer r;
  const Scene sc = estimated_scene(generate(AnalyticSurface::sphere, 10000).mesh);
  const int w = 820, h = 668;
  const auto cam = default_camera(sc.mesh, w, h);
  const auto out = render_scene(r, sc, cam, only({LineType::contour}));
  const double d = cam.eye.norm();  // the sphere's centre is the origin
  const double expected = cam.focal_pixels() / std::sqrt(d * d - 1.0);
  const Vec3 c = cam.project(Vec3::Zero());
  const RadialStats rs = radial(coverage(out, LineType::contour), w, h, c.x(), c.y());
  EXPECT_NEAR(rs.mean / expected, 1.0, 0.01);
  // The default framing puts the bounding sphere's silhouette at 45% of the smaller side.
  const auto bs = render::bounding_sphere(sc.mesh.positions, sc.mesh.faces);
  const double dbs = (cam.eye - bs.center).norm();
  EXPECT_NEAR(cam.focal_pixels() * bs.radius / std::sqrt(dbs * dbs - bs.radius * bs.radius),
              render::kDefaultFraming * h, 1e-9);
  // One thin circle: every inked pixel within a line width of it.
  EXPECT_GT(rs.min_r, expected - 3.0);
  EXPECT_LT(rs.max_r, expected + 3.0);
  // SVG: the contour chains into a few polylines on the circle, as long as the circle.
  const auto polys = render::visible_polylines(out.lines, cam, out.draw);
  ASSERT_GE(polys.size(), 1u);
  EXPECT_LE(polys.size(), 3u);
  double len = 0.0;
  for (const auto& pl : polys) {
    EXPECT_EQ(pl.type, LineType::contour);
    for (size_t i = 0; i < pl.points.size(); ++i) {
      EXPECT_NEAR((pl.points[i] - Eigen::Vector2d(c.x(), c.y())).norm(), expected, 1.0);
      if (i) len += (pl.points[i] - pl.points[i - 1]).norm();
    }
  }
  EXPECT_NEAR(len / (2.0 * 3.14159265358979 * expected), 1.0, 0.01);
}

// Ridges (Ohtake et al. 2004, rtsc's test) of the ellipsoid, with the exact curvature and no
// threshold: they lie on its symmetry planes (by symmetry the derivative of k1 along its line of
// curvature vanishes there). A convex surface has no valleys (k2 < 0 nowhere).
TEST(RenderDrawing, EllipsoidRidgesLieOnSymmetryPlanesAndItHasNoValleys) {
  render::Renderer r;
  const Scene sc = truth_scene(AnalyticSurface::ellipsoid, 20000);
  for (double el : {90.0, 20.0}) {
    const auto cam = default_camera(sc.mesh, kW, kH, 30.0, el);
    render::RenderSettings s = only({LineType::ridge, LineType::valley});
    s.lines.rv_threshold = 0.0;
    s.lines.feature_size = 0.02;
    const auto out = render_scene(r, sc, cam, s);
    EXPECT_GT(out.lines.count[static_cast<int>(LineType::ridge)], 100);
    EXPECT_GT(pixels(out, LineType::ridge), 200);
    EXPECT_EQ(out.lines.count[static_cast<int>(LineType::valley)], 0);
    for (const auto& seg : out.lines.segments) {
      const Vec3 m = 0.5 * (seg.p[0] + seg.p[1]);
      // Distance to the nearest symmetry plane in the normalised coordinates x/a, y/b, z/c
      // (semi-axes 1.5, 1, 0.75); the mesh's edges are about 0.03 long there.
      const double d = std::min({std::abs(m.x() / 1.5), std::abs(m.y()), std::abs(m.z() / 0.75)});
      EXPECT_LT(d, 0.05);
    }
    // rtsc's default threshold (0.1 / fs, with the automatic fs) keeps none of them here: the
    // ellipsoid's curvature never exceeds it.
    render::RenderSettings d = only({LineType::ridge});
    EXPECT_EQ(render_scene(r, sc, cam, d).lines.count[static_cast<int>(LineType::ridge)], 0);
  }
}

// A Gaussian bump z = exp(-rho^2 / 2 s^2) seen from above: one suggestive-contour circle, at the
// inflection circle rho = s (within 3%), in 3D and in the picture.
TEST(RenderDrawing, GaussianBumpHasOneSuggestiveCircleAtSigma) {
  render::Renderer r;
  const GeneratedSurface g = generate(AnalyticSurface::gaussian_bump, 20000);
  for (int est = 0; est < 2; ++est) {
    SCOPED_TRACE(est ? "rusinkiewicz" : "truth");
    const Scene sc = est ? estimated_scene(g.mesh) : truth_scene(g);
    const auto cam = default_camera(sc.mesh, kW, kH);
    const auto out = render_scene(r, sc, cam, only({LineType::suggestive}));
    int n = 0;
    for (const auto& s : out.lines.segments) {
      if (s.type != LineType::suggestive) continue;
      for (const Vec3& p : s.p) EXPECT_NEAR(std::hypot(p.x(), p.y()) / kBumpSigma, 1.0, 0.03);
      ++n;
    }
    EXPECT_GT(n, 50);
    // In the picture: the circle rho = s at height exp(-1/2), projected.
    const double zs = std::exp(-0.5);
    const Vec3 c = cam.project(Vec3(0, 0, zs));
    double expected = 0.0;
    for (int k = 0; k < 16; ++k) {
      const double a = 2.0 * 3.14159265358979 * k / 16;
      const Vec3 q = cam.project(Vec3(kBumpSigma * std::cos(a), kBumpSigma * std::sin(a), zs));
      expected += std::hypot(q.x() - c.x(), q.y() - c.y()) / 16;
    }
    const RadialStats rs = radial(coverage(out, LineType::suggestive), kW, kH, c.x(), c.y(),
                                  0.97 * expected - 2.0, 1.03 * expected + 2.0);
    EXPECT_GT(pixels(out, LineType::suggestive), 100);
    EXPECT_NEAR(rs.mean / expected, 1.0, 0.03);
    EXPECT_GT(rs.fraction_in, 0.999);  // one circle: all the ink is in that annulus
  }
}

// The torus at 15 degrees of elevation: suggestive contours exist and continue the inner
// contour where it ends (where it turns away and is trimmed), nowhere else.
TEST(RenderDrawing, TorusAt15DegreesHasSuggestiveContoursOnlyNearInnerContourEnds) {
  render::Renderer r;
  const GeneratedSurface g = generate(AnalyticSurface::torus, 20000);
  for (int est = 0; est < 2; ++est) {
    SCOPED_TRACE(est ? "rusinkiewicz" : "truth");
    const Scene sc = est ? estimated_scene(g.mesh) : truth_scene(g);
    const auto cam = default_camera(sc.mesh, kW, kH, render::kDefaultAzimuth, 15.0);
    const auto out = render_scene(r, sc, cam, render::RenderSettings{});
    EXPECT_GT(pixels(out, LineType::suggestive), 50);
    // The ends of the inner contour: the trimmed endpoints (key -1) of contour pieces on the
    // inner half of the torus (distance to the axis < R), leftmost and rightmost on screen.
    double xl = 1e300, xr = -1e300;
    Vec3 pl, pr;
    for (const auto& s : out.lines.segments) {
      if (s.type != LineType::contour) continue;
      for (int e = 0; e < 2; ++e) {
        if (s.key[e] != -1 || std::hypot(s.p[e].x(), s.p[e].y()) > kTorusR) continue;
        const double x = cam.project(s.p[e]).x();
        if (x < xl) xl = x, pl = s.p[e];
        if (x > xr) xr = x, pr = s.p[e];
      }
    }
    ASSERT_LT(xl, xr) << "no trimmed inner contour";
    const double span = xr - xl;
    const Vec3 ql = cam.project(pl), qr = cam.project(pr);
    const auto near_an_end = [&](double x, double y) {
      return std::min(std::hypot(x - ql.x(), y - ql.y()), std::hypot(x - qr.x(), y - qr.y()));
    };
    int n = 0;
    for (const auto& s : out.lines.segments) {
      if (s.type != LineType::suggestive) continue;
      ++n;
      const Vec3 m = 0.5 * (s.p[0] + s.p[1]);
      EXPECT_LT(std::hypot(m.x(), m.y()), kTorusR) << "suggestive contour on the outer half";
    }
    // What is drawn (hidden lines removed): only near the two ends, in the picture...
    const auto& cov = coverage(out, LineType::suggestive);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (cov[static_cast<size_t>(y) * kW + x] > render::kPixelCoverageThreshold) {
          EXPECT_LT(near_an_end(x + 0.5, y + 0.5), 0.2 * span) << "pixel " << x << "," << y;
        }
    // ... and in the visible polylines, which are on the upper half of the tube.
    int visible = 0;
    for (const auto& poly : render::visible_polylines(out.lines, cam, out.draw)) {
      if (poly.type != LineType::suggestive) continue;
      for (const auto& p : poly.points) EXPECT_LT(near_an_end(p.x(), p.y()), 0.2 * span);
      ++visible;
    }
    EXPECT_GE(visible, 2);  // one at each end
    EXPECT_GT(n, 10);
  }
}

// Two overlapping spheres: the back sphere's contour is hidden where it passes behind the
// front sphere, and drawn where it does not.
TEST(RenderDrawing, BackSphereContourHiddenInsideFrontDisc) {
  render::Renderer r;
  const Surface one = generate(AnalyticSurface::sphere, 6000).mesh;
  Surface two = one;
  const Vec3 back_center(1.3, 0.4, -3.0);
  for (const Vec3& p : one.positions) two.positions.push_back(p + back_center);
  const int nv = one.num_vertices();
  for (const Face& f : one.faces) two.faces.push_back({f[0] + nv, f[1] + nv, f[2] + nv});
  set_identity_face_source(two);
  const Scene sc = estimated_scene(two);
  const auto cam = default_camera(two, kW, kH);
  const auto out = render_scene(r, sc, cam, only({LineType::contour}));
  // Image discs of both spheres.
  const auto disc = [&](const Vec3& c) {
    const double d = (cam.eye - c).norm();
    // Angular radius asin(1/d); the silhouette circle's centre projects near c's image for
    // these small off-axis angles: use the mean of projected silhouette points instead.
    const Vec3 f = (c - cam.eye).normalized();
    Vec3 u = f.unitOrthogonal(), v = f.cross(u);
    const double a = std::asin(1.0 / d);
    Eigen::Vector2d mean(0, 0);
    std::vector<Eigen::Vector2d> pts;
    for (int k = 0; k < 64; ++k) {
      const double t = 2.0 * 3.14159265358979 * k / 64;
      const Vec3 dir = std::cos(a) * f + std::sin(a) * (std::cos(t) * u + std::sin(t) * v);
      const Vec3 q = cam.project(cam.eye + std::sqrt(d * d - 1.0) * dir);
      pts.emplace_back(q.x(), q.y());
      mean += pts.back() / 64;
    }
    double rad = 0;
    for (const auto& p : pts) rad += (p - mean).norm() / 64;
    return std::make_pair(mean, rad);
  };
  const auto [fc, fr] = disc(Vec3::Zero());
  const auto [bc, br] = disc(back_center);
  ASSERT_LT((fc - bc).norm(), fr + br - 10.0) << "the discs must overlap";
  ASSERT_GT((fc - bc).norm(), fr - br + 10.0) << "the back disc must stick out";
  const auto& cov = coverage(out, LineType::contour);
  double inside = 0.0, back_visible = 0.0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double c = cov[static_cast<size_t>(y) * kW + x];
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const double rf = (p - fc).norm(), rb = (p - bc).norm();
      if (rf < fr - 4.0) inside += c;  // strictly inside the front disc
      if (std::abs(rb - br) < 3.0 && rf > fr + 4.0) back_visible += c;
    }
  EXPECT_EQ(inside, 0.0) << "the hidden part of the back contour was drawn";
  EXPECT_GT(back_visible, 100.0) << "the visible part of the back contour is missing";
  // The extracted lines do contain the hidden part: hiding is the depth test's work.
  int behind = 0;
  for (const auto& s : out.lines.segments) {
    const Vec3 q = cam.project(s.p[0]);
    if ((s.p[0] - back_center).norm() < 1.01 &&
        (Eigen::Vector2d(q.x(), q.y()) - fc).norm() < fr - 4.0)
      ++behind;
  }
  EXPECT_GT(behind, 10);
  // SVG: the visible polylines never enter the front disc either.
  const auto polys = render::visible_polylines(out.lines, cam, out.draw);
  ASSERT_FALSE(polys.empty());
  for (const auto& pl : polys)
    for (const auto& p : pl.points) EXPECT_GT((p - fc).norm(), fr - 4.0);
}

// Scaling the mesh by 10 leaves the picture unchanged: the default camera frames the bounding
// sphere, the feature size scales with the curvature. Fewer than 0.1% of pixels may change.
TEST(RenderDrawing, ScalingTheMeshBy10ChangesAlmostNoPixels) {
  render::Renderer r;
  const Surface base = generate(AnalyticSurface::torus, 20000).mesh;
  Surface big = base;
  for (Vec3& p : big.positions) p *= 10.0;
  const Scene a = estimated_scene(base), b = estimated_scene(big);
  const auto ca = default_camera(base, kW, kH, render::kDefaultAzimuth, 15.0);
  const auto cb = default_camera(big, kW, kH, render::kDefaultAzimuth, 15.0);
  const auto oa = render_scene(r, a, ca, render::RenderSettings{});
  const auto ob = render_scene(r, b, cb, render::RenderSettings{});
  EXPECT_NEAR(ob.stats.feature_size / oa.stats.feature_size, 10.0, 1e-6);
  ASSERT_GT(pixels(oa, LineType::suggestive), 50);
  long long changed = 0;
  for (size_t i = 0; i < oa.draw.image.rgba.size(); i += 4)
    if (!std::equal(oa.draw.image.rgba.begin() + static_cast<std::ptrdiff_t>(i),
                    oa.draw.image.rgba.begin() + static_cast<std::ptrdiff_t>(i + 4),
                    ob.draw.image.rgba.begin() + static_cast<std::ptrdiff_t>(i)))
      ++changed;
  std::printf("pixels changed by scaling x10: %lld of %d\n", changed, kW * kH);
  EXPECT_LT(static_cast<double>(changed), 0.001 * kW * kH);
}

// The same input twice gives byte-identical PNGs, whatever the thread count.
TEST(RenderDrawing, SameInputTwiceGivesIdenticalPngs) {
  const Scene sc = estimated_scene(generate(AnalyticSurface::torus, 10000).mesh);
  const auto cam = default_camera(sc.mesh, kW, kH, 30.0, 15.0);
  const auto dir = temp_dir();
  std::string bytes[3];
  for (int k = 0; k < 3; ++k) {
    render::Renderer r;  // a fresh context each time
    render::RenderSettings s;
    s.lines.threads = k == 2 ? 1 : 2;
    s.draw.shading = render::Shading::lambert;
    const auto out = render_scene(r, sc, cam, s);
    const std::string path = (dir / ("run" + std::to_string(k) + ".png")).string();
    render::write_png(path, out.draw.image);
    std::ifstream in(path, std::ios::binary);
    bytes[k].assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes[0].size(), 1000u);
  EXPECT_EQ(bytes[0], bytes[1]);
  EXPECT_EQ(bytes[0], bytes[2]);
}

TEST(RenderDrawing, AGivenTopologyChangesNoPixel) {
  // The topology the estimate used, given to render_lines, draws the same image; another mesh's
  // is refused.
  const Scene sc = estimated_scene(generate(AnalyticSurface::torus, 10000).mesh);
  const auto cam = default_camera(sc.mesh, kW, kH, 30.0, 15.0);
  render::Renderer r;
  const MeshTopology topology(sc.mesh);
  const auto a = render::render_lines(r, sc.mesh, sc.normals, sc.field, cam, {});
  const auto b = render::render_lines(r, sc.mesh, sc.normals, sc.field, cam, {}, &topology);
  ASSERT_GT(pixels(a, LineType::contour), 100);
  EXPECT_EQ(a.draw.image.rgba, b.draw.image.rgba);
  const Surface other = generate(AnalyticSurface::torus, 2000).mesh;
  const MeshTopology wrong(other);
  EXPECT_THROW(render::render_lines(r, sc.mesh, sc.normals, sc.field, cam, {}, &wrong), UsageError);
}

// Raising the suggestive-contour threshold never adds ink: not in total, not at any pixel.
TEST(RenderDrawing, RaisingTheThresholdNeverAddsSuggestiveInk) {
  render::Renderer r;
  const Scene noisy = estimated_scene(generate(AnalyticSurface::sphere, 10000, 0.1).mesh);
  const Scene torus = estimated_scene(generate(AnalyticSurface::torus, 20000).mesh);
  for (const Scene* sc : {&noisy, &torus}) {
    const auto cam =
        default_camera(sc->mesh, kW, kH, render::kDefaultAzimuth, sc == &torus ? 15.0 : 90.0);
    render::RenderSettings s = only({LineType::suggestive});
    s.lines.feature_size =
        render::feature_size(sc->field, render::bounding_sphere(sc->mesh.positions));
    NoInkAdded check(LineType::suggestive);
    for (double t : {0.0, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3}) {
      s.lines.sc_threshold = t;
      SCOPED_TRACE("t = " + std::to_string(t));
      check.next(render_scene(r, *sc, cam, s));
    }
    EXPECT_GT(render_scene(r, *sc, cam,
                           [&] {
                             auto z = s;
                             z.lines.sc_threshold = 0.0;
                             return z;
                           }())
                  .draw.ink[static_cast<int>(LineType::suggestive)],
              0.0);
  }
}

// Boundaries of an open surface are drawn; supersampling keeps the line's ink about the same
// (the width is in output pixels) and lines of width w carry about w pixels of ink per pixel
// of length.
TEST(RenderDrawing, BoundaryInkMatchesLineWidthAndSupersampling) {
  render::Renderer r;
  const Scene sc = truth_scene(AnalyticSurface::gaussian_bump, 5000);
  const auto cam = default_camera(sc.mesh, kW, kH);
  double ink1 = 0;
  for (int n : {1, 3}) {
    for (double w : {1.0, 2.5, 4.0}) {
      render::RenderSettings s = only({LineType::boundary});
      s.draw.supersample = n;
      s.draw.line_width = w;
      const auto out = render_scene(r, sc, cam, s);
      // The square boundary's projected length.
      double len = 0;
      for (const auto& seg : out.lines.segments) {
        const Vec3 a = cam.project(seg.p[0]), b = cam.project(seg.p[1]);
        len += std::hypot(a.x() - b.x(), a.y() - b.y());
      }
      const double per_px = ink(out, LineType::boundary) / len;
      SCOPED_TRACE("N = " + std::to_string(n) + " width " + std::to_string(w));
      EXPECT_NEAR(per_px / w, 1.0, 0.05);
      if (n == 1 && w == 2.5) ink1 = ink(out, LineType::boundary);
      if (n == 3 && w == 2.5) {
        EXPECT_NEAR(ink(out, LineType::boundary) / ink1, 1.0, 0.02);
      }
    }
  }
}

}  // namespace
}  // namespace curv::test
