// `curv render` end to end: outputs, statistics, comparison sheets, exit codes.
#include "curv/io/write.h"
#include "curv/render/image.h"
#include "render/render_test_util.h"
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace curv::test {
namespace {

std::filesystem::path torus_file() {
  static const std::filesystem::path path = [] {
    const auto p = temp_dir() / "torus.off";
    write_off(p.string(), generate(AnalyticSurface::torus, 6000).mesh);
    return p;
  }();
  return path;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(RenderCli, WritesPngSvgAndStats) {
  if (!std::filesystem::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir();
  const auto r =
      run_curv("render " + shell_quoted(torus_file()) + " -o " + shell_quoted(dir / "t.png") +
               " --size 300x200 --view -90,15 --svg " + shell_quoted(dir / "t.svg") + " --stats " +
               shell_quoted(dir / "t.json") + " --lines contours,suggestive,ridges,valleys -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet
  const render::Image img = render::read_png((dir / "t.png").string());
  EXPECT_EQ(img.width, 300);
  EXPECT_EQ(img.height, 200);
  const auto j = read_json(dir / "t.json");
  EXPECT_EQ(j["method"], "robust");  // the default method
  EXPECT_GT(j["feature_size"].get<double>(), 0.0);
  EXPECT_NEAR(j["sc_test_threshold"].get<double>(),
              0.01 / std::pow(j["feature_size"].get<double>(), 2), 1e-9);
  for (const char* t : {"contours", "suggestive", "ridges", "valleys", "apparent", "boundaries"}) {
    ASSERT_TRUE(j["lines"].contains(t)) << t;
    for (const char* k : {"segments", "length", "ink", "pixels"})
      EXPECT_TRUE(j["lines"][t].contains(k));
  }
  EXPECT_GT(j["lines"]["contours"]["pixels"].get<long long>(), 100);
  EXPECT_GT(j["lines"]["suggestive"]["segments"].get<int>(), 0);
  EXPECT_EQ(j["lines"]["valleys"]["length"].get<double>() >= 0.0, true);
  EXPECT_EQ(j["lines"]["boundaries"]["segments"].get<int>(), 0);
  std::ifstream svg(dir / "t.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("<g id=\"contours\""), std::string::npos);
  EXPECT_NE(text.find("<polyline"), std::string::npos);
  EXPECT_GT(j["svg_polylines"].get<int>(), 0);
}

TEST(RenderCli, CompareSheetUsesOneFeatureSize) {
  if (!std::filesystem::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir();
  const auto r =
      run_curv("render " + shell_quoted(torus_file()) + " --compare rusinkiewicz,rusinkiewicz -o " +
               shell_quoted(dir / "s.png") + " --size 200x150 --view -90,15 --stats " +
               shell_quoted(dir / "s.json") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const render::Image img = render::read_png((dir / "s.png").string());
  EXPECT_EQ(img.width, 2 * 200 + 8);
  EXPECT_EQ(img.height, 150 + render::text_height(2) + 8);
  const auto j = read_json(dir / "s.json");
  ASSERT_EQ(j["methods"].size(), 2u);
  const double fs = j["feature_size"].get<double>();
  for (const auto& m : j["methods"]) {
    EXPECT_EQ(m["feature_size"].get<double>(), fs);
    EXPECT_FALSE(m["feature_size_auto"].get<bool>());
  }
  EXPECT_EQ(j["methods"][0]["lines"], j["methods"][1]["lines"]);  // same method, same picture
  // A given feature size is used as is.
  const auto r2 = run_curv(
      "render " + shell_quoted(torus_file()) + " -o " + shell_quoted(dir / "g.png") +
      " --size 100x80 --feature-size 0.25 --stats " + shell_quoted(dir / "g.json") + " -q");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(read_json(dir / "g.json")["feature_size"].get<double>(), 0.25);
}

TEST(RenderCli, ExitCodes) {
  if (!std::filesystem::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir();
  const std::string in = shell_quoted(torus_file()), out = " -o " + shell_quoted(dir / "x.png");
  EXPECT_EQ(run_curv("render " + in + out + " --size 30").exit_code, 1);
  EXPECT_EQ(run_curv("render " + in + out + " --size 0x10").exit_code, 1);
  EXPECT_EQ(run_curv("render " + in + out + " --lines contours,bogus").exit_code, 1);
  EXPECT_EQ(run_curv("render " + in + out + " --ar-threshold -1").exit_code, 1);
  EXPECT_EQ(run_curv("render " + in + out + " --method nosuch").exit_code, 1);
  EXPECT_EQ(run_curv("render " + in + out + " --view 1,2 --lookat 0,0,5,0,0,0").exit_code, 1);
  EXPECT_EQ(run_curv("render " + in + out + " --feature-size -1").exit_code, 1);
  EXPECT_EQ(run_curv("render " + in + out + " --shade glossy").exit_code, 1);
  EXPECT_EQ(run_curv("render " + shell_quoted(dir / "missing.off") + out).exit_code, 2);
  EXPECT_EQ(
      run_curv("render " + in + " -o " + shell_quoted(dir / "no" / "dir" / "x.png")).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));  // nothing written by failed runs
}

// `curv render --curvature` draws from `curv estimate --derivatives --csv` output: the same
// picture as estimating in render (the CSV holds every double exactly), and clear refusals.
TEST(RenderCli, CurvatureFromAFileDrawsTheSamePicture) {
  if (!std::filesystem::exists(curv_exe())) GTEST_SKIP() << "curv executable not built";
  const auto dir = temp_dir();
  const std::string mesh = shell_quoted(torus_file());
  const std::string draw = " --size 240x180 --view -90,15 -q";
  ASSERT_EQ(run_curv("estimate " + mesh + " -m rusinkiewicz --derivatives --csv " +
                     shell_quoted(dir / "d.csv") + " -q")
                .exit_code,
            0);
  ASSERT_EQ(
      run_curv("estimate " + mesh + " -m rusinkiewicz --csv " + shell_quoted(dir / "k.csv") + " -q")
          .exit_code,
      0);
  const auto est =
      run_curv("render " + mesh + " -m rusinkiewicz -o " + shell_quoted(dir / "est.png") + draw);
  ASSERT_EQ(est.exit_code, 0) << est.err;
  const auto file = run_curv("render " + mesh + " --curvature " + shell_quoted(dir / "d.csv") +
                             " -o " + shell_quoted(dir / "file.png") + " --stats " +
                             shell_quoted(dir / "file.json") + draw);
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_EQ(read_file(dir / "est.png"), read_file(dir / "file.png"));
  EXPECT_EQ(read_json(dir / "file.json")["method"], "file:" + (dir / "d.csv").string());
  // Suggestive contours need the derivative columns; contours alone do not.
  const auto no_d = run_curv("render " + mesh + " --curvature " + shell_quoted(dir / "k.csv") +
                             " -o " + shell_quoted(dir / "x.png") + draw);
  EXPECT_EQ(no_d.exit_code, 2);
  EXPECT_NE(no_d.err.find("no derivative columns"), std::string::npos) << no_d.err;
  EXPECT_EQ(run_curv("render " + mesh + " --curvature " + shell_quoted(dir / "k.csv") +
                     " --lines contours -o " + shell_quoted(dir / "c.png") + draw)
                .exit_code,
            0);
  // A CSV of another mesh, and options that contradict the file.
  const auto other = temp_dir() / "other.off";
  write_off(other.string(), generate(AnalyticSurface::sphere, 500).mesh);
  const auto rows =
      run_curv("render " + shell_quoted(other) + " --curvature " + shell_quoted(dir / "d.csv") +
               " -o " + shell_quoted(dir / "x.png") + draw);
  EXPECT_EQ(rows.exit_code, 2);
  EXPECT_NE(rows.err.find("rows, the mesh has"), std::string::npos) << rows.err;
  EXPECT_EQ(run_curv("render " + mesh + " --curvature " + shell_quoted(dir / "d.csv") +
                     " -m robust -o " + shell_quoted(dir / "x.png") + draw)
                .exit_code,
            1);
  EXPECT_EQ(run_curv("render " + mesh + " --curvature " + shell_quoted(dir / "d.csv") +
                     " --compare robust,cubic -o " + shell_quoted(dir / "x.png") + draw)
                .exit_code,
            1);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

}  // namespace
}  // namespace curv::test
