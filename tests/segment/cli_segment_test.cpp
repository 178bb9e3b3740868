// End-to-end: the `curv segment` and `curv segeval` commands.
#include "support/test_support.h"

#include "curv/io/write.h"
#include "curv/segment/seg_file.h"
#include "curv/surfaces/cad_shapes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

#define CURV_REQUIRE_EXE()                                                  \
  do {                                                                      \
    if (!fs::exists(curv_exe()))                                            \
      GTEST_SKIP() << "the curv executable is not built (target curv_app)"; \
  } while (0)

// A rounded box written to OFF once.
const fs::path& rounded_box_off() {
  static const fs::path path = [] {
    BoxOptions bo;
    bo.fillet_radius = 0.2;
    bo.spacing = 0.05;
    const fs::path p = temp_dir() / "rbox.off";
    write_off(p.string(), make_box(bo).mesh);
    return p;
  }();
  return path;
}

TEST(CliSegment, WritesSegPlyJsonDeterministically) {
  CURV_REQUIRE_EXE();
  const fs::path dir = temp_dir();
  const std::string in = shell_quoted(rounded_box_off());
  for (const char* j : {"1", "2"}) {
    const auto r =
        run_curv("segment " + in + " -m rusinkiewicz -o " +
                 shell_quoted(dir / (std::string("a") + j + ".seg")) + " --ply " +
                 shell_quoted(dir / (std::string("a") + j + ".ply")) + " --json " +
                 shell_quoted(dir / (std::string("a") + j + ".json")) + " -j " + j + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
  }
  EXPECT_EQ(read_file(dir / "a1.seg"), read_file(dir / "a2.seg"));
  EXPECT_EQ(read_file(dir / "a1.ply"), read_file(dir / "a2.ply"));
  const std::string seg = read_file(dir / "a1.seg");
  int lines = 0;
  for (char c : seg) lines += c == '\n';
  const auto j = nlohmann::json::parse(read_file(dir / "a1.json"));
  EXPECT_EQ(lines, j["input_faces"].get<int>());
  EXPECT_EQ(j["num_regions"].get<int>(), 26);
  EXPECT_EQ(j["regions"].size(), 26u);
  int faces = 0;
  for (const auto& r : j["regions"]) {
    faces += r["faces"].get<int>();
    EXPECT_GT(r["area"].get<double>(), 0.0);
    EXPECT_TRUE(r.contains("mean_k1") && r.contains("mean_k2"));
  }
  EXPECT_EQ(faces, lines);
  for (const char* t : {"read", "curvature", "segmentation", "merging"})
    EXPECT_TRUE(j["timings"].contains(t)) << t;
  EXPECT_EQ(read_file(dir / "a1.ply").rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
}

TEST(CliSegment, RegionCountAndUsageErrors) {
  CURV_REQUIRE_EXE();
  const fs::path dir = temp_dir();
  const std::string in = shell_quoted(rounded_box_off());
  auto r = run_curv("segment " + in + " -m rusinkiewicz -r 6 -o " + shell_quoted(dir / "r6.seg") +
                    " --json " + shell_quoted(dir / "r6.json") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "r6.json"))["num_regions"].get<int>(), 6);
  EXPECT_EQ(run_curv("segment " + in + " -r 6 -t 0.1 -o " + shell_quoted(dir / "x.seg")).exit_code,
            1);  // exclusive
  EXPECT_EQ(run_curv("segment " + in + " -m nosuch -o " + shell_quoted(dir / "x.seg")).exit_code,
            1);
  EXPECT_EQ(run_curv("segment " + in).exit_code, 1);  // nothing to write
  EXPECT_EQ(run_curv("segment " + shell_quoted(dir / "missing.off") + " -o " +
                     shell_quoted(dir / "x.seg"))
                .exit_code,
            2);
  EXPECT_FALSE(fs::exists(dir / "x.seg"));
}

TEST(CliSegeval, ScoresAgainstReferences) {
  CURV_REQUIRE_EXE();
  const fs::path dir = temp_dir();
  const std::string in = shell_quoted(rounded_box_off());
  ASSERT_EQ(run_curv("segment " + in + " -m rusinkiewicz -o " + shell_quoted(dir / "s.seg") + " -q")
                .exit_code,
            0);
  auto r = run_curv("segeval " + in + " " + shell_quoted(dir / "s.seg") + " " +
                    shell_quoted(dir / "s.seg") + " --json " + shell_quoted(dir / "e.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1-RI"), std::string::npos);
  const auto j = nlohmann::json::parse(read_file(dir / "e.json"));
  EXPECT_EQ(j["mean"]["rand_index_error"].get<double>(), 0.0);
  EXPECT_EQ(j["mean"]["hamming"].get<double>(), 0.0);
  // A .seg with a line too few: exit 2 naming the file and line.
  std::string seg = read_file(dir / "s.seg");
  seg.erase(seg.rfind('\n', seg.size() - 2) + 1);
  { std::ofstream(dir / "short.seg") << seg; }
  r = run_curv("segeval " + in + " " + shell_quoted(dir / "short.seg") + " " +
               shell_quoted(dir / "s.seg"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("short.seg:"), std::string::npos) << r.err;
  { std::ofstream(dir / "neg.seg") << "-1\n"; }
  r = run_curv("segeval " + in + " " + shell_quoted(dir / "s.seg") + " " +
               shell_quoted(dir / "neg.seg"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("neg.seg:1: negative label"), std::string::npos) << r.err;
}

TEST(CliSegeval, PrincetonTableValues) {
  CURV_REQUIRE_SHARED_DATA();
  CURV_REQUIRE_EXE();
  const fs::path d = shared_data_dir() / "psb" / "341";
  const auto r = run_curv("segeval " + shell_quoted(d / "341.off") + " " +
                          shell_quoted(d / "341_0.seg") + " " + shell_quoted(d / "341_1.seg"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("0.0316314"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.0198036"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace curv::test
