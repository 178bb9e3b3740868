// Valid input through curv::read_surface: every format round-trips a small cube or tetrahedron
// written by the test itself, and the report counts what the reader saw.
#include "curv/core/error.h"
#include "curv/io/read.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace {

using curv::Face;
using curv::InputError;
using curv::ReadOptions;
using curv::ReadReport;
using curv::Surface;
using curv::Vec3;

// A polygon mesh as the test writes it.
struct PolyMesh {
  std::vector<Vec3> positions;
  std::vector<std::vector<int>> polygons;
};

// Unit cube scaled by 0.1 x (1, 2, 3) (values that are not exact in binary), 6 outward quads,
// plus a ninth vertex no face uses.
PolyMesh cube_with_unreferenced() {
  PolyMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(0.1 * (i == 1 || i == 2 || i == 5 || i == 6),
                             0.2 * (i == 2 || i == 3 || i == 6 || i == 7), 0.3 * (i >= 4));
  m.positions.emplace_back(5.5, -5.25, 1e-6);
  m.polygons = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  return m;
}

// x rounded to float. Out of line on purpose: g++ 12 at -O3 (SLP vectorizer) drops the rounding
// in `Vec3(static_cast<float>(p.x()), static_cast<float>(p.y()), ...)` for the first two
// components (seen here with Eigen 3.4).
[[gnu::noinline]] double to_float(double x) { return static_cast<double>(static_cast<float>(x)); }

// The same cube with coordinates exact in float (for binary float formats).
PolyMesh float_cube() {
  PolyMesh m = cube_with_unreferenced();
  for (Vec3& p : m.positions) p = Vec3(to_float(p.x()), to_float(p.y()), to_float(p.z()));
  return m;
}

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string write_off(const PolyMesh& m) {
  std::string s = "OFF\n" + std::to_string(m.positions.size()) + " " +
                  std::to_string(m.polygons.size()) + " 0\n";
  for (const Vec3& p : m.positions) s += num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
  for (const auto& f : m.polygons) {
    s += std::to_string(f.size());
    for (int i : f) s += " " + std::to_string(i);
    s += "\n";
  }
  return s;
}

// Expected fan triangulation and face_source.
void expect_fan(const Surface& s, const PolyMesh& m) {
  std::vector<Face> faces;
  std::vector<int> source;
  for (std::size_t k = 0; k < m.polygons.size(); ++k)
    for (std::size_t i = 1; i + 1 < m.polygons[k].size(); ++i) {
      faces.push_back({m.polygons[k][0], m.polygons[k][i], m.polygons[k][i + 1]});
      source.push_back(static_cast<int>(k));
    }
  EXPECT_EQ(s.faces, faces);
  EXPECT_EQ(s.face_source, source);
  EXPECT_EQ(s.input_face_count, static_cast<int>(m.polygons.size()));
}

// Vertex i of the surface is vertex i of the file, bit for bit.
void expect_positions(const Surface& s, const PolyMesh& m) {
  ASSERT_EQ(s.positions.size(), m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    EXPECT_EQ(s.positions[i], m.positions[i])
        << "vertex " << i << ": " << num(s.positions[i].x()) << " " << num(s.positions[i].y())
        << " vs " << num(m.positions[i].x()) << " " << num(m.positions[i].y());
}

void expect_cube_report(const ReadReport& r) {
  EXPECT_EQ(r.polygons, 6);
  EXPECT_EQ(r.triangulated_polygons, 6);
  EXPECT_EQ(r.unreferenced_vertices, 1);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.nonmanifold_edges, 0);
  EXPECT_EQ(r.nonmanifold_vertices, 0);
  EXPECT_EQ(r.degenerate_faces, 0);
  EXPECT_EQ(r.duplicate_positions, 0);
}

Surface read(const std::string& name, const std::string& bytes, ReadReport* r = nullptr,
             const ReadOptions& o = {}) {
  return curv::read_surface_from_memory(name, bytes, o, r);
}

std::string error_of(const std::string& name, const std::string& bytes, const ReadOptions& o = {}) {
  try {
    read(name, bytes, nullptr, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Little helpers to write binary data.
struct Bytes {
  std::string s;
  bool big = false;
  template <class T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big != (std::endian::native == std::endian::big))
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    s.append(b, sizeof(T));
  }
};

}  // namespace

TEST(ReadOff, CubeRoundTripKeepsOrderUnreferencedVertexAndFaceSource) {
  const PolyMesh m = cube_with_unreferenced();
  ReadReport r;
  const Surface s = read("cube.off", write_off(m), &r);
  EXPECT_TRUE(s.is_mesh());
  EXPECT_EQ(s.source, "cube.off");
  EXPECT_EQ(r.format, "off");
  expect_positions(s, m);
  expect_fan(s, m);
  expect_cube_report(r);
  EXPECT_FALSE(r.normals_read);
  EXPECT_FALSE(s.has_normals());
}

TEST(ReadOff, CommentsBlankLinesExponentsVariantsAndCrlf) {
  const std::string text =
      "# leading comment\n\nOFF # keyword comment\n# between\n3 1 0\n\n"
      "1e-006 +2.5 -3E2 # a vertex\n# comment line\n.5 5. 0\n  \t 1 1 1\n3 0 1 2 # face\n\n";
  ReadReport r;
  const Surface s = read("c.off", text, &r);
  ASSERT_EQ(s.num_vertices(), 3);
  EXPECT_EQ(s.positions[0], Vec3(1e-6, 2.5, -300.0));
  EXPECT_EQ(s.positions[1], Vec3(0.5, 5.0, 0.0));
  EXPECT_EQ(s.faces, (std::vector<Face>{{0, 1, 2}}));
  // Same file with CRLF line endings and the counts on the header line.
  const Surface t = read("c.OFF", "OFF 3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n");
  EXPECT_EQ(t.num_faces(), 1);
  EXPECT_EQ(t.positions[1], Vec3(1, 0, 0));
  // NOFF: normals; COFF: colours skipped (3 or 4 components); face colours skipped.
  ReadReport rn;
  const Surface n = read(
      "n.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0.6 0.8\n3 0 1 2 255 0 0\n", &rn);
  EXPECT_TRUE(rn.normals_read);
  ASSERT_EQ(n.normals.size(), 3u);
  EXPECT_EQ(n.normals[2], Vec3(0, 0.6, 0.8));
  const Surface c =
      read("c.off", "COFF\n3 1 0\n0 0 0 255 0 0\n1 0 0 0 255 0 255\n0 1 0 1 1 1\n3 0 1 2\n");
  EXPECT_EQ(c.positions[1], Vec3(1, 0, 0));
  EXPECT_FALSE(c.has_normals());
  // Underflow reads as the subnormal (or zero), not an error.
  const Surface u = read("u.off", "OFF\n3 1 0\n1e-320 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(u.positions[0].x(), 1e-320);
}

TEST(ReadOff, CommittedFileWithCommentsLoads) {
  // OpenMesh 9.0 returns an empty mesh for this file (stack.md); we must read it in full.
  ReadReport r;
  const auto path = (curv::test::test_data_dir() / "valid" / "off_with_comments.off").string();
  const Surface s = curv::read_surface(path, {}, &r);
  EXPECT_EQ(s.source, path);
  EXPECT_EQ(s.num_vertices(), 5);
  EXPECT_EQ(s.input_face_count, 5);
  EXPECT_EQ(s.num_faces(), 6);  // 4 triangles + 1 quad
  EXPECT_EQ(r.triangulated_polygons, 1);
  EXPECT_EQ(s.positions[0], Vec3(1e-6, 0, 0));
  EXPECT_EQ(s.positions[4], Vec3(0.5, 0.5, 1.25));
  EXPECT_EQ(r.boundary_edges, 0);
}

TEST(ReadOff, PolygonIsFanTriangulated) {
  PolyMesh m;
  for (int i = 0; i < 5; ++i)
    m.positions.emplace_back(std::cos(0.4 * M_PI * i), std::sin(0.4 * M_PI * i), 0.0);
  m.polygons = {{0, 1, 2, 3, 4}};
  ReadReport r;
  const Surface s = read("p.off", write_off(m), &r);
  EXPECT_EQ(s.faces, (std::vector<Face>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  EXPECT_EQ(s.face_source, (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(r.triangulated_polygons, 1);
  EXPECT_EQ(r.boundary_edges, 5);
}

TEST(ReadOff, NonManifoldEdgeDegenerateFaceAndDuplicatesAreKeptAndCounted) {
  // Three triangles on edge (0,1): a non-manifold edge; vertex 4 is at vertex 0's position
  // (-0 == +0); face (0 1 1) repeats an index.
  const std::string text =
      "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n-0 0 -0\n3 0 1 2\n3 1 0 3\n3 0 1 4\n3 0 1 1\n";
  ReadReport r;
  const Surface s = read("nm.off", text, &r);
  EXPECT_EQ(s.num_vertices(), 5);  // nothing duplicated or merged
  EXPECT_EQ(s.faces, (std::vector<Face>{{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {0, 1, 1}}));
  EXPECT_EQ(r.nonmanifold_edges, 1);
  EXPECT_EQ(r.nonmanifold_vertices, 2);  // the ends of the non-manifold edge
  EXPECT_EQ(r.degenerate_faces, 1);
  EXPECT_EQ(r.duplicate_positions, 1);
  EXPECT_EQ(r.unreferenced_vertices, 0);
}

TEST(ReadObj, CornerFormsNegativeIndicesAndIgnoredStatements) {
  const PolyMesh m = cube_with_unreferenced();
  std::string text = "# cube\nmtllib cube.mtl\no cube\n";
  for (const Vec3& p : m.positions)
    text += "v " + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
  text += "vt 0 0\nvt 1 0\nvn 0 0 1\ng side\nusemtl red\ns off\n";
  const int nv = static_cast<int>(m.positions.size());
  for (std::size_t k = 0; k < m.polygons.size(); ++k) {
    text += "f";
    for (int i : m.polygons[k]) {
      const std::string v = k == 5 ? std::to_string(i - nv) : std::to_string(i + 1);  // negative
      switch (k % 4) {
        case 0: text += " " + v; break;
        case 1: text += " " + v + "/1"; break;
        case 2: text += " " + v + "//1"; break;
        default: text += " " + v + "/-2/-1"; break;
      }
    }
    text += "\n";
  }
  text += "l 1 2\np 3\n";
  ReadReport r;
  const Surface s = read("cube.obj", text, &r);
  EXPECT_EQ(r.format, "obj");
  expect_positions(s, m);
  expect_fan(s, m);
  expect_cube_report(r);
  EXPECT_FALSE(r.normals_read);  // some corners have no normal: not per-vertex normals
}

TEST(ReadObj, PerVertexNormalsAreReadPerCornerNormalsAreNot) {
  const std::string base = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0.6 0.8\nvn 1 0 0\n";
  ReadReport r;
  const Surface s = read("a.obj", base + "f 1//1 2//2 3//3\n", &r);
  EXPECT_TRUE(r.normals_read);
  ASSERT_EQ(s.normals.size(), 3u);
  EXPECT_EQ(s.normals[1], Vec3(0, 0.6, 0.8));
  // Normals not in vertex order, but one per vertex.
  const Surface t = read("b.obj", base + "f 1//3 2//1 3//2\n", &r);
  EXPECT_TRUE(r.normals_read);
  EXPECT_EQ(t.normals[0], Vec3(1, 0, 0));
  EXPECT_EQ(t.normals[2], Vec3(0, 0.6, 0.8));
  // Vertex 1 gets two different normals: per-corner normals, not read.
  read("c.obj",
       "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nvn 1 0 0\nf 1//1 2//1 3//1\nf 2//2 4//2 "
       "3//2\n",
       &r);
  EXPECT_FALSE(r.normals_read);
}

TEST(ReadPly, AsciiWithExtraVertexPropertiesRangeGridAndFaceProperties) {
  const PolyMesh m = cube_with_unreferenced();
  std::string text =
      "ply\nformat ascii 1.0\ncomment made by the test\nobj_info anything\n"
      "element vertex 9\nproperty float confidence\nproperty double x\nproperty double y\n"
      "property list uchar float extra\nproperty double z\nproperty uchar intensity\n"
      "element range_grid 3\nproperty list uchar int vertex_indices\n"
      "element face 6\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
      "property list int float texcoord\nend_header\n";
  for (const Vec3& p : m.positions)
    text += "0.5 " + num(p.x()) + " " + num(p.y()) + " 2 7 8 " + num(p.z()) + " 200\n";
  text += "0\n1 5\n2 1 2\n";
  for (const auto& f : m.polygons) {
    text += "3 " + std::to_string(f.size());
    for (int i : f) text += " " + std::to_string(i);
    text += " 2 0.5 0.25\n";
  }
  ReadReport r;
  const Surface s = read("cube.ply", text, &r);
  EXPECT_EQ(r.format, "ply-ascii");
  EXPECT_TRUE(s.is_mesh());
  expect_positions(s, m);
  expect_fan(s, m);
  expect_cube_report(r);
}

TEST(ReadPly, BinaryLittleAndBigEndianRoundTrip) {
  const PolyMesh m = float_cube();
  for (bool big : {false, true}) {
    Bytes b;
    b.big = big;
    b.s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
          " 1.0\nelement vertex 9\nproperty float x\nproperty float y\nproperty float z\n"
          "property float confidence\nproperty list uchar int extra\n"
          "element range_grid 2\nproperty list uchar int vertex_indices\n"
          "element face 6\nproperty list uchar int vertex_indices\nproperty ushort "
          "flags\nend_header\n";
    for (const Vec3& p : m.positions) {
      b.put(static_cast<float>(p.x()));
      b.put(static_cast<float>(p.y()));
      b.put(static_cast<float>(p.z()));
      b.put(0.75f);
      b.put<std::uint8_t>(2);
      b.put<std::int32_t>(11);
      b.put<std::int32_t>(12);
    }
    b.put<std::uint8_t>(0);
    b.put<std::uint8_t>(1);
    b.put<std::int32_t>(4);
    for (const auto& f : m.polygons) {
      b.put(static_cast<std::uint8_t>(f.size()));
      for (int i : f) b.put<std::int32_t>(i);
      b.put<std::uint16_t>(0xBEEF);
    }
    ReadReport r;
    const Surface s = read("cube.ply", b.s, &r);
    EXPECT_EQ(r.format, big ? "ply-binary-be" : "ply-binary-le");
    expect_positions(s, m);
    expect_fan(s, m);
    expect_cube_report(r);
  }
}

TEST(ReadPly, ScalarTypesNormalsAndListTypesBigEndian) {
  // x float, y double, z short; normals as doubles; face list ushort count, uint indices.
  Bytes b;
  b.big = true;
  b.s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty double y\n"
      "property short z\nproperty double nx\nproperty double ny\nproperty double nz\n"
      "element face 4\nproperty list ushort uint vertex_indices\nend_header\n";
  const double pts[4][3] = {{0.5, -0.1, 0}, {1.5, 0.2, 3}, {0.25, 1.7, -2}, {-1, 0.3, 7}};
  for (const auto& p : pts) {
    b.put(static_cast<float>(p[0]));
    b.put(p[1]);
    b.put(static_cast<std::int16_t>(p[2]));
    b.put(0.0);
    b.put(0.6);
    b.put(-0.8);
  }
  const int tris[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  for (const auto& t : tris) {
    b.put<std::uint16_t>(3);
    for (int i : t) b.put(static_cast<std::uint32_t>(i));
  }
  ReadReport r;
  const Surface s = read("tetra.ply", b.s, &r);
  ASSERT_EQ(s.num_vertices(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s.positions[i], Vec3(pts[i][0], pts[i][1], pts[i][2])) << i;
  EXPECT_TRUE(r.normals_read);
  ASSERT_EQ(s.normals.size(), 4u);
  EXPECT_EQ(s.normals[3], Vec3(0.0, 0.6, -0.8));
  EXPECT_EQ(s.faces, (std::vector<Face>{{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}}));
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.triangulated_polygons, 0);
}

namespace {

// Triangle strips (element tristrips, -1 ending a strip, as trimesh2 and rtsc write them), with
// a face element before or after them. The positions: a band of 2 x 5 vertices 0..9 (x = i / 2,
// y = i % 2) and the row y = 2 above it (10..14), in the plane z = 0, a quad 15..18 at z = 5 and
// a lone triangle 19..21 at z = 0.
struct StripCase {
  std::vector<Vec3> positions;
  std::vector<int> items;                  // the strips list
  std::vector<std::vector<int>> polygons;  // the face element
};

StripCase strip_case(bool glue) {
  StripCase c;
  for (int i = 0; i < 10; ++i) c.positions.emplace_back(0.5 * (i / 2), 0.25 * (i % 2), 0.0);
  for (int i = 0; i < 5; ++i) c.positions.emplace_back(0.5 * i, 0.5, 0.0);
  c.positions.emplace_back(0, 0, 5);
  c.positions.emplace_back(1, 0, 5);
  c.positions.emplace_back(1, 1, 5);
  c.positions.emplace_back(0, 1, 5);
  c.positions.emplace_back(10, 0, 0);
  c.positions.emplace_back(10, 0.25, 0);
  c.positions.emplace_back(10.5, 0, 0);
  // Strip A: 0..8 (9 vertices, 7 triangles: strip B is the 8th triangle, odd had the triangles
  // been counted across the -1); strip B on the upper band; strip C, one triangle, at an odd
  // position of the list (flipped had the parity run on across the -1).
  const std::vector<int> a = {0, 1, 2, 3, 4, 5, 6, 7, 8}, b = {1, 10, 3, 11, 5, 12, 7, 13};
  c.items = a;
  if (glue)
    c.items.insert(c.items.end(), {8, 8, 1});  // degenerate joins: B starts at an even position
  else
    c.items.push_back(-1);
  c.items.insert(c.items.end(), b.begin(), b.end());
  c.items.push_back(-1);
  if (c.items.size() % 2 == 0) c.items.push_back(-1);  // an empty strip: C at an odd position
  c.items.insert(c.items.end(), {19, 20, 21, -1});
  c.polygons = {{15, 16, 17, 18}};
  return c;
}

// The PLY of `c`: ascii, binary little or big endian; the face element first or last.
std::string strip_ply(const StripCase& c, const std::string& format, bool faces_first) {
  const bool ascii = format == "ascii";
  Bytes b;
  b.big = format == "binary_big_endian";
  const std::string face_header = "element face " + std::to_string(c.polygons.size()) +
                                  "\nproperty list uchar int vertex_indices\n";
  const std::string strip_header = "element tristrips 1\nproperty list int int vertex_indices\n";
  b.s = "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(c.positions.size()) +
        "\nproperty float x\nproperty float y\nproperty float z\n" +
        (faces_first ? face_header + strip_header : strip_header + face_header) + "end_header\n";
  auto put_faces = [&] {
    for (const auto& f : c.polygons) {
      if (ascii) {
        b.s += std::to_string(f.size());
        for (int i : f) b.s += " " + std::to_string(i);
        b.s += "\n";
      } else {
        b.put(static_cast<std::uint8_t>(f.size()));
        for (int i : f) b.put<std::int32_t>(i);
      }
    }
  };
  auto put_strips = [&] {
    if (ascii) {
      b.s += std::to_string(c.items.size());
      for (int i : c.items) b.s += " " + std::to_string(i);
      b.s += "\n";
    } else {
      b.put<std::int32_t>(static_cast<std::int32_t>(c.items.size()));
      for (int i : c.items) b.put<std::int32_t>(i);
    }
  };
  for (const Vec3& p : c.positions) {
    if (ascii) {
      b.s += num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
    } else {
      for (int k = 0; k < 3; ++k) b.put(static_cast<float>(p[k]));
    }
  }
  if (faces_first) put_faces();
  put_strips();
  if (!faces_first) put_faces();
  return b.s;
}

// The z of the normal of triangle f (orientation in the plane z = 0).
double normal_z(const Surface& s, const Face& f) {
  return (s.positions[f[1]] - s.positions[f[0]]).cross(s.positions[f[2]] - s.positions[f[0]]).z();
}

}  // namespace

TEST(ReadPly, TriangleStripsAsciiAndBinaryKeepOneWindingAndNumberTheirTriangles) {
  for (const bool glue : {false, true}) {
    const StripCase c = strip_case(glue);
    // What the strips hold, counted here from the list: windows of three indices within a strip,
    // those repeating an index being glue.
    int windows = 0, degenerate = 0;
    std::vector<std::array<int, 3>> sorted_windows;
    for (std::size_t j = 0; j + 2 < c.items.size(); ++j) {
      std::array<int, 3> w = {c.items[j], c.items[j + 1], c.items[j + 2]};
      if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
      ++windows;
      if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
        ++degenerate;
        continue;
      }
      std::sort(w.begin(), w.end());
      sorted_windows.push_back(w);
    }
    const int strip_triangles = windows - degenerate;
    ASSERT_EQ(strip_triangles, 14);  // the case as built: 7 + 6 + 1
    for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"})
      for (const bool faces_first : {true, false}) {
        SCOPED_TRACE(format + (faces_first ? ", faces first" : ", strips first") +
                     (glue ? ", glued" : ", -1 restarts"));
        ReadReport r;
        ReadOptions o;
        o.orient = false;  // the winding as read
        const Surface s = read("strips.ply", strip_ply(c, format, faces_first), &r, o);
        ASSERT_EQ(s.num_vertices(), static_cast<int>(c.positions.size()));
        ASSERT_EQ(s.num_faces(), strip_triangles + 2);
        EXPECT_EQ(r.polygons, strip_triangles + 1);
        EXPECT_EQ(s.input_face_count, strip_triangles + 1);
        EXPECT_EQ(r.strip_triangles, strip_triangles);
        EXPECT_EQ(r.strip_glue, degenerate);
        EXPECT_EQ(r.triangulated_polygons, 1);
        EXPECT_EQ(r.degenerate_faces, 0);  // glue is dropped, not kept
        EXPECT_EQ(r.inconsistent_edges, 0);
        // The quad's two fan triangles and its number among the input faces.
        const int quad_source = faces_first ? 0 : strip_triangles;
        const int first_strip = faces_first ? 2 : 0;
        const int quad_first = faces_first ? 0 : strip_triangles;
        EXPECT_EQ(s.faces[quad_first], (Face{15, 16, 17}));
        EXPECT_EQ(s.faces[quad_first + 1], (Face{15, 17, 18}));
        EXPECT_EQ(s.face_source[quad_first], quad_source);
        EXPECT_EQ(s.face_source[quad_first + 1], quad_source);
        // Strip triangles: the first as written, every one wound as the first (the flips), the
        // set of triangles that of the strip windows, one input face each in order.
        EXPECT_EQ(s.faces[first_strip], (Face{c.items[0], c.items[1], c.items[2]}));
        const double z0 = normal_z(s, s.faces[first_strip]);
        ASSERT_NE(z0, 0.0);
        std::vector<std::array<int, 3>> got;
        for (int t = 0; t < strip_triangles; ++t) {
          const Face& f = s.faces[first_strip + t];
          EXPECT_GT(normal_z(s, f) * z0, 0.0) << "strip triangle " << t << " flipped";
          EXPECT_EQ(s.face_source[first_strip + t], (faces_first ? 1 : 0) + t);
          std::array<int, 3> w = f;
          std::sort(w.begin(), w.end());
          got.push_back(w);
        }
        EXPECT_EQ(got, sorted_windows);
      }
  }
}

TEST(ReadPly, TriangleStripErrorsNameTheEntry) {
  const StripCase c = strip_case(false);
  // Binary: the element and entry are named (ascii: the line, in the malformed corpus).
  StripCase bad = c;
  bad.items[3] = static_cast<int>(c.positions.size());
  EXPECT_EQ(error_of("s.ply", strip_ply(bad, "binary_big_endian", true)),
            "s.ply: tristrips 0: vertex index 22 out of range (22 vertices)");
  bad = c;
  bad.items[3] = -7;
  EXPECT_EQ(error_of("s.ply", strip_ply(bad, "binary_little_endian", false)),
            "s.ply: tristrips 0: negative vertex index -7");
  bad = c;
  bad.items = {0, 1, 2, -1, 3, -1};
  EXPECT_EQ(error_of("s.ply", strip_ply(bad, "binary_little_endian", false)),
            "s.ply: tristrips 0: triangle strip 1 has 1 vertex (at least 3 needed)");
  // Only glue: the strips give no faces (the quad remains; without it, none).
  bad.items = {0, 0, 1, -1, 2, 2, 2};
  ReadReport r;
  EXPECT_EQ(read("s.ply", strip_ply(bad, "ascii", true), &r).num_faces(), 2);
  EXPECT_EQ(r.strip_glue, 2);
  EXPECT_EQ(r.strip_triangles, 0);
  bad.polygons.clear();
  EXPECT_EQ(error_of("s.ply", strip_ply(bad, "ascii", true)), "s.ply: no faces");
  // Empty strips (-1 alone) are no error.
  bad = c;
  bad.items.insert(bad.items.begin(), {-1, -1});
  EXPECT_EQ(read("s.ply", strip_ply(bad, "ascii", true)).num_faces(), 16);
  // A second tristrips element.
  std::string two = strip_ply(c, "ascii", true);
  two.replace(two.find("end_header"), 0,
              "element tristrips 0\nproperty list int int vertex_indices\n");
  EXPECT_NE(error_of("s.ply", two).find("second 'tristrips' element"), std::string::npos)
      << error_of("s.ply", two);
}

TEST(ReadPly, WithoutFacesIsAPointCloud) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\n";
  const std::string verts = "0 0 0\n1 0 0\n0 1 0\n";
  ReadReport r;
  const Surface a = read("a.ply", head + "end_header\n" + verts, &r);
  EXPECT_FALSE(a.is_mesh());
  EXPECT_EQ(a.num_vertices(), 3);
  EXPECT_EQ(r.polygons, 0);
  const std::string zero_faces =
      head + "element face 0\nproperty list uchar int vertex_indices\nend_header\n" + verts;
  const Surface b = read("b.ply", zero_faces);
  EXPECT_FALSE(b.is_mesh());
  ReadOptions mesh_only;
  mesh_only.require_mesh = true;
  EXPECT_EQ(error_of("b.ply", zero_faces, mesh_only),
            "b.ply: a point cloud (no faces), but a mesh is required");
}

TEST(ReadStl, AsciiAndBinaryWeldInOrderOfFirstAppearance) {
  const PolyMesh m = float_cube();
  // Triangle soup of the cube (the unreferenced vertex cannot exist in STL).
  std::vector<std::array<Vec3, 3>> soup;
  for (const auto& f : m.polygons)
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      soup.push_back({m.positions[f[0]], m.positions[f[i]], m.positions[f[i + 1]]});
  // Expected welding, computed independently: a map from position to first index.
  std::map<std::array<double, 3>, int> first;
  std::vector<Vec3> expect_pos;
  std::vector<Face> expect_faces;
  for (const auto& t : soup) {
    Face f;
    for (int k = 0; k < 3; ++k) {
      const std::array<double, 3> key{t[k].x(), t[k].y(), t[k].z()};
      auto it = first.find(key);
      if (it == first.end()) {
        it = first.emplace(key, static_cast<int>(expect_pos.size())).first;
        expect_pos.push_back(t[k]);
      }
      f[k] = it->second;
    }
    expect_faces.push_back(f);
  }
  ASSERT_EQ(expect_pos.size(), 8u);

  std::string ascii = "solid cube made by a test\n";
  for (const auto& t : soup) {
    ascii += "  facet normal 0 0 0\n    outer loop\n";
    for (const Vec3& p : t)
      ascii += "      vertex " + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
    ascii += "    endloop\n  endfacet\n";
  }
  ascii += "endsolid cube\n";
  // Binary, with a header that starts with "solid" as many exporters write.
  Bytes b;
  b.s = "solid binary header that looks like ascii";
  b.s.resize(80, ' ');
  b.put(static_cast<std::uint32_t>(soup.size()));
  for (const auto& t : soup) {
    for (int j = 0; j < 3; ++j) b.put(0.0f);
    for (const Vec3& p : t) {
      b.put(static_cast<float>(p.x()));
      b.put(static_cast<float>(p.y()));
      b.put(static_cast<float>(p.z()));
    }
    b.put<std::uint16_t>(0);
  }
  for (const auto& [bytes, format] :
       {std::pair{ascii, "stl-ascii"}, std::pair{b.s, "stl-binary"}}) {
    ReadReport r;
    const Surface s = read("cube.stl", bytes, &r);
    EXPECT_EQ(r.format, format);
    EXPECT_EQ(s.positions, expect_pos);
    EXPECT_EQ(s.faces, expect_faces);
    EXPECT_EQ(s.input_face_count, 12);
    EXPECT_EQ(r.polygons, 12);
    EXPECT_EQ(r.boundary_edges, 0);
    EXPECT_EQ(r.duplicate_positions, 0);
    EXPECT_EQ(r.unreferenced_vertices, 0);
  }
}

TEST(ReadStl, NegativeZeroWeldsWithZero) {
  const std::string text =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 "
      "0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex -0 -0 0\nvertex 0 -1 0\nvertex 1 0 "
      "0\nendloop\nendfacet\nendsolid t\n";
  const Surface s = read("z.stl", text);
  EXPECT_EQ(s.num_vertices(), 4);
  EXPECT_EQ(s.faces[1], (Face{0, 3, 1}));
}

TEST(ReadXyz, PointsWithAndWithoutNormals) {
  ReadReport r;
  const Surface s =
      read("k.xyz", "# kitten-like\n\n0 0 0 0 0 1\n1 0 0   0 1 0 # comment\n\t0 1 0 1 0 0\n", &r);
  EXPECT_FALSE(s.is_mesh());
  EXPECT_EQ(r.format, "xyz");
  EXPECT_TRUE(r.normals_read);
  ASSERT_EQ(s.num_vertices(), 3);
  EXPECT_EQ(s.normals[1], Vec3(0, 1, 0));
  EXPECT_EQ(s.positions[2], Vec3(0, 1, 0));
  const Surface t =
      read("m.XYZ", "0.185441598 -0.00620900095 -0.706432581\r\n1 2 3\r\n1 2 3\r\n", &r);
  EXPECT_FALSE(t.has_normals());
  EXPECT_EQ(t.positions[0], Vec3(0.185441598, -0.00620900095, -0.706432581));
  EXPECT_EQ(r.duplicate_positions, 1);
}

TEST(ReadOptionsTest, MemoryLimitAndKindRequirements) {
  const std::string cube = write_off(cube_with_unreferenced());
  ReadOptions tight;
  tight.memory_limit = 200;
  // 9 vertices x 24 bytes + 6 faces x 16 bytes = 312 bytes > 200.
  EXPECT_EQ(error_of("cube.off", cube, tight),
            "cube.off:2: declared 9 vertices and 6 faces would need about 312 bytes, more than the "
            "memory limit of 200 bytes");
  tight.memory_limit = 312;
  EXPECT_NO_THROW(read("cube.off", cube, nullptr, tight));
  ReadOptions cloud;
  cloud.require_point_cloud = true;
  EXPECT_EQ(error_of("cube.off", cube, cloud), "cube.off: a mesh, but a point cloud is required");
  EXPECT_NO_THROW(read("p.xyz", "1 2 3\n", nullptr, cloud));
  ReadOptions both;
  both.require_mesh = both.require_point_cloud = true;
  EXPECT_THROW(read("cube.off", cube, nullptr, both), curv::UsageError);
}

TEST(ReadFiles, MissingFileAndDirectory) {
  const std::string missing = (curv::test::temp_dir() / "nope.off").string();
  try {
    curv::read_surface(missing);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open (No such file or directory)");
  }
  const std::string dir = (curv::test::temp_dir() / "d.off").string();
  std::filesystem::create_directories(dir);
  EXPECT_THROW(curv::read_surface(dir), InputError);
}

TEST(ReadPerformance, MillionVertexAsciiOffLoadsQuickly) {
  // A 1000 x 1000 grid (1M vertices, 2M triangles) as ascii OFF, about 40 MB.
  constexpr int n = 1000;
  std::string text =
      "OFF\n" + std::to_string(n * n) + " " + std::to_string(2 * (n - 1) * (n - 1)) + " 0\n";
  text.reserve(48u << 20);
  char buf[96];
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", i * 0.001, j * 0.001,
                    0.01 * std::sin(i * 0.01 + j * 0.02));
      text += buf;
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int v = j * n + i;
      std::snprintf(buf, sizeof buf, "3 %d %d %d\n3 %d %d %d\n", v, v + 1, v + n + 1, v, v + n + 1,
                    v + n);
      text += buf;
    }
  const auto t0 = std::chrono::steady_clock::now();
  const Surface s = read("grid.off", text);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(s.num_vertices(), n * n);
  EXPECT_EQ(s.num_faces(), 2 * (n - 1) * (n - 1));
  std::printf("[ timing ] 1M-vertex ascii OFF (%.1f MB): %.3f s\n",
              static_cast<double>(text.size()) / 1e6, seconds);
  constexpr double kBudgetSeconds = 5.0;  // shared 2-core machine; measured well below
  EXPECT_LT(seconds, kBudgetSeconds);
}

TEST(ReadFiles, CommittedValidFilesLoadWithTheirKnownContent) {
  struct Expect {
    const char* name;
    const char* format;
    int vertices, polygons, triangles, unreferenced;
    bool normals;
  };
  // polygons < 0: a point cloud.
  const Expect table[] = {
      {"off_with_comments.off", "off", 5, 5, 6, 0, false},
      {"tetra.off", "off", 4, 4, 4, 0, false},
      {"cube_quads.obj", "obj", 8, 6, 12, 0, false},
      {"tetra_extra_props.ply", "ply-ascii", 5, 4, 4, 1, false},
      {"scan_range_grid.ply", "ply-ascii", 4, -1, 0, 0, false},
      {"tetra_binary_le.ply", "ply-binary-le", 4, 4, 4, 0, false},
      {"cube_quads_binary_be.ply", "ply-binary-be", 8, 6, 12, 0, false},
      {"cube_quads_binary_be_extra_props.ply", "ply-binary-be", 8, 6, 12, 0, false},
      {"cube_binary.stl", "stl-binary", 8, 12, 12, 0, false},
      {"kitten_normals.xyz", "xyz", 3, -1, 0, 0, true},
  };
  const auto dir = curv::test::test_data_dir() / "valid";
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    const std::string name = entry.path().filename().string();
    const Expect* e = nullptr;
    for (const auto& t : table)
      if (name == t.name) e = &t;
    ASSERT_NE(e, nullptr) << name << " has no expectation here";
    SCOPED_TRACE(name);
    ReadReport r;
    const Surface s = curv::read_surface(entry.path().string(), {}, &r);
    EXPECT_EQ(r.format, e->format);
    EXPECT_EQ(s.num_vertices(), e->vertices);
    EXPECT_EQ(s.is_mesh(), e->polygons >= 0);
    if (e->polygons >= 0) {
      EXPECT_EQ(s.input_face_count, e->polygons);
      EXPECT_EQ(s.num_faces(), e->triangles);
      EXPECT_EQ(r.boundary_edges, 0);
    }
    EXPECT_EQ(r.unreferenced_vertices, e->unreferenced);
    EXPECT_EQ(r.normals_read, e->normals);
  }
  EXPECT_EQ(files, std::size(table));
  // The big-endian cube: positions (0.5, 1.25, 2) x the unit cube's, range_grid skipped.
  const Surface be = curv::read_surface((dir / "cube_quads_binary_be.ply").string());
  const Surface obj = curv::read_surface((dir / "cube_quads.obj").string());
  EXPECT_EQ(be.positions, obj.positions);
  EXPECT_EQ(be.faces, obj.faces);
  EXPECT_EQ(be.positions[6], Vec3(0.5, 1.25, 2.0));
}

namespace {

// A large OFF (over the 4 MiB from which the body is parsed on several threads): an n x n grid
// of vertices with irrational-looking coordinates and two triangles per cell.
std::string big_grid_off(int n, const std::string& vertex_suffix = "",
                         const std::string& face_suffix = "") {
  std::string s =
      "OFF\n" + std::to_string(n * n) + " " + std::to_string(2 * (n - 1) * (n - 1)) + " 0\n";
  char buf[128];
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", i / 7.0, j / 3.0, std::sin(i * 0.1 + j));
      s += buf + vertex_suffix + "\n";
    }
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = a + 1, c = a + n, d = c + 1;
      s += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) +
           face_suffix + "\n";
      s += "3 " + std::to_string(a) + " " + std::to_string(d) + " " + std::to_string(c) + "\n";
    }
  return s;
}

void expect_same_surface(const Surface& a, const Surface& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(0,
            std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)));
  ASSERT_EQ(a.normals.size(), b.normals.size());
  if (!a.normals.empty()) {
    EXPECT_EQ(0, std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3)));
  }
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.face_source, b.face_source);
  EXPECT_EQ(a.input_face_count, b.input_face_count);
}

}  // namespace

TEST(ReadValid, LargeOffParsesTheSameOnOneAndSeveralThreads) {
  ReadOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const int n = 260;  // ~5 MB
  std::vector<std::string> inputs = {big_grid_off(n), big_grid_off(n, " 0.5 0.5 0.5", " 1 0 0")};
  inputs[1].replace(0, 3, "COFF");
  // Comments, blank lines, CR line ends and a quad (that one falls back to the serial parse).
  std::string odd = big_grid_off(n);
  odd.insert(odd.find('\n', odd.size() / 3) + 1,
             "# a comment\n\n   \t\r\n  1e-1 2 3 # mid-vertex\n");
  {
    const auto counts = odd.find('\n') + 1;  // one vertex more, declared
    const auto sp = odd.find(' ', counts);
    odd.replace(counts, sp - counts, std::to_string(n * n + 1));
  }
  inputs.push_back(odd);
  // Repeated positions (first lines' copies near the end of the vertices, one as -0): counted the
  // same by the parallel sort.
  std::string dup = big_grid_off(n);
  {
    const size_t v0 = dup.find('\n', dup.find('\n') + 1) + 1;  // first vertex line
    const std::string first_line = dup.substr(v0, dup.find('\n', v0) + 1 - v0);
    size_t at = v0;
    for (int i = 0; i < n * n - 5; ++i) at = dup.find('\n', at) + 1;
    for (int i = 0; i < 3; ++i) {
      const size_t e = dup.find('\n', at) + 1;
      dup.replace(at, e - at, i == 2 ? "-0 0 0\n" : first_line);
      at = dup.find('\n', at) + 1;
    }
  }
  inputs.push_back(dup);
  std::string quad = big_grid_off(n);
  quad.replace(quad.rfind("\n3 ", quad.size() - 2) + 1, 2, "4 0 ");
  inputs.push_back(quad);
  for (size_t k = 0; k < inputs.size(); ++k) {
    SCOPED_TRACE(k);
    ASSERT_GT(inputs[k].size(), size_t{4} << 20);
    ReadReport r1, r2;
    Surface a, b;
    // The error message, empty when the input reads.
    auto read_into = [&](Surface& s, ReadReport& r, const ReadOptions& o) {
      try {
        s = read("big.off", inputs[k], &r, o);
      } catch (const InputError& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    const std::string e1 = read_into(a, r1, one), e2 = read_into(b, r2, two);
    EXPECT_EQ(e1, e2);
    EXPECT_TRUE(e1.empty()) << e1;
    expect_same_surface(a, b);
    EXPECT_EQ(r1.duplicate_positions, r2.duplicate_positions);
    EXPECT_EQ(r1.polygons, r2.polygons);
    EXPECT_EQ(r1.triangulated_polygons, r2.triangulated_polygons);
  }
  ReadReport r;
  read("big.off", inputs[3], &r, two);
  EXPECT_EQ(r.duplicate_positions, 3);  // two copies of vertex 0 (0, 0, sin 0) and a -0 one
  EXPECT_EQ(read("big.off", inputs[4], nullptr, two).faces.size(),
            size_t{2} * (n - 1) * (n - 1) + 1);
}

TEST(ReadValid, LargeOffErrorsAreTheSerialParsersOnSeveralThreads) {
  ReadOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const int n = 260;
  const std::string base = big_grid_off(n);
  const size_t mid_vertex = base.find('\n', base.size() / 4) + 1;
  const size_t mid_face = base.find('\n', base.size() * 3 / 4) + 1;
  std::vector<std::string> bad;
  bad.push_back(
      std::string(base).insert(mid_vertex, "1 2\n"));  // short vertex, and one too many lines
  bad.push_back(std::string(base).replace(mid_vertex, 1, "x"));            // not a number
  bad.push_back(std::string(base).insert(mid_vertex, "nan "));             // too many numbers
  bad.push_back(std::string(base).replace(mid_face, 1, "2"));              // face with 2 vertices
  bad.push_back(std::string(base).insert(mid_face + 2, "99999999 "));      // index out of range
  bad.push_back(std::string(base).insert(mid_face + 2, "-"));              // negative index
  bad.push_back(std::string(base).insert(base.size() - 1, " 1 2 3 4 5"));  // 5 colour components
  bad.push_back(base + "3 0 1 2\n");                                       // data after the faces
  bad.push_back(base.substr(0, mid_face));                                 // truncated
  for (size_t k = 0; k < bad.size(); ++k) {
    SCOPED_TRACE(k);
    const std::string e1 = error_of("big.off", bad[k], one);
    EXPECT_NE(e1, "(no error)");
    EXPECT_EQ(e1, error_of("big.off", bad[k], two));
  }
}
