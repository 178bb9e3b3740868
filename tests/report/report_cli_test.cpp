// `curv compare INPUT -o REPORT_DIR` end to end: the report is complete (every picture, table,
// caption and link), deterministic (byte-identical files for any thread count), its shared scales
// really are shared (checked against numbers recomputed here from the library, and on the pixels),
// and the page opens in headless Chromium without errors (skipped where `chromium` is absent).
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/io/colormap.h"
#include "curv/io/read.h"
#include "curv/io/read_csv.h"
#include "curv/render/colormap.h"
#include "curv/render/image.h"
#include "curv/render/lines.h"
#include "render/render_test_util.h"
#include "report/report_files.h"
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace curv::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The report recomputes what this test recomputes with the same code and options: equal up to
// the last bits of a percentile read back from JSON.
constexpr double kSameNumber = 1e-12;
// Colours of a shaded, supersampled map pixel against the colour map: a few 8-bit levels
// (shading at the centre of a sphere is 1 within 1e-3, the estimates of H within 1e-2).
constexpr int kColourLevels = 4;

const std::vector<std::string> kMethods = {"robust", "rusinkiewicz", "normal-cycle", "cubic"};
const std::string kMethodList = "robust,rusinkiewicz,normal-cycle,cubic";

std::string render_upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Values of an HTML attribute (src, href, width, ...) in document order.
std::vector<std::string> attributes(const std::string& html, const std::string& name) {
  std::vector<std::string> out;
  const std::regex re(" " + name + "=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1].str());
  return out;
}

// The test meshes: a small torus with its truth (and the same points as a cloud), a sphere.
struct Inputs {
  fs::path dir, torus, truth, sphere, cloud;
  Inputs() {
    dir = temp_dir();
    torus = dir / "torus.off";
    truth = dir / "torus_truth.csv";
    sphere = dir / "sphere.off";
    cloud = dir / "torus.xyz";
    const auto t = run_curv("generate -s torus -n 1200 -o " + shell_quoted(torus) + " --truth " +
                            shell_quoted(truth) + " -q");
    const auto s = run_curv("generate -s sphere -n 1000 -o " + shell_quoted(sphere) + " -q");
    if (t.exit_code != 0 || s.exit_code != 0) return;
    std::ofstream out(cloud);
    for (const auto& p : read_surface(torus.string()).positions)
      out << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
};
const Inputs& inputs() {
  static const Inputs in;
  return in;
}

// The main report: every kind, ground truth, one K and R for the segmentations.
const std::string kReportOptions =
    " --methods " + kMethodList + " --size 200x170 --clusters 4 --regions 3 -q";
struct Report {
  fs::path dir;
  CommandResult run;
};
const Report& torus_report() {
  static const Report r = [] {
    Report rep;
    rep.dir = temp_dir() / "report";
    rep.run =
        run_curv("compare " + shell_quoted(inputs().torus) + " --truth " +
                 shell_quoted(inputs().truth) + kReportOptions + " -o " + shell_quoted(rep.dir));
    return rep;
  }();
  return r;
}

// Whether the build has the segmentation library: the report then has segmentations (its default
// --what is every kind the build can draw), and they are checked; without it they are absent.
bool has_segments(const json& report) {
  for (const auto& k : report["what"])
    if (k == "segments") return true;
  return false;
}

#define REQUIRE_CURV()                                                        \
  do {                                                                        \
    if (!fs::exists(curv_exe())) GTEST_SKIP() << "curv executable not built"; \
    ASSERT_TRUE(fs::exists(inputs().torus)) << "curv generate failed";        \
  } while (0)

// The fields the report's estimates are, recomputed in this process with the same defaults.
std::vector<CurvatureField> estimates(const Surface& mesh) {
  std::vector<CurvatureField> out;
  for (const auto& m : kMethods) {
    EstimateOptions eo;
    eo.method = parse_method(m);
    RunOptions run;
    run.derivatives = method_info(eo.method).derivatives;
    out.push_back(estimate_curvature(mesh, eo, run));
  }
  return out;
}

render::Image crop(const render::Image& im, const json& rect) {
  const int x0 = rect["x"], y0 = rect["y"], w = rect["width"], h = rect["height"];
  render::Image out(w, h);
  for (int y = 0; y < h; ++y)
    std::copy(im.pixel(x0, y0 + y), im.pixel(x0, y0 + y) + 4 * w, out.pixel(0, y));
  return out;
}

TEST(ReportCli, CompleteWithCaptionsAndRelativeLinks) {
  REQUIRE_CURV();
  const Report& rep = torus_report();
  ASSERT_EQ(rep.run.exit_code, 0) << rep.run.err;
  // The statistics table is still printed, with the accuracy against the truth.
  EXPECT_NE(rep.run.out.find("Spearman"), std::string::npos);
  EXPECT_NE(rep.run.out.find("Accuracy against"), std::string::npos);
  const json j = read_json(rep.dir / "report.json");
  const bool seg = has_segments(j);
  std::set<std::string> want = {"index.html",    "report.json", "stats.csv",
                                "curvature.png", "errors.png",  "contours.png"};
  if (seg) want.insert("segments.png");
  EXPECT_EQ(listing(rep.dir), want) << "no temporary files left, nothing missing";
  std::set<std::string> listed;
  for (const auto& f : j["files"]) listed.insert(f.get<std::string>());
  EXPECT_EQ(listed, want);

  const std::string html = read_file(rep.dir / "index.html");
  EXPECT_EQ(html.find("<script"), std::string::npos) << "no scripts";
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  const auto srcs = attributes(html, "src"), widths = attributes(html, "width"),
             heights = attributes(html, "height");
  ASSERT_EQ(srcs.size(), seg ? 4u : 3u) << "curvature, errors, contours, segments";
  ASSERT_EQ(widths.size(), srcs.size());
  for (size_t i = 0; i < srcs.size(); ++i) {
    EXPECT_EQ(srcs[i].find('/'), std::string::npos) << "relative, in the report: " << srcs[i];
    ASSERT_TRUE(fs::exists(rep.dir / srcs[i])) << srcs[i];
    const render::Image im = render::read_png((rep.dir / srcs[i]).string());
    EXPECT_EQ(std::to_string(im.width), widths[i]) << srcs[i];
    EXPECT_EQ(std::to_string(im.height), heights[i]) << srcs[i];
  }
  for (const auto& href : attributes(html, "href")) {
    if (href.rfind('#', 0) == 0) {
      EXPECT_NE(html.find("id=\"" + href.substr(1) + "\""), std::string::npos) << href;
    } else {
      EXPECT_EQ(href.find(':'), std::string::npos) << href;
      EXPECT_TRUE(fs::exists(rep.dir / href)) << href;
    }
  }
  // A caption under every picture; the captions say what is shared.
  EXPECT_EQ(count_of(html, "<figcaption>"), static_cast<int>(srcs.size()));
  EXPECT_NE(html.find("ONE symmetric scale shared by all 12 panels"), std::string::npos);
  EXPECT_NE(html.find("ONE feature size for every method"), std::string::npos);
  EXPECT_NE(html.find("normal-cycle: contours and boundaries only"), std::string::npos);
  if (seg) {
    EXPECT_NE(html.find("K = 4 clusters, R = 3 regions"), std::string::npos);
  }
  EXPECT_NE(html.find("RMS errors over interior vertices"), std::string::npos);
  // The sheets: 3 rows x 4 methods of maps, one panel per method for the others, each labelled.
  EXPECT_EQ(j["curvature"]["panels"].size(), 12u);
  EXPECT_EQ(j["errors"]["panels"].size(), 12u);
  EXPECT_EQ(j["contours"]["panels"].size(), 4u);
  if (seg) {
    EXPECT_EQ(j["segments"]["panels"].size(), 4u);
  }
  for (const char* kind : {"curvature", "errors", "contours", "segments"}) {
    if (!j.contains(kind)) continue;
    for (const auto& p : j[kind]["panels"]) EXPECT_FALSE(p["label"].get<std::string>().empty());
  }
  // stats.csv: a header and one row per method, with the accuracy columns.
  const std::string csv = read_file(rep.dir / "stats.csv");
  EXPECT_EQ(count_of(csv, "\n"), 5);
  EXPECT_NE(csv.find("rms_k1"), std::string::npos);
}

TEST(ReportCli, ByteIdenticalForAnyThreadCount) {
  REQUIRE_CURV();
  const Report& rep = torus_report();
  ASSERT_EQ(rep.run.exit_code, 0) << rep.run.err;
  const fs::path again = temp_dir() / "again";
  const auto r =
      run_curv("compare " + shell_quoted(inputs().torus) + " --truth " +
               shell_quoted(inputs().truth) + kReportOptions + " -j 1 -o " + shell_quoted(again));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(listing(again), listing(rep.dir));
  for (const auto& name : listing(rep.dir))
    EXPECT_TRUE(read_file(rep.dir / name) == read_file(again / name))
        << name << " differs between runs";
}

// The curvature scale is the reference's 95th percentile of |H|, recomputed here; every map
// panel uses it, and their colour bars are pixel for pixel the same. The error scale is the
// 95th percentile of |error| pooled over methods and quantities, recomputed here.
TEST(ReportCli, CurvatureAndErrorScalesAreShared) {
  REQUIRE_CURV();
  const Report& rep = torus_report();
  ASSERT_EQ(rep.run.exit_code, 0) << rep.run.err;
  const json j = read_json(rep.dir / "report.json");
  const Surface mesh = read_surface(inputs().torus.string());
  const std::vector<CurvatureField> fields = estimates(mesh);
  const double limit = robust_curvature_limit(fields[0]);
  EXPECT_NEAR(j["curvature"]["limit"].get<double>(), limit, kSameNumber * limit);
  const std::vector<TruthVertex> truth = read_truth_csv(inputs().truth.string());
  std::vector<double> err;
  for (const auto& f : fields)
    for (size_t i = 0; i < truth.size(); ++i) {
      if (!truth[i].interior || !status_has_estimate(f.vertices[i].status)) continue;
      const auto& v = f.vertices[i];
      err.push_back(std::abs(v.mean() - 0.5 * (truth[i].k1 + truth[i].k2)));
      err.push_back(std::abs(v.k1 - truth[i].k1));
      err.push_back(std::abs(v.k2 - truth[i].k2));
    }
  ASSERT_FALSE(err.empty());
  auto at = err.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(err.size() - 1));
  std::nth_element(err.begin(), at, err.end());
  EXPECT_NEAR(j["errors"]["limit"].get<double>(), *at, kSameNumber * *at);
  EXPECT_GT(*at, 0.0);

  for (const char* kind : {"curvature", "errors"}) {
    const render::Image sheet =
        render::read_png((rep.dir / j[kind]["file"].get<std::string>()).string());
    const json& panels = j[kind]["panels"];
    std::set<std::string> titles;
    std::vector<render::Image> bars;
    for (const auto& p : panels) {
      EXPECT_EQ(p["limit"].get<double>(), j[kind]["limit"].get<double>()) << kind;
      bars.push_back(crop(sheet, p["bar"]));
    }
    // Same gradient in every panel; the whole legend (ticks and tick labels) is identical among
    // the panels of one quantity (only the title differs between quantities).
    for (size_t i = 1; i < bars.size(); ++i)
      EXPECT_EQ(bars[i].rgba, bars[0].rgba) << kind << " panel " << i;
    const int ncol = static_cast<int>(kMethods.size());
    for (int row = 0; row < 3; ++row)
      for (int col = 1; col < ncol; ++col) {
        const json &a = panels[row * ncol], &b = panels[row * ncol + col];
        json legend_a = a["panel"], legend_b = b["panel"];
        const int map_w = a["map"]["width"];
        legend_a["x"] = legend_a["x"].get<int>() + map_w;
        legend_b["x"] = legend_b["x"].get<int>() + map_w;
        legend_a["width"] = legend_b["width"] = legend_a["width"].get<int>() - map_w;
        EXPECT_EQ(crop(sheet, legend_a).rgba, crop(sheet, legend_b).rgba)
            << kind << " row " << row << " col " << col;
      }
  }
}

// The clamp really is applied to every method: on the unit sphere (H = k1 = k2 = 1) seen from +x,
// with --clamp 2 the centre of every map panel has the colour of that method's own estimate at
// the vertex in the middle of the view (about 1/2 of the scale), and with the automatic clamp
// (the reference's p95 |H|, about 1) that of the same estimate on the automatic scale.
TEST(ReportCli, OneClampForEveryMethodOnTheSphere) {
  REQUIRE_CURV();
  const Surface mesh = read_surface(inputs().sphere.string());
  const std::vector<CurvatureField> fields = estimates(mesh);
  int mid = 0;  // the vertex nearest (1, 0, 0), which the view axis meets
  for (int i = 0; i < mesh.num_vertices(); ++i)
    if ((mesh.positions[i] - Vec3(1, 0, 0)).norm() < (mesh.positions[mid] - Vec3(1, 0, 0)).norm())
      mid = i;
  for (double clamp : {2.0, 0.0}) {
    const fs::path dir = temp_dir() / "sphere";
    const auto r = run_curv("compare " + shell_quoted(inputs().sphere) + " --methods " +
                            kMethodList + " --what curvature --view 0,0 --size 160x136 -q -o " +
                            shell_quoted(dir) + (clamp > 0 ? " --clamp 2" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = read_json(dir / "report.json");
    const double limit = j["curvature"]["limit"];
    if (clamp > 0) {
      EXPECT_EQ(limit, clamp);
    } else {
      EXPECT_NEAR(limit, 1.0, 0.05) << "p95 |H| of robust on the unit sphere";
    }
    const render::Image sheet = render::read_png((dir / "curvature.png").string());
    for (const auto& p : j["curvature"]["panels"]) {
      const size_t m = std::find(kMethods.begin(), kMethods.end(), p["method"].get<std::string>()) -
                       kMethods.begin();
      ASSERT_LT(m, kMethods.size());
      const VertexCurvature& v = fields[m].vertices[mid];
      const std::string quantity = p["quantity"];
      const double value = quantity == "H" ? v.mean() : (quantity == "k1" ? v.k1 : v.k2);
      EXPECT_NEAR(value, 1.0, 0.2) << p["label"];
      const int cx = p["map"]["x"].get<int>() + p["map"]["width"].get<int>() / 2;
      const int cy = p["map"]["y"].get<int>() + p["map"]["height"].get<int>() / 2;
      const auto* px = sheet.pixel(cx, cy);
      const render::Rgb want = render::diverging(value, limit);
      EXPECT_NEAR(px[0], render::to_byte(want.r), kColourLevels) << p["label"] << " " << value;
      EXPECT_NEAR(px[1], render::to_byte(want.g), kColourLevels) << p["label"] << " " << value;
      EXPECT_NEAR(px[2], render::to_byte(want.b), kColourLevels) << p["label"] << " " << value;
    }
  }
}

// One feature size (rtsc's rule on the reference, recomputed here) for every line drawing;
// suggestive contours exactly for the methods with derivatives; one K and R for every
// segmentation, and every method's segmentation has R regions.
TEST(ReportCli, OneFeatureSizeAndOneSegmentationSetting) {
  REQUIRE_CURV();
  const Report& rep = torus_report();
  ASSERT_EQ(rep.run.exit_code, 0) << rep.run.err;
  const json j = read_json(rep.dir / "report.json");
  const Surface mesh = read_surface(inputs().torus.string());
  EstimateOptions eo;
  eo.method = Method::robust;
  const double fsize = render::feature_size(estimate_curvature(mesh, eo),
                                            render::bounding_sphere(mesh.positions, mesh.faces));
  EXPECT_NEAR(j["contours"]["feature_size"].get<double>(), fsize, kSameNumber * fsize);
  for (const auto& p : j["contours"]["panels"]) {
    const std::string m = p["method"];
    EXPECT_EQ(p["feature_size"].get<double>(), j["contours"]["feature_size"].get<double>()) << m;
    std::vector<std::string> lines = p["lines"];
    const bool derivs = method_info(parse_method(m)).derivatives;
    EXPECT_EQ(std::find(lines.begin(), lines.end(), "suggestive") != lines.end(), derivs) << m;
    EXPECT_EQ(p["label"].get<std::string>().find("CONTOURS ONLY") != std::string::npos, !derivs)
        << m;
    EXPECT_GT(p["types"]["contours"]["pixels"].get<long long>(), 100) << m;
  }
  if (!has_segments(j))
    GTEST_SKIP() << "this build has no segmentation library: no segmentations to check";
  EXPECT_EQ(j["segments"]["clusters"], 4);
  EXPECT_EQ(j["segments"]["regions"], 3);
  // Each panel is what `curv segment` gives with the same method, K and R (R is an upper bound:
  // a segmentation with fewer regions before merging keeps them).
  for (const auto& p : j["segments"]["panels"]) {
    const std::string m = p["method"];
    const fs::path out = temp_dir() / "seg.json";
    const auto r = run_curv("segment " + shell_quoted(inputs().torus) + " -m " + m +
                            " --clusters 4 --regions 3 -q --json " + shell_quoted(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json s = read_json(out);
    EXPECT_EQ(p["regions"], s["num_regions"]) << m;
    EXPECT_EQ(p["initial_regions"], s["initial_regions"]) << m;
    EXPECT_LE(p["regions"].get<int>(), 3) << m;
    EXPECT_EQ(p["label"].get<std::string>(),
              render_upper(m) + ": " + std::to_string(p["regions"].get<int>()) + " REGIONS");
  }
}

TEST(ReportCli, PointCloudGetsTheTablesAndTheReasonForNoPictures) {
  REQUIRE_CURV();
  const fs::path dir = temp_dir() / "cloud";
  const auto r = run_curv("compare " + shell_quoted(inputs().cloud) +
                          " --methods robust,cubic -q -o " + shell_quoted(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(listing(dir), (std::set<std::string>{"index.html", "report.json", "stats.csv"}));
  const std::string html = read_file(dir / "index.html");
  EXPECT_EQ(count_of(html, "the input is a point cloud and the pictures need a triangle mesh"),
            has_segments(read_json(dir / "report.json")) ? 3 : 2);
  EXPECT_NE(html.find("<td>cubic</td>"), std::string::npos);
}

TEST(ReportCli, BadReportOptionsAreUsageErrors) {
  REQUIRE_CURV();
  const fs::path dir = temp_dir() / "bad";
  const std::string base =
      "compare " + shell_quoted(inputs().torus) + " --methods rusinkiewicz -q ";
  EXPECT_EQ(run_curv(base + "-o " + shell_quoted(dir) + " --what curvature,pictures").exit_code, 1);
  EXPECT_EQ(run_curv(base + "-o " + shell_quoted(dir) + " --view 10").exit_code, 1);
  EXPECT_EQ(run_curv(base + "-o " + shell_quoted(dir) + " --size 10x10").exit_code, 1);
  EXPECT_EQ(run_curv(base + "-o " + shell_quoted(dir) + " --clamp -1").exit_code, 1);
  EXPECT_EQ(run_curv(base + "--view 0,30").exit_code, 1) << "report options need -o";
  EXPECT_FALSE(fs::exists(dir)) << "nothing is written before the options are checked";
  // A truth file of the wrong size is bad input.
  const fs::path wrong = temp_dir() / "sphere_truth.csv";
  ASSERT_EQ(run_curv("generate -s sphere -n 500 -o " + shell_quoted(temp_dir() / "s.off") +
                     " --truth " + shell_quoted(wrong))
                .exit_code,
            0);
  EXPECT_EQ(run_curv(base + "--truth " + shell_quoted(wrong)).exit_code, 2);
}

// --- Headless Chromium -------------------------------------------------------------------------

fs::path find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream s(path ? path : "");
  std::string dir;
  while (std::getline(s, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

struct Browser {
  int exit_code = -1;
  std::string out, err;
};

// Runs Debian's chromium headless with the flags that keep it off the network (stack.md), on a
// fresh profile, with console messages logged to stderr.
Browser run_chromium(const fs::path& exe, const std::string& args, const fs::path& page) {
  const fs::path work = temp_dir();
  const fs::path out = work / "out.txt", err = work / "err.txt";
  const std::string cmd =
      "timeout 120 " + shell_quoted(exe) +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --enable-logging=stderr --v=0 --user-data-dir=" +
      shell_quoted(work / "profile") + " " + args + " " +
      shell_quoted("file://" + fs::absolute(page).string()) + " >" + shell_quoted(out) + " 2>" +
      shell_quoted(err) + " </dev/null";
  const int status = std::system(cmd.c_str());
  Browser b;
  b.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  b.out = read_file(out);
  b.err = read_file(err);
  return b;
}

// Console messages of the page (Chromium logs them as "...:CONSOLE(line)] ..." or
// "...:CONSOLE:line] ..."): errors, warnings and logs alike.
std::vector<std::string> console_lines(const std::string& err) {
  std::vector<std::string> out;
  std::stringstream s(err);
  std::string line;
  while (std::getline(s, line))
    if (line.find(":CONSOLE") != std::string::npos) out.push_back(line);
  return out;
}

// The page of the report, opened in headless Chromium: a screenshot is taken (1280 x 900, with the
// curvature maps' colours in it) without a console message; a copy of the page with a checking
// script shows every image decoded at the size the page declares. The same check flags an image
// that does not exist (added to the copy), so it can fail.
TEST(ReportPage, OpensInHeadlessChromium) {
  REQUIRE_CURV();
  const fs::path chromium = find_on_path("chromium");
  if (chromium.empty())
    GTEST_SKIP() << "chromium is not on PATH: the page was not opened in a browser (Debian: "
                    "apt-get install chromium)";
  const Report& rep = torus_report();
  ASSERT_EQ(rep.run.exit_code, 0) << rep.run.err;
  const fs::path shot = temp_dir() / "page.png";
  const Browser b =
      run_chromium(chromium, "--window-size=1280,900 --screenshot=" + shell_quoted(shot),
                   rep.dir / "index.html");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_TRUE(console_lines(b.err).empty()) << "console messages:\n" << b.err;
  ASSERT_TRUE(fs::exists(shot)) << b.err;
  const render::Image im = render::read_png(shot.string());
  EXPECT_EQ(im.width, 1280);
  EXPECT_EQ(im.height, 900);
  int red = 0, dark = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const auto* p = im.pixel(x, y);
      red += p[0] > 150 && p[1] < 80 && p[2] < 90;  // the convex end of the colour map
      dark += p[0] < 80 && p[1] < 80 && p[2] < 80;  // text
    }
  EXPECT_GT(dark, 2000) << "the page's text is in the screenshot";
  EXPECT_GT(red, 200) << "the curvature maps are in the screenshot";

  // Every image decoded at its declared size; a missing one is reported.
  std::string html = read_file(rep.dir / "index.html");
  const std::string check = R"(<img src="no-such-picture.png" width="10" height="10" alt="">
<script>
window.addEventListener('load', function () {
  var bad = [], n = document.images.length;
  for (var i = 0; i < n; ++i) {
    var im = document.images[i];
    if (!im.complete || im.naturalWidth != im.getAttribute('width') || im.naturalHeight != im.getAttribute('height'))
      bad.push(im.getAttribute('src'));
  }
  var p = document.createElement('pre');
  p.textContent = 'IMAGE' + 'CHECK n=' + n + ' bad=' + bad.join(',') + ' ;';
  document.body.appendChild(p);
});
</script>
)";
  html.replace(html.find("</body>"), 0, check);
  const fs::path copy = rep.dir.parent_path() / "report-check" / "index.html";
  fs::create_directories(copy.parent_path());
  for (const auto& e : fs::directory_iterator(rep.dir))
    fs::copy_file(e.path(), copy.parent_path() / e.path().filename());
  { std::ofstream(copy, std::ios::binary | std::ios::trunc) << html; }
  const Browser d = run_chromium(chromium, "--virtual-time-budget=10000 --dump-dom", copy);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(d.out, m, std::regex("IMAGECHECK n=(\\d+) bad=([^ ]*) ;")))
      << d.out.substr(0, 2000);
  const int pictures = has_segments(read_json(rep.dir / "report.json")) ? 4 : 3;
  EXPECT_EQ(m[1].str(), std::to_string(pictures + 1))
      << "the pictures and the deliberately missing one";
  EXPECT_EQ(m[2].str(), "no-such-picture.png") << "only the missing picture fails to load";
}

}  // namespace
}  // namespace curv::test
