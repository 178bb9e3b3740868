// View sweeps (`curv render --views`) and the up axis (`--up`): the sweep's directions, one image
// and one camera JSON per view, the cameras' matrices against the drawn silhouette, refusals.
#include "curv/core/error.h"
#include "curv/io/write.h"
#include "curv/render/camera.h"
#include "curv/render/image.h"
#include "render/render_test_util.h"
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// A closed cylinder of radius 0.3 and height 3 along the y axis (capped), so upright when y is up.
fs::path cylinder_file() {
  static const fs::path path = [] {
    Surface s;
    const int n = 48, rows = 24;
    for (int j = 0; j <= rows; ++j)
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * i / n;
        s.positions.emplace_back(0.3 * std::cos(a), -1.5 + 3.0 * j / rows, 0.3 * std::sin(a));
      }
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * n + i, b = j * n + (i + 1) % n, c = a + n, d = b + n;
        s.faces.push_back({a, c, b});
        s.faces.push_back({b, c, d});
      }
    const int bottom = static_cast<int>(s.positions.size());
    s.positions.emplace_back(0.0, -1.5, 0.0);
    const int top = bottom + 1;
    s.positions.emplace_back(0.0, 1.5, 0.0);
    for (int i = 0; i < n; ++i) {
      s.faces.push_back({bottom, i, (i + 1) % n});
      s.faces.push_back({top, rows * n + (i + 1) % n, rows * n + i});
    }
    const auto p = temp_dir() / "cylinder_y.off";
    write_off(p.string(), s);
    return p;
  }();
  return path;
}

fs::path torus_file() {
  static const fs::path path = [] {
    const auto p = temp_dir() / "torus_views.off";
    write_off(p.string(), generate(AnalyticSurface::torus, 3000).mesh);
    return p;
  }();
  return path;
}

// The pixels a shaded drawing covers: all but the background (the corner pixel's colour) that
// the border reaches. A lit spot facing the eye is as white as the background but enclosed.
struct Mask {
  int width = 0, height = 0;
  std::vector<char> on;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // bounding box of the covered pixels
  bool at(int x, int y) const {
    return x >= 0 && y >= 0 && x < width && y < height && on[static_cast<size_t>(y * width + x)];
  }
};
Mask mask_of(const render::Image& img) {
  Mask m;
  m.width = img.width;
  m.height = img.height;
  const size_t n = static_cast<size_t>(img.width) * img.height;
  m.on.assign(n, 1);
  const std::uint8_t* bg = img.pixel(0, 0);
  auto is_bg = [&](int x, int y) {
    const std::uint8_t* p = img.pixel(x, y);
    return std::equal(p, p + 4, bg);
  };
  std::vector<std::pair<int, int>> stack;
  for (int x = 0; x < img.width; ++x) stack.insert(stack.end(), {{x, 0}, {x, img.height - 1}});
  for (int y = 0; y < img.height; ++y) stack.insert(stack.end(), {{0, y}, {img.width - 1, y}});
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
    char& c = m.on[static_cast<size_t>(y * img.width + x)];
    if (!c || !is_bg(x, y)) continue;
    c = 0;
    stack.insert(stack.end(), {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}});
  }
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (m.at(x, y)) {
        m.x0 = std::min(m.x0, x);
        m.x1 = std::max(m.x1, x);
        m.y0 = std::min(m.y0, y);
        m.y1 = std::max(m.y1, y);
      }
  return m;
}

Eigen::Matrix4d matrix_of(const nlohmann::json& rows) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = rows.at(r).at(c).get<double>();
  return m;
}

// Shading only (a closed mesh has no boundary lines): the drawing covers the silhouette exactly.
const char* kShaded = " -m rusinkiewicz --lines boundaries --shade lambert -q";

TEST(ViewSweep, AnglesAreSpreadAndDeterministic) {
  render::ViewSweep sweep;
  sweep.count = 64;
  const auto a = render::sweep_angles(sweep);
  ASSERT_EQ(a.size(), 64u);
  EXPECT_EQ(a.size(), render::sweep_angles(sweep).size());
  // Even spread: the directions' mean is near the centre and every hemisphere about a
  // coordinate axis holds about half of them.
  Vec3 mean = Vec3::Zero();
  int above = 0;
  for (const auto& v : a) {
    const double az = v.azimuth * std::numbers::pi / 180, el = v.elevation * std::numbers::pi / 180;
    const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    mean += d / 64.0;
    above += d.z() > 0;
  }
  EXPECT_LT(mean.norm(), 0.05);
  EXPECT_EQ(above, 32);
  sweep.kind = render::ViewSweep::Kind::ring;
  sweep.count = 4;
  sweep.elevation = 10;
  const auto r = render::sweep_angles(sweep, render::UpAxis::y);
  ASSERT_EQ(r.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(r[i].azimuth, 90.0 * i);
    EXPECT_DOUBLE_EQ(r[i].elevation, 10.0);
  }
  sweep.count = 0;
  EXPECT_THROW(render::sweep_angles(sweep), UsageError);
}

TEST(ViewSweep, UpAxisFramesTheOrbit) {
  const render::BoundingSphere s{Vec3(1, 2, 3), 2.0};
  // About y, azimuth 0 at elevation 0 looks from +z with y up; elevation 90 from +y.
  const render::Camera c = render::orbit_camera(s, 0, 0, 10, 100, 80, 40, render::UpAxis::y);
  EXPECT_LT((c.eye - Vec3(1, 2, 13)).norm(), 1e-12);
  EXPECT_LT((c.up - Vec3(0, 1, 0)).norm(), 1e-12);
  const render::Camera t = render::orbit_camera(s, 0, 90, 10, 100, 80, 40, render::UpAxis::y);
  EXPECT_LT((t.eye - Vec3(1, 12, 3)).norm(), 1e-9);
  const render::Camera x = render::orbit_camera(s, 90, 0, 10, 100, 80, 40, render::UpAxis::x);
  EXPECT_LT((x.eye - Vec3(1, 2, 13)).norm(), 1e-9);  // about x: azimuth 90 looks from +z
  EXPECT_LT((x.up - Vec3(1, 0, 0)).norm(), 1e-12);
  // z is the default, and its default view is the one the command always had.
  const auto d = render::default_view(render::UpAxis::z);
  EXPECT_EQ(d.azimuth, render::kDefaultAzimuth);
  EXPECT_EQ(d.elevation, render::kDefaultElevation);
  EXPECT_THROW(render::parse_up_axis("w"), UsageError);
}

TEST(ViewsCli, SweepWritesAnImageAndACameraPerView) {
  if (!fs::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir() / "sweep8";
  const auto dir2 = temp_dir() / "sweep8_j2";
  fs::create_directories(dir);
  fs::create_directories(dir2);
  const std::string args =
      "render " + shell_quoted(torus_file()) + " --views 8 --size 96x72" + kShaded;
  const auto r = run_curv(args + " -j 1 -o " + shell_quoted(dir / "out.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto r2 = run_curv(args + " -j 2 -o " + shell_quoted(dir2 / "out.png"));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  std::set<std::string> expected;
  for (int i = 0; i < 8; ++i) {
    expected.insert("out_00" + std::to_string(i) + ".png");
    expected.insert("out_00" + std::to_string(i) + ".json");
  }
  EXPECT_EQ(names_in(dir), expected);  // nothing else: no out.png, no temporary
  std::set<std::string> distinct;
  double distance = -1.0;
  for (int i = 0; i < 8; ++i) {
    const std::string stem = "out_00" + std::to_string(i);
    const std::string png = read_file(dir / (stem + ".png"));
    distinct.insert(png);
    EXPECT_EQ(png, read_file(dir2 / (stem + ".png"))) << stem << ": threads change the image";
    EXPECT_EQ(read_file(dir / (stem + ".json")), read_file(dir2 / (stem + ".json")));
    const auto j = read_json(dir / (stem + ".json"));
    EXPECT_EQ(j["view"], i);
    EXPECT_EQ(j["views"], 8);
    const auto& c = j["camera"];
    EXPECT_EQ(c["width"], 96);
    EXPECT_EQ(c["height"], 72);
    const Vec3 eye(c["eye"][0], c["eye"][1], c["eye"][2]);
    const Vec3 target(c["target"][0], c["target"][1], c["target"][2]);
    // One framing: every eye at the same distance from the target.
    if (distance < 0) distance = (eye - target).norm();
    EXPECT_NEAR((eye - target).norm(), distance, 1e-9 * distance);
    // model_view maps the eye to the origin and the target onto -z.
    const Eigen::Matrix4d mv = matrix_of(c["model_view"]);
    EXPECT_LT((mv * eye.homogeneous()).head<3>().norm(), 1e-9 * distance);
    const Eigen::Vector4d t = mv * target.homogeneous();
    EXPECT_NEAR(t.z(), -distance, 1e-9 * distance);
  }
  EXPECT_EQ(distinct.size(), 8u) << "views that draw the same picture";
}

// The sidecar's matrices put every vertex where the drawing shows the surface: each projects
// onto a covered pixel, and the projections span the silhouette's bounding box. A transposed or
// mislabelled matrix sends them elsewhere.
TEST(ViewsCli, CameraMatricesProjectOntoTheSilhouette) {
  if (!fs::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir() / "sweep_projection";
  fs::create_directories(dir);
  const auto r =
      run_curv("render " + shell_quoted(torus_file()) + " --views ring:3:35 --up y --size 120x90" +
               kShaded + " -o " + shell_quoted(dir / "v.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Surface mesh = generate(AnalyticSurface::torus, 3000).mesh;
  for (int i = 0; i < 3; ++i) {
    const std::string stem = "v_00" + std::to_string(i);
    const Mask m = mask_of(render::read_png((dir / (stem + ".png")).string()));
    ASSERT_GT(m.x1, m.x0) << stem << ": nothing drawn";
    const auto c = read_json(dir / (stem + ".json"))["camera"];
    const Eigen::Matrix4d pv = matrix_of(c["projection"]) * matrix_of(c["model_view"]);
    const double w = c["width"], h = c["height"];
    int inside = 0;
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const Vec3& p : mesh.positions) {
      const Eigen::Vector4d q = pv * p.homogeneous();
      const double x = 0.5 * (q.x() / q.w() + 1.0) * w, y = 0.5 * (1.0 - q.y() / q.w()) * h;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
      const int px = static_cast<int>(std::floor(x)), py = static_cast<int>(std::floor(y));
      bool hit = false;  // the pixel or a neighbour (a vertex on the silhouette's edge)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) hit = hit || m.at(px + dx, py + dy);
      inside += hit;
    }
    EXPECT_EQ(inside, static_cast<int>(mesh.positions.size())) << stem;
    EXPECT_NEAR(x0, m.x0, 1.5) << stem;
    EXPECT_NEAR(x1, m.x1 + 1, 1.5) << stem;
    EXPECT_NEAR(y0, m.y0, 1.5) << stem;
    EXPECT_NEAR(y1, m.y1 + 1, 1.5) << stem;
  }
}

TEST(ViewsCli, UpYStandsAYAxisCylinderUpright) {
  if (!fs::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir() / "up_axis";
  fs::create_directories(dir);
  const std::string in = "render " + shell_quoted(cylinder_file()) + " --size 100x100" + kShaded;
  auto box = [&](const std::string& flags, const std::string& name) {
    const auto r = run_curv(in + flags + " -o " + shell_quoted(dir / name));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return mask_of(render::read_png((dir / name).string()));
  };
  for (const char* view : {"0,0", "30,0", "-20,10"}) {
    const Mask y = box(std::string(" --up y --view ") + view, "y.png");
    EXPECT_GT(y.y1 - y.y0, 3 * (y.x1 - y.x0)) << "--up y --view " << view;
    const Mask z = box(std::string(" --up z --view ") + view, "z.png");
    EXPECT_GT(z.x1 - z.x0, 3 * (z.y1 - z.y0)) << "--up z --view " << view;
  }
  // A ring about y: every view upright.
  const auto r = run_curv(in + " --up y --views ring:4:0 -o " + shell_quoted(dir / "ring.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int i = 0; i < 4; ++i) {
    const Mask m =
        mask_of(render::read_png((dir / ("ring_00" + std::to_string(i) + ".png")).string()));
    EXPECT_GT(m.y1 - m.y0, 3 * (m.x1 - m.x0)) << i;
  }
  // Without --up the default view is the one it always was: --up z changes no byte.
  ASSERT_EQ(run_curv(in + " -o " + shell_quoted(dir / "d.png")).exit_code, 0);
  ASSERT_EQ(run_curv(in + " --up z -o " + shell_quoted(dir / "dz.png")).exit_code, 0);
  EXPECT_EQ(read_file(dir / "d.png"), read_file(dir / "dz.png"));
}

TEST(ViewsCli, BadSweepsAreUsageErrorsAndWriteNothing) {
  if (!fs::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir() / "bad_views";
  fs::create_directories(dir);
  const std::string in = "render " + shell_quoted(torus_file()) + " -o " +
                         shell_quoted(dir / "x.png") + " --size 40x30 -q";
  for (const char* v : {"0", "-1", "ring:", "ring:0", "foo", "ring:4:100", "ring:4:", "3x"}) {
    const auto r = run_curv(in + " --views " + std::string(v));
    EXPECT_EQ(r.exit_code, 1) << v << ": " << r.err;
    EXPECT_NE(r.err.find("--views"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run_curv(in + " --views 2 --view 0,0").exit_code, 1);
  EXPECT_EQ(run_curv(in + " --views 2 --lookat 0,0,5,0,0,0").exit_code, 1);
  EXPECT_EQ(run_curv(in + " --up w").exit_code, 1);
  EXPECT_EQ(run_curv("render " + shell_quoted(torus_file()) + " -o - --views 2 -q").exit_code, 1);
  EXPECT_TRUE(names_in(dir).empty());
  // A sweep that fails on writing its third view leaves none of them: a directory stands where
  // x_002.png would go.
  fs::create_directories(dir / "x_002.png");
  const auto r = run_curv("render " + shell_quoted(torus_file()) +
                          " --views 3 --size 40x30 -q -o " + shell_quoted(dir / "x.png"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(names_in(dir), std::set<std::string>{"x_002.png"});
}

}  // namespace
}  // namespace curv::test
