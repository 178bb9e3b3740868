// .seg files (strict reader, writer) and the coloured PLY.
#include "support/test_support.h"

#include "curv/core/error.h"
#include "curv/io/read.h"
#include "curv/segment/palette.h"
#include "curv/segment/seg_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

namespace curv::test {
namespace {

std::string message_of(const std::string& text, int faces) {
  try {
    segment::parse_seg("x.seg", text, faces);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SegFile, ReadsPlainAndToleratesBlanksAndCrlf) {
  EXPECT_EQ(segment::parse_seg("a.seg", "0\n1\n1\n2\n", 4), (std::vector<int>{0, 1, 1, 2}));
  EXPECT_EQ(segment::parse_seg("a.seg", "0\n1\n1\n2", 4),
            (std::vector<int>{0, 1, 1, 2}));  // no final newline
  EXPECT_EQ(segment::parse_seg("a.seg", " 3\t\r\n0 \r\n", 2), (std::vector<int>{3, 0}));
  EXPECT_EQ(segment::parse_seg("a.seg", "7\n+2\n", 2),
            (std::vector<int>{7, 2}));  // not compact: fine
  EXPECT_EQ(segment::parse_seg("a.seg", "", 0), std::vector<int>{});
}

TEST(SegFile, StrictErrorsNameFileAndLine) {
  EXPECT_EQ(
      message_of("0\n1\n", 3),
      "x.seg:3: found 2 labels, the mesh has 3 faces (one label per line, one line per face)");
  EXPECT_EQ(message_of("0\n1\n2\n", 2),
            "x.seg:3: more labels than the mesh's 2 faces (one label per line, one line per face)");
  EXPECT_EQ(message_of("0\n1.5\n", 2), "x.seg:2: not an integer: '1.5'");
  EXPECT_EQ(message_of("0\nabc\n", 2), "x.seg:2: not an integer: 'abc'");
  EXPECT_EQ(message_of("0\n1 2\n", 2), "x.seg:2: not an integer: '1 2'");
  EXPECT_EQ(message_of("0\n-1\n", 2), "x.seg:2: negative label -1 (labels are 0, 1, 2, ...)");
  EXPECT_EQ(message_of("0\n\n1\n", 2), "x.seg:2: empty line (expected one integer label per face)");
  EXPECT_EQ(message_of("99999999999\n", 1), "x.seg:1: label out of range: 99999999999");
  EXPECT_EQ(message_of("0\n+\n", 2), "x.seg:2: not an integer: '+'");
  EXPECT_EQ(message_of("+-4", 1),
            "x.seg:1: not an integer: '+-4'");  // a sign after the '+' (fuzzer finding)
  EXPECT_EQ(message_of("++4", 1), "x.seg:1: not an integer: '++4'");
  // Messages stay one printable line.
  EXPECT_EQ(message_of(std::string("0\n1\x01\n"), 2), "x.seg:2: not an integer: '1\\x01'");
  EXPECT_EQ(message_of(std::string(60, 'a') + "\n", 1),
            "x.seg:1: not an integer: '" + std::string(40, 'a') + "...'");
  EXPECT_EQ(message_of("0\n-1\x7f\n", 2), "x.seg:2: not an integer: '-1\\x7f'");
  EXPECT_THROW(segment::read_seg("/nonexistent/dir/file.seg", 1), InputError);
}

TEST(SegFile, WriteReadRoundTrip) {
  const auto dir = temp_dir();
  const std::vector<int> labels{0, 0, 3, 1, 2, 2, 10};
  segment::write_seg((dir / "r.seg").string(), labels);
  EXPECT_EQ(segment::read_seg((dir / "r.seg").string(), 7), labels);
  EXPECT_EQ(segment::format_seg({4, 0}), "4\n0\n");
  EXPECT_THROW(segment::format_seg({-3}), UsageError);
}

TEST(SegFile, ColoredPlyReadsBackWithFaceColours) {
  const std::string off = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  const Surface mesh = read_surface_from_memory("sq.off", off);
  const auto dir = temp_dir();
  for (bool ascii : {false, true}) {
    const std::string path = (dir / (ascii ? "a.ply" : "b.ply")).string();
    segment::write_segmentation_ply(path, mesh, {0, 5}, {ascii});
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string s = ss.str();
    const std::size_t end = s.find("end_header\n");
    ASSERT_NE(end, std::string::npos);
    const std::string header = s.substr(0, end);
    EXPECT_NE(header.find("element face 2\nproperty list uchar int vertex_indices\nproperty uchar "
                          "red\nproperty uchar green\nproperty uchar blue\n"),
              std::string::npos);
    // The mesh reader accepts it (extra face properties are skipped) with the same geometry.
    const Surface back = read_surface(path);
    EXPECT_EQ(back.faces, mesh.faces);
    EXPECT_EQ(back.positions, mesh.positions);
    const auto c5 = segment::region_color(5);
    if (ascii) {
      EXPECT_NE(s.find("3 0 2 3 " + std::to_string(c5[0]) + " " + std::to_string(c5[1]) + " " +
                       std::to_string(c5[2]) + "\n"),
                std::string::npos);
    } else {
      EXPECT_EQ(s.size(), end + 11 + 4 * 3 * 8 + 2 * (1 + 12 + 3));
      EXPECT_EQ(std::memcmp(s.data() + s.size() - 3, c5.data(), 3), 0);
    }
  }
  EXPECT_THROW(segment::write_segmentation_ply((dir / "c.ply").string(), mesh, {0}), UsageError);
}

}  // namespace
}  // namespace curv::test
