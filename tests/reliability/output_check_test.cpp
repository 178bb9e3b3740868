// The output checkers the reliability tests rely on catch what they must: non-finite numbers,
// truncation, wrong counts, corrupt PNGs.
#include "reliability/output_check.h"
#include "support/test_support.h"

#include "curv/io/write.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <limits>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

fs::path file(const std::string& name, const std::string& bytes) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string le_double(double v) {
  std::string s(8, '\0');
  std::memcpy(s.data(), &v, 8);
  return s;
}

TEST(OutputCheck, CsvNonFiniteFieldsRowCountsAndRaggedRows) {
  EXPECT_EQ(check_csv(file("a.csv", "k1,k2,status\n1,2,ok\n0,-0.5,degenerate\n"), 2), "");
  EXPECT_NE(check_csv(file("b.csv", "k1,k2,status\n1,nan,ok\n")), "");
  EXPECT_NE(check_csv(file("c.csv", "k1,k2,status\n-inf,1,ok\n")), "");
  EXPECT_NE(check_csv(file("d.csv", "k1,k2,status\n1,2e999,ok\n")), "");  // overflows to inf
  EXPECT_NE(check_csv(file("e.csv", "k1,k2,status\n1,2\n")), "");
  EXPECT_NE(check_csv(file("f.csv", "k1,k2,status\n1,2,ok\n"), 3), "");
}

TEST(OutputCheck, PlyBinaryAndAsciiNonFiniteAndTruncated) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
      "property uchar red\nend_header\n";
  EXPECT_EQ(check_ply(file("a.ply", header + le_double(1.5) + "\x07" + le_double(-2) + "\x08"), 2),
            "");
  EXPECT_NE(
      check_ply(file("b.ply", header + le_double(1.5) + "\x07" +
                                  le_double(std::numeric_limits<double>::quiet_NaN()) + "\x08")),
      "");
  EXPECT_NE(check_ply(file("c.ply", header + le_double(1.5) + "\x07")), "");  // truncated
  EXPECT_NE(
      check_ply(file("d.ply", header + le_double(1.5) + "\x07" + le_double(-2) + "\x08" + "x")),
      "");
  EXPECT_NE(check_ply(file("e.ply", header + le_double(1.5) + "\x07" + le_double(-2) + "\x08"), 3),
            "");
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(check_ply(file("f.ply", ascii + "1\n2\n3 0 1 1\n"), 2, 1), "");
  EXPECT_NE(check_ply(file("g.ply", ascii + "1\ninf\n3 0 1 1\n")), "");
  EXPECT_NE(check_ply(file("h.ply", ascii + "1\n2\n3 0 1\n")), "");
  // What the suite writes passes.
  Surface s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.faces = {{0, 1, 2}};
  set_identity_face_source(s);
  CurvatureField f;
  f.vertices.resize(3);
  const fs::path out = temp_dir() / "k.ply";
  write_curvature_ply(out.string(), s, f);
  EXPECT_EQ(check_ply(out, 3, 1), "");
}

TEST(OutputCheck, JsonMarkupSegAndPng) {
  EXPECT_EQ(
      check_json(file("a.json", R"({"a": [1, 2.5, {"b": -3e-7}], "c": "nan is a word here"})")),
      "");
  EXPECT_NE(check_json(file("b.json", R"({"a": NaN})")), "");
  EXPECT_NE(check_json(file("c.json", R"({"a": 1e999})")), "");
  EXPECT_NE(check_json(file("d.json", R"({"a": [1, 2)")), "");
  EXPECT_EQ(check_markup(file("a.svg", "<svg><polyline points=\"1,2 3,4\"/></svg>"), "</svg>"), "");
  EXPECT_NE(check_markup(file("b.svg", "<svg><polyline points=\"1,nan 3,4\"/></svg>"), "</svg>"),
            "");
  EXPECT_NE(check_markup(file("c.svg", "<svg><polyline points=\"1,2"), "</svg>"), "");
  EXPECT_EQ(check_seg(file("a.seg", "0\n1\n1\n"), 3), "");
  EXPECT_NE(check_seg(file("b.seg", "0\n1\n"), 3), "");
  EXPECT_NE(check_seg(file("c.seg", "0\n-1\n1\n"), 3), "");
  // A 1 x 1 PNG from the suite's own PNG writer is checked by the other tests; here corruption.
  const std::string sig = "\x89PNG\r\n\x1a\n";
  EXPECT_NE(check_png(file("a.png", sig)), "");
  EXPECT_NE(check_png(file("b.png", "not a png")), "");
  std::string ihdr = std::string("\0\0\0\x0d", 4) + "IHDR" +
                     std::string("\0\0\0\x01\0\0\0\x01\x08\x02\0\0\0", 13) +
                     std::string("\0\0\0\0", 4);  // wrong CRC
  EXPECT_NE(check_png(file("c.png", sig + ihdr)), "");
  EXPECT_EQ(unexpected_entries(file("x.txt", "").parent_path(), {"x.txt"}).size(), 0u);
  EXPECT_EQ(
      unexpected_entries(file(".k.ply.tmp.1.0", "").parent_path(), {}).count(".k.ply.tmp.1.0"), 1u);
}

}  // namespace
}  // namespace curv::test
