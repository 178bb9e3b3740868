// Apparent ridges (Judd, Durand & Adelson 2007): the view-dependent curvature q1, its direction
// t1 and derivative Dt1 q1 against closed forms on the sphere and the cylinder; pictures of the
// sphere, the cylinder and the rounded box; threshold monotonicity; the command line.
#include "curv/core/error.h"
#include "curv/io/write.h"
#include "curv/render/image.h"
#include "render/render_test_util.h"
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace curv::test {
namespace {

using render::LineType;

constexpr int kW = 400, kH = 300;
constexpr double kPi = 3.14159265358979323846;

long long pixels(const render::RenderOutput& o, LineType t) {
  return o.draw.pixels[static_cast<int>(t)];
}
double ink(const render::RenderOutput& o, LineType t) { return o.draw.ink[static_cast<int>(t)]; }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

VertexCurvature curvature_of(const TruthVertex& t) {
  VertexCurvature c;
  c.k1 = t.k1, c.k2 = t.k2, c.d1 = t.d1, c.d2 = t.d2, c.normal = t.normal;
  return c;
}

// The image-plane length of a tangent vector x under the local orthographic projection along v.
double image_length(const Vec3& x, const Vec3& v) { return (x - x.dot(v) * v).norm(); }

// A sphere of radius R: Q = (1/R) P^-1, whose largest singular value is 1 / (R cos theta) along
// the direction that P foreshortens, the tangent projection of the view vector. Exact curvature:
// the formula must hold to rounding at every vertex, front- and back-facing, for several radii and
// eyes (near and far).
TEST(RenderApparent, SphereQ1IsInverseRadiusOverCosTheta) {
  const GeneratedSurface g = generate(AnalyticSurface::sphere, 4000);
  constexpr double kExactTol = 1e-9;  // relative; the same quantity by two routes
  int checked = 0, clamped = 0;
  for (double R : {1.0, 2.5}) {
    for (const Vec3& eye_dir : {Vec3(0.3, -0.2, 1.0), Vec3(-1.0, 0.4, 0.1)}) {
      for (double dist : {4.0, 1000.0}) {
        const Vec3 eye = dist * R * eye_dir.normalized();
        for (size_t i = 0; i < g.truth.size(); ++i) {
          const Vec3 p = R * g.mesh.positions[i];
          VertexCurvature c = curvature_of(g.truth[i]);
          c.k1 = c.k2 = 1.0 / R;
          const render::ApparentVertex a = render::apparent_curvature(p, c, eye);
          const Vec3 n = p.normalized(), v = (eye - p).normalized();
          const double cos_t = std::abs(n.dot(v));
          if (cos_t < 2.0 * render::kApparentMinCos) {  // at the contour: the documented clamp
            EXPECT_LE(a.q1, 1.0 / (R * render::kApparentMinCos) * (1.0 + kExactTol));
            ++clamped;
            continue;
          }
          EXPECT_NEAR(a.q1 * R * cos_t, 1.0, kExactTol) << "vertex " << i;
          EXPECT_NEAR(a.cos_theta, cos_t, 1e-12);
          // t1 is tangent, has a unit image, and (when the view is not along the normal) lies
          // along the tangent projection of v: |t1| = 1 / cos theta.
          EXPECT_NEAR(a.t1.dot(n), 0.0, 1e-12);
          EXPECT_NEAR(image_length(a.t1, v), 1.0, 1e-9);
          const Vec3 vt = v - v.dot(n) * n;
          if (vt.norm() > 0.05) {
            EXPECT_NEAR(std::abs(a.t1.normalized().dot(vt.normalized())), 1.0, 1e-9)
                << "vertex " << i;
            EXPECT_NEAR(a.t1.norm() * cos_t, 1.0, 1e-9);
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 30000);
  EXPECT_LT(clamped, checked / 100);
  // The growth toward the silhouette at a few viewing angles: q1 R = 1 / cos theta.
  VertexCurvature c;
  c.k1 = c.k2 = 0.5, c.d1 = Vec3(1, 0, 0), c.d2 = Vec3(0, 1, 0);  // R = 2 at the point (0, 0, 2)
  for (double theta_deg : {0.0, 30.0, 60.0, 80.0, 89.0}) {
    const double th = theta_deg * kPi / 180.0;
    const Vec3 p(0, 0, 2), eye = p + 1e6 * Vec3(std::sin(th), 0.0, std::cos(th));
    EXPECT_NEAR(render::apparent_curvature(p, c, eye).q1 * 2.0 * std::cos(th), 1.0, 1e-9)
        << theta_deg;
  }
}

// Estimated curvature: Rusinkiewicz's estimate with Max normals is exact to rounding on any
// sphere tessellation (its vertices lie on the sphere). On the ellipsoid (20K vertices, regular)
// q1 from the estimate against q1 from the exact curvature, with a far camera, away from the
// contour (cos theta >= 0.2): relative error within the estimator's.
TEST(RenderApparent, EstimatedEllipsoidQ1NearTruth) {
  const GeneratedSurface g = generate(AnalyticSurface::ellipsoid, 20000);
  const Scene sc = estimated_scene(g.mesh);
  constexpr double kMedianTol = 5e-3, kP90Tol = 3e-2;  // measured 2.4e-3, 1.9e-2 (worst view)
  for (const Vec3& dir : {Vec3(0.3, -0.2, 1.0), Vec3(1.0, 0.5, 0.2)}) {
    const Vec3 eye = 1000.0 * dir.normalized();
    std::vector<double> err;
    for (int i = 0; i < sc.mesh.num_vertices(); ++i) {
      const Vec3& p = sc.mesh.positions[i];
      const TruthVertex& t = g.truth[i];
      if (std::abs(t.normal.dot((eye - p).normalized())) < 0.2) continue;
      const double q_true = render::apparent_curvature(p, curvature_of(t), eye).q1;
      const double q_est = render::apparent_curvature(p, sc.field.vertices[i], eye).q1;
      err.push_back(std::abs(q_est / q_true - 1.0));
    }
    ASSERT_GT(err.size(), 7000u);
    const double med = percentile(err, 0.5), p90 = percentile(err, 0.9);
    std::printf(
        "estimated ellipsoid: |q1 est / q1 true - 1| median %.2e p90 %.2e max %.2e over %zu "
        "vertices\n",
        med, p90, percentile(err, 1.0), err.size());
    EXPECT_LT(med, kMedianTol);
    EXPECT_LT(p90, kP90Tol);
  }
}

// A cylinder of radius r (k = 1/r around, 0 along the axis): with (u, w) the components of the
// view vector on (around, axis), q1 = sqrt(1 - w^2) / (r cos theta) (= 1 / (r cos theta) seen
// from the side), and the image of t1 is perpendicular to the image of the axis, exactly in the
// local orthographic image and, with a far camera, in the camera's picture.
TEST(RenderApparent, CylinderQ1DirectionIsAcrossTheAxisInTheImage) {
  const GeneratedSurface g = generate(AnalyticSurface::cylinder, 4000);
  const Vec3 axis(0, 0, 1);
  int checked = 0;
  for (const Vec3& eye : {Vec3(8.0, 3.0, 0.5), Vec3(-2.0, 9.0, 4.0)}) {
    for (size_t i = 0; i < g.truth.size(); ++i) {
      const Vec3& p = g.mesh.positions[i];
      const TruthVertex& t = g.truth[i];
      const Vec3 v = (eye - p).normalized();
      const double cos_t = std::abs(v.dot(t.normal));
      if (cos_t < 0.01) continue;
      const auto a = render::apparent_curvature(p, curvature_of(t), eye);
      const double w = v.dot(axis);
      EXPECT_NEAR(a.q1 * cos_t / std::sqrt(1.0 - w * w), 1.0, 1e-9) << "vertex " << i;  // r = 1
      // Image-plane inner product of P t1 and P axis.
      const Vec3 pt = a.t1 - a.t1.dot(v) * v, pa = axis - w * v;
      EXPECT_NEAR(pt.normalized().dot(pa.normalized()), 0.0, 1e-9) << "vertex " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
  // In a far camera's picture, seen from the side (the eye level with the middle): the image of
  // t1 is horizontal where the axis is vertical, within a tenth of a degree.
  const Scene sc = truth_scene(AnalyticSurface::cylinder, 4000);
  const auto bs = render::bounding_sphere(sc.mesh.positions, sc.mesh.faces);
  const render::Camera cam = render::orbit_camera(bs, 20.0, 0.0, 200.0 * bs.radius, kW, kH, 2.0);
  double worst = 0.0;
  for (int i = 0; i < sc.mesh.num_vertices(); ++i) {
    const Vec3& p = sc.mesh.positions[i];
    const Vec3 v = (cam.eye - p).normalized();
    if (v.dot(sc.normals[i]) < 0.1) continue;
    const auto a = render::apparent_curvature(p, sc.field.vertices[i], cam.eye);
    const double h = 1e-4;
    const Vec3 q0 = cam.project(p), qt = cam.project(p + h * a.t1), qa = cam.project(p + h * axis);
    const Eigen::Vector2d it(qt.x() - q0.x(), qt.y() - q0.y()),
        ia(qa.x() - q0.x(), qa.y() - q0.y());
    worst = std::max(worst, std::abs(it.normalized().dot(ia.normalized())));
  }
  EXPECT_LT(std::asin(worst) * 180.0 / kPi, 0.1);
}

// Dt1 q1 from one-ring differences against the sphere's closed form. Orthographically (far eye),
// with rho = R sin theta the image distance from the centre, q1 = 1 / (R cos theta) and
// d q1 / d rho = sin theta / (R^2 cos^3 theta), positive with t1 pointing away from the centre.
// The least-squares gradient is first order on the one-ring: relative error ~ edge / radius of
// curvature of q1, a few percent here (cos theta in [0.3, 0.95]).
TEST(RenderApparent, SphereDt1q1MatchesClosedForm) {
  const Scene sc = truth_scene(AnalyticSurface::sphere, 20000);
  const MeshTopology topo(sc.mesh);
  const Vec3 axis = Vec3(0.3, -0.2, 1.0).normalized(), eye = 1e4 * axis;
  const auto vf = render::view_fields(sc.mesh.positions, sc.normals, sc.field, eye, 2);
  const auto af = render::apparent_fields(sc.mesh, topo, vf, sc.field, eye, 2);
  constexpr double kMedianTol = 0.01, kP95Tol = 0.05;
  std::vector<double> err;
  for (int i = 0; i < sc.mesh.num_vertices(); ++i) {
    const Vec3& p = sc.mesh.positions[i];
    const double ct = p.dot(axis);
    if (ct < 0.3 || ct > 0.95) continue;
    ASSERT_TRUE(af.valid[i]);
    const double st = std::sqrt(1.0 - ct * ct);
    // Orient t1 away from the image centre (along the tangent projection of -axis... of p).
    const Vec3 out_dir = p - p.dot(axis) * axis;  // image-plane direction away from the centre
    const double s = af.t1[i].dot(out_dir) >= 0.0 ? 1.0 : -1.0;
    const double expected = st / (ct * ct * ct);
    err.push_back(std::abs(s * af.Dt1q1[i] / expected - 1.0));
  }
  ASSERT_GT(err.size(), 5000u);
  std::printf("sphere Dt1 q1: relative error median %.2e p95 %.2e\n", percentile(err, 0.5),
              percentile(err, 0.95));
  EXPECT_LT(percentile(err, 0.5), kMedianTol);
  EXPECT_LT(percentile(err, 0.95), kP95Tol);
  // The same fields whatever the thread count.
  const auto af1 = render::apparent_fields(sc.mesh, topo, vf, sc.field, eye, 1);
  EXPECT_EQ(af1.q1, af.q1);
  EXPECT_EQ(af1.Dt1q1, af.Dt1q1);
  EXPECT_EQ(af1.valid, af.valid);
  // Preconditions.
  render::LineOptions lo;
  lo.enabled.fill(false);
  lo.enabled[static_cast<int>(LineType::apparent)] = true;
  lo.feature_size = 0.01;
  EXPECT_THROW(render::extract_lines(sc.mesh, topo, vf, sc.field, lo), UsageError);
  EXPECT_NO_THROW(render::extract_lines(sc.mesh, topo, vf, sc.field, lo, &af));
  lo.feature_size = 0.0;
  EXPECT_THROW(render::extract_lines(sc.mesh, topo, vf, sc.field, lo, &af), UsageError);
  render::ViewFields small = vf;
  small.valid.pop_back();
  EXPECT_THROW(render::apparent_fields(sc.mesh, topo, small, sc.field, eye), UsageError);
}

// The projected contour circle of the unit sphere at the origin (as drawing_test does).
double contour_radius(const render::Camera& cam) {
  const double d = cam.eye.norm();
  return cam.focal_pixels() / std::sqrt(d * d - 1.0);
}

// A sphere has no view-independent ridges, but q1 = 1 / (R cos theta) grows without bound toward
// the contour: its apparent ridges are the contour itself. All apparent-ridge ink lies within a
// few pixels of the contour circle, and it covers most of the circle.
TEST(RenderApparent, SphereApparentRidgesHugTheContour) {
  render::Renderer r;
  // Rusinkiewicz's estimate with Max normals is exact to rounding on the regular sphere (whose
  // vertices lie on it): estimate on the irregular tessellation (random points' convex hull).
  GenerateOptions go;
  go.surface = AnalyticSurface::sphere;
  go.tessellation = Tessellation::irregular;
  go.vertices = 10000;
  const Surface irregular = generate_surface(go).mesh;
  for (int est = 0; est < 2; ++est) {
    SCOPED_TRACE(est ? "rusinkiewicz, irregular" : "truth, regular");
    const Scene sc = est ? estimated_scene(irregular) : truth_scene(AnalyticSurface::sphere, 10000);
    for (double el : {90.0, 25.0}) {
      const auto cam = default_camera(sc.mesh, kW, kH, 30.0, el);
      const auto out = render_scene(r, sc, cam, only({LineType::apparent}));
      const double rc = contour_radius(cam);
      const Vec3 c = cam.project(Vec3::Zero());
      const RadialStats rs =
          radial(coverage(out, LineType::apparent), kW, kH, c.x(), c.y(), rc - 4.0, rc + 4.0);
      std::printf(
          "sphere el %g %s: apparent %lld px, ink %.3f, length %.6f, radii %.2f..%.2f (contour "
          "%.2f)\n",
          el, est ? "rusinkiewicz" : "truth", pixels(out, LineType::apparent),
          ink(out, LineType::apparent), out.lines.length[static_cast<int>(LineType::apparent)],
          rs.min_r, rs.max_r, rc);
      EXPECT_GT(rs.min_r, rc - 4.0);
      EXPECT_LT(rs.max_r, rc + 4.0);
      EXPECT_DOUBLE_EQ(rs.fraction_in, 1.0);
      // Most of the circle: a 2.5-pixel line along at least half of its circumference.
      EXPECT_GT(ink(out, LineType::apparent), 0.5 * 2.5 * 2.0 * kPi * rc);
    }
  }
}

// A cylinder seen from the side at a slant: apparent ridges along the two silhouette lines only
// (q1 = sqrt(1 - w^2) / cos theta is largest there), none across the middle of the body.
TEST(RenderApparent, CylinderApparentRidgesFollowTheSilhouette) {
  render::Renderer r;
  const GeneratedSurface g = generate(AnalyticSurface::cylinder, 10000);
  for (int est = 0; est < 2; ++est) {
    SCOPED_TRACE(est ? "rusinkiewicz" : "truth");
    const Scene sc = est ? estimated_scene(g.mesh) : truth_scene(AnalyticSurface::cylinder, 10000);
    const auto cam = default_camera(sc.mesh, kW, kH, 30.0, 20.0);
    const auto out = render_scene(r, sc, cam, only({LineType::apparent}));
    EXPECT_GT(pixels(out, LineType::apparent), 300);
    // Every segment lies where the surface is seen edge-on: |n.v| small.
    int n = 0;
    for (const auto& s : out.lines.segments) {
      if (s.type != LineType::apparent) continue;
      for (const Vec3& p : s.p) {
        const Vec3 nrm(p.x(), p.y(), 0.0);
        EXPECT_LT(std::abs(nrm.normalized().dot((cam.eye - p).normalized())), 0.1);
      }
      ++n;
    }
    EXPECT_GT(n, 50);
  }
}

// The rounded box seen obliquely: apparent ridges along the rounded edges (creases) and the
// silhouette, none on the flat faces. Segments: on the rounded pieces, or (estimated curvature
// smears across the seam) on a flat side within two edge lengths of it. Picture: no ink inside
// the visible flat sides shrunk by a margin.
TEST(RenderApparent, RoundedBoxInkOnEdgesNotOnFlatFaces) {
  render::Renderer r;
  const GeneratedSurface g = generate(AnalyticSurface::rounded_box, 20000);
  const double half[3] = {1.0, 0.75, 0.5}, rad = 0.25;
  double edge = 0.0;  // mean edge length
  for (const Face& f : g.mesh.faces)
    edge += (g.mesh.positions[f[0]] - g.mesh.positions[f[1]]).norm();
  edge /= static_cast<double>(g.mesh.faces.size());
  for (int est = 0; est < 2; ++est) {
    SCOPED_TRACE(est ? "rusinkiewicz" : "truth");
    const Scene sc = est ? estimated_scene(g.mesh) : truth_scene(g);
    const auto cam = default_camera(sc.mesh, kW, kH, 30.0, 25.0);
    const auto out = render_scene(r, sc, cam, only({LineType::apparent}));
    EXPECT_GT(pixels(out, LineType::apparent), 500);
    double len_flat = 0.0, len_all = 0.0;
    for (const auto& s : out.lines.segments) {
      if (s.type != LineType::apparent) continue;
      const double l = (s.p[1] - s.p[0]).norm();
      len_all += l;
      const int region = g.face_region[static_cast<size_t>(s.face)];
      if (region >= 6) continue;  // an edge cylinder or a corner
      len_flat += l;
      // Distance from the seam on a flat side: the other two coordinates against half - rad.
      const int a = region / 2;
      for (const Vec3& p : s.p) {
        double d = 1e300;
        for (int k = 0; k < 3; ++k)
          if (k != a) d = std::min(d, (half[k] - rad) - std::abs(p[k]));
        EXPECT_LT(d, 2.0 * edge) << "apparent ridge on a flat side, region " << region;
      }
    }
    std::printf(
        "rounded box %s: apparent %lld px, %.1f%% of the length on flat sides (near seams)\n",
        est ? "rusinkiewicz" : "truth", pixels(out, LineType::apparent),
        100.0 * len_flat / len_all);
    if (!est) {
      EXPECT_EQ(len_flat, 0.0);  // exact curvature: q1 = 0 on the flat sides
    }
    // The picture: visible flat sides shrunk by 3 edge lengths carry no ink.
    const auto& cov = coverage(out, LineType::apparent);
    int checked_sides = 0;
    for (int a = 0; a < 3; ++a) {
      for (double sgn : {-1.0, 1.0}) {
        Vec3 nrm = Vec3::Zero();
        nrm[a] = sgn;
        Vec3 centre = Vec3::Zero();
        centre[a] = sgn * half[a];
        if (nrm.dot(cam.eye - centre) <= 0.0) continue;  // back side
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        const double hb = half[b] - rad - 3.0 * edge, hc = half[c] - rad - 3.0 * edge;
        if (hb <= 0.0 || hc <= 0.0) continue;
        Eigen::Vector2d q[4];
        const double sb[4] = {-1, 1, 1, -1}, scn[4] = {-1, -1, 1, 1};
        for (int k = 0; k < 4; ++k) {
          Vec3 p = centre;
          p[b] = sb[k] * hb;
          p[c] = scn[k] * hc;
          const Vec3 img = cam.project(p);
          q[k] = Eigen::Vector2d(img.x(), img.y());
        }
        const auto inside = [&](const Eigen::Vector2d& x) {
          int pos = 0, neg = 0;
          for (int k = 0; k < 4; ++k) {
            const Eigen::Vector2d e = q[(k + 1) % 4] - q[k], d = x - q[k];
            const double z = e.x() * d.y() - e.y() * d.x();
            pos += z > 0.0;
            neg += z < 0.0;
          }
          return pos == 0 || neg == 0;
        };
        double inked = 0.0;
        int area = 0;
        for (int y = 0; y < kH; ++y)
          for (int x = 0; x < kW; ++x)
            if (inside(Eigen::Vector2d(x + 0.5, y + 0.5))) {
              ++area;
              inked += cov[static_cast<size_t>(y) * kW + x];
            }
        if (area < 200) continue;  // seen too obliquely to test
        EXPECT_EQ(inked, 0.0) << "ink on flat side " << a << (sgn > 0 ? "+" : "-");
        ++checked_sides;
      }
    }
    EXPECT_EQ(checked_sides, 3);
  }
}

// Raising the apparent-ridge threshold never adds ink: not in total, not at any pixel, and the
// extracted length never grows.
TEST(RenderApparent, RaisingTheThresholdNeverAddsInk) {
  render::Renderer r;
  const Scene noisy = estimated_scene(generate(AnalyticSurface::sphere, 10000, 0.1).mesh);
  const Scene box = estimated_scene(generate(AnalyticSurface::rounded_box, 10000).mesh);
  const Scene torus = estimated_scene(generate(AnalyticSurface::torus, 10000).mesh);
  for (const Scene* sc : {&noisy, &box, &torus}) {
    SCOPED_TRACE(sc == &noisy ? "noisy sphere" : sc == &box ? "rounded box" : "torus");
    const auto cam = default_camera(sc->mesh, kW, kH, 30.0, 25.0);
    render::RenderSettings s = only({LineType::apparent});
    s.lines.feature_size =
        render::feature_size(sc->field, render::bounding_sphere(sc->mesh.positions));
    NoInkAdded check(LineType::apparent);
    for (double t : {0.0, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 3.0}) {
      s.lines.ar_threshold = t;
      const auto out = render_scene(r, *sc, cam, s);
      SCOPED_TRACE("ar = " + std::to_string(t));
      if (t == 0.0) {
        EXPECT_GT(ink(out, LineType::apparent), 0.0);
      }
      check.next(out);
    }
  }
}

// `curv render --lines apparent` draws them (in their own colour with --colors), lists them in
// the stats with their threshold, and needs no curvature derivatives (normal-cycle has none).
TEST(RenderApparent, CommandLineDrawsApparentRidges) {
  if (!std::filesystem::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir();
  const auto mesh = dir / "rbox.off";
  write_off(mesh.string(), generate(AnalyticSurface::rounded_box, 8000).mesh);
  for (const char* method : {"rusinkiewicz", "normal-cycle"}) {
    SCOPED_TRACE(method);
    const auto png = dir / (std::string(method) + ".png"),
               js = dir / (std::string(method) + ".json");
    const auto r =
        run_curv("render " + shell_quoted(mesh) + " -o " + shell_quoted(png) + " -m " + method +
                 " --lines contours,apparent --colors --view 30,25 --size 300x240 --stats " +
                 shell_quoted(js) + " --svg " + shell_quoted(dir / "a.svg") + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const render::Image img = render::read_png(png.string());
    const render::Rgb col = render::line_color(LineType::apparent);
    ASSERT_EQ(col.r, col.g);
    ASSERT_GT(col.r, col.b);
    long long apparent_px = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* p = img.pixel(x, y);
        // The apparent colour (r = g > b) over white, faded or not; contours are green (r = b).
        apparent_px += std::abs(p[0] - p[1]) <= 2 && p[2] + 20 < p[0];
      }
    EXPECT_GT(apparent_px, 50);
    std::ifstream in(js);
    const auto j = nlohmann::json::parse(in);
    ASSERT_TRUE(j["lines"].contains("apparent"));
    EXPECT_GT(j["lines"]["apparent"]["segments"].get<int>(), 0);
    EXPECT_GT(j["lines"]["apparent"]["pixels"].get<long long>(), 50);
    EXPECT_NEAR(j["ar_threshold"].get<double>(), 0.1 / j["feature_size"].get<double>(), 1e-9);
    EXPECT_EQ(j["lines"]["suggestive"]["segments"].get<int>(), 0);
    std::ifstream svg(dir / "a.svg");
    const std::string text((std::istreambuf_iterator<char>(svg)), {});
    EXPECT_NE(text.find("<g id=\"apparent\""), std::string::npos);
  }
  // A higher threshold from the command line: fewer segments.
  const auto r2 = run_curv(
      "render " + shell_quoted(mesh) + " -o " + shell_quoted(dir / "hi.png") +
      " -m rusinkiewicz --lines apparent --ar-threshold 0.5 --view 30,25 --size 300x240 --stats " +
      shell_quoted(dir / "hi.json") + " -q");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  std::ifstream a(dir / "rusinkiewicz.json"), b(dir / "hi.json");
  const auto ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
  EXPECT_LT(jb["lines"]["apparent"]["length"].get<double>(),
            ja["lines"]["apparent"]["length"].get<double>());
}

}  // namespace
}  // namespace curv::test
