// Inconsistent winding: adjacent faces that traverse their shared edge the same way. The reader
// counts them and orients each edge-connected component consistently (a closed one outward), so
// the estimates are those of the consistently wound mesh; ReadOptions::orient = false keeps the
// faces as read. Before, a fandisk with every other face reversed gave exit 0, status ok
// everywhere and k1 off by more than 25% at half its vertices. Point clouds: given normals that
// point against their neighbours' are found and reversed (before, they were used as given).
#include "support/test_support.h"

#include "curv/estimators/estimate.h"
#include "curv/io/read.h"
#include "curv/io/write.h"
#include "curv/surfaces/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

//! `mesh` as OFF text with the faces `reverse` selects written as (c0, c2, c1).
template <class Reverse>
std::string off_text(const Surface& mesh, Reverse reverse) {
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << mesh.num_vertices() << " " << mesh.num_faces() << " 0\n";
  for (const Vec3& p : mesh.positions) s << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Face& t = mesh.faces[f];
    if (reverse(f))
      s << "3 " << t[0] << " " << t[2] << " " << t[1] << "\n";
    else
      s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  return s.str();
}

TEST(Orientation, HalfTheFandiskReversedReadsAsTheFandisk) {
  const Surface fandisk = read_surface(CURV_SOURCE_DIR "/examples/fandisk.off");
  const std::string mixed = off_text(fandisk, [](int f) { return f % 2 == 1; });
  ReadReport report;
  const Surface fixed = read_surface_from_memory("mixed.off", mixed, {}, &report);
  EXPECT_GT(report.inconsistent_edges, fandisk.num_faces() / 2);
  EXPECT_EQ(report.nonorientable_components, 0);
  // Every reversed face is turned back, and nothing else: the faces are the fandisk's again.
  EXPECT_EQ(report.flipped_faces, fandisk.num_faces() / 2);
  EXPECT_EQ(fixed.faces, fandisk.faces);

  // Kept as read, it is counted only, and the curvature is wrong: the failure this prevents.
  ReadOptions keep;
  keep.orient = false;
  ReadReport kept_report;
  const Surface kept = read_surface_from_memory("mixed.off", mixed, keep, &kept_report);
  EXPECT_EQ(kept_report.inconsistent_edges, report.inconsistent_edges);
  EXPECT_EQ(kept_report.flipped_faces, 0);
  EstimateOptions o;
  o.method = Method::rusinkiewicz;
  const CurvatureField good = estimate_curvature(fandisk, o), bad = estimate_curvature(kept, o),
                       again = estimate_curvature(fixed, o);
  int off = 0;
  for (int v = 0; v < good.size(); ++v) {
    EXPECT_EQ(again.vertices[v].k1, good.vertices[v].k1) << v;
    const double k = good.vertices[v].k1;
    if (std::abs(bad.vertices[v].k1 - k) > 0.25 * std::abs(k) + 1e-3) ++off;
  }
  EXPECT_GT(off, good.size() / 4) << "the reversed faces no longer spoil the estimate: the "
                                     "test lost its point";
}

TEST(Orientation, AClosedSurfaceIsOrientedOutward) {
  GenerateOptions g;
  g.surface = AnalyticSurface::sphere;
  g.vertices = 2000;
  const Surface sphere = generate_surface(g).mesh;
  // Every face but the first reversed: consistent with each other, inconsistent with face 0;
  // the majority faces inward, yet a closed surface is oriented by its volume.
  const std::string text = off_text(sphere, [](int f) { return f != 0; });
  ReadReport report;
  const Surface fixed = read_surface_from_memory("inward.off", text, {}, &report);
  EXPECT_EQ(report.inconsistent_edges, 3);
  EXPECT_EQ(fixed.faces, sphere.faces);
  EXPECT_EQ(report.flipped_faces, sphere.num_faces() - 1);
}

TEST(Orientation, AConsistentMeshIsLeftAsItIs) {
  GenerateOptions g;
  g.surface = AnalyticSurface::helicoid;  // open
  g.vertices = 2000;
  const Surface helicoid = generate_surface(g).mesh;
  // All reversed: consistent (no edge disagrees), so nothing is changed, even facing the other
  // way.
  ReadReport report;
  const Surface read = read_surface_from_memory(
      "reversed.off", off_text(helicoid, [](int) { return true; }), {}, &report);
  EXPECT_EQ(report.inconsistent_edges, 0);
  EXPECT_EQ(report.flipped_faces, 0);
  for (int f = 0; f < helicoid.num_faces(); ++f)
    EXPECT_EQ(read.faces[f],
              (Face{helicoid.faces[f][0], helicoid.faces[f][2], helicoid.faces[f][1]}));
}

TEST(Orientation, TheCommandSaysWhatItReoriented) {
  const Surface fandisk = read_surface(CURV_SOURCE_DIR "/examples/fandisk.off");
  const fs::path dir = temp_dir();
  {
    std::FILE* f = std::fopen((dir / "mixed.off").c_str(), "w");
    ASSERT_NE(f, nullptr);
    const std::string text = off_text(fandisk, [](int t) { return t % 3 == 0; });
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  const auto r = run_curv("estimate " + shell_quoted(dir / "mixed.off") +
                          " -m rusinkiewicz --csv " + shell_quoted(dir / "fixed.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("faces reoriented"), std::string::npos) << r.err;
  const auto clean =
      run_curv("estimate -q " CURV_SOURCE_DIR "/examples/fandisk.off -m rusinkiewicz --csv " +
               shell_quoted(dir / "clean.csv"));
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  EXPECT_EQ(read_file(dir / "fixed.csv"), read_file(dir / "clean.csv"));
  const auto kept =
      run_curv("estimate " + shell_quoted(dir / "mixed.off") +
               " -m rusinkiewicz --keep-orientation --csv " + shell_quoted(dir / "kept.csv"));
  EXPECT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_NE(kept.err.find("kept as read"), std::string::npos) << kept.err;
  EXPECT_NE(read_file(dir / "kept.csv"), read_file(dir / "clean.csv"));
}

// `cloud` as XYZ text with normals, those `reverse` selects written reversed.
template <class Reverse>
std::string xyz_text(const std::vector<Vec3>& pos, const std::vector<Vec3>& normals,
                     Reverse reverse) {
  std::ostringstream s;
  s.precision(17);
  for (size_t i = 0; i < pos.size(); ++i) {
    const Vec3 n = reverse(static_cast<int>(i)) ? Vec3(-normals[i]) : normals[i];
    s << pos[i].x() << " " << pos[i].y() << " " << pos[i].z() << " " << n.x() << " " << n.y() << " "
      << n.z() << "\n";
  }
  return s.str();
}

GeneratedSurface torus_points(double noise) {
  GenerateOptions g;
  g.surface = AnalyticSurface::torus;
  g.tessellation = Tessellation::irregular;
  g.vertices = 6000;
  g.noise = noise;
  return generate_surface(g);
}

std::vector<Vec3> truth_normals(const GeneratedSurface& s) {
  std::vector<Vec3> n;
  for (const auto& t : s.truth) n.push_back(t.normal);
  return n;
}

// One point in eleven (about 9%) reversed, scattered: every one is found and put back, on a
// clean and on a noisy cloud; kept (and counted) with orient = false.
TEST(CloudOrientation, ScatteredReversedNormalsArePutBack) {
  for (double noise : {0.0, 0.05}) {
    const GeneratedSurface torus = torus_points(noise);
    const std::vector<Vec3> normals = truth_normals(torus);
    const auto reversed = [](int i) { return (i * 7919) % 11 == 3; };
    int expected = 0;
    for (int i = 0; i < torus.mesh.num_vertices(); ++i) expected += reversed(i);
    const std::string text = xyz_text(torus.mesh.positions, normals, reversed);
    ReadReport report;
    const Surface fixed = read_surface_from_memory("torus.xyz", text, {}, &report);
    EXPECT_EQ(report.inconsistent_normals, expected) << noise;
    EXPECT_EQ(report.flipped_normals, expected) << noise;
    int wrong = 0;
    for (int i = 0; i < fixed.num_vertices(); ++i) wrong += fixed.normals[i].dot(normals[i]) < 0.0;
    EXPECT_EQ(wrong, 0) << noise;

    ReadOptions keep;
    keep.orient = false;
    const Surface kept = read_surface_from_memory("torus.xyz", text, keep, &report);
    EXPECT_EQ(report.inconsistent_normals, expected);
    EXPECT_EQ(report.flipped_normals, 0);
    wrong = 0;
    for (int i = 0; i < kept.num_vertices(); ++i) wrong += kept.normals[i].dot(normals[i]) < 0.0;
    EXPECT_EQ(wrong, expected);
  }
}

// Consistent normals are left alone: a torus, and a thin sheet whose two sides lie closer than
// the points' spacing, with opposite normals (a neighbour across the sheet lies along the normal
// and is not trusted), and a point of either side flipped is still put back.
TEST(CloudOrientation, ConsistentNormalsAndThinSheetsAreLeftAlone) {
  const GeneratedSurface torus = torus_points(0.0);
  ReadReport report;
  read_surface_from_memory(
      "torus.xyz", xyz_text(torus.mesh.positions, truth_normals(torus), [](int) { return false; }),
      {}, &report);
  EXPECT_EQ(report.inconsistent_normals, 0);

  std::vector<Vec3> pos, normals;
  constexpr int kSide = 40;
  constexpr double kGap = 0.3;  // the sheet's thickness, in grid spacings
  for (int side = 0; side < 2; ++side)
    for (int y = 0; y < kSide; ++y)
      for (int x = 0; x < kSide; ++x) {
        pos.emplace_back(x, y, side * kGap);
        normals.emplace_back(0.0, 0.0, side ? 1.0 : -1.0);
      }
  const Surface sheet = read_surface_from_memory(
      "sheet.xyz", xyz_text(pos, normals, [](int) { return false; }), {}, &report);
  EXPECT_EQ(report.inconsistent_normals, 0);
  for (size_t i = 0; i < pos.size(); ++i) EXPECT_EQ(sheet.normals[i], normals[i]) << i;
  const int bottom = 20 * kSide + 20, top = kSide * kSide + 10 * kSide + 10;
  const Surface fixed = read_surface_from_memory(
      "sheet.xyz", xyz_text(pos, normals, [&](int i) { return i == bottom || i == top; }), {},
      &report);
  EXPECT_EQ(report.flipped_normals, 2);
  EXPECT_EQ(fixed.normals[bottom], normals[bottom]);
  EXPECT_EQ(fixed.normals[top], normals[top]);
}

// The CGAL kitten's normals (the data README: "about 91% outward", i.e. against the direction
// away from the centroid) are consistent with their neighbours': the 9% are concave regions, not
// reversed normals, and nothing is changed.
TEST(CloudOrientation, TheKittenIsConsistentAsGiven) {
  CURV_REQUIRE_SHARED_DATA();
  const fs::path kitten = shared_data_dir() / "clouds" / "cgal_kitten_normals.xyz";
  ReadReport report;
  const Surface s = read_surface(kitten.string(), {}, &report);
  EXPECT_EQ(s.num_vertices(), 5210);
  EXPECT_EQ(report.inconsistent_normals, 0);
}

TEST(CloudOrientation, TheCommandSaysWhatItReversed) {
  const GeneratedSurface torus = torus_points(0.0);
  const fs::path dir = temp_dir();
  {
    std::FILE* f = std::fopen((dir / "mixed.xyz").c_str(), "w");
    ASSERT_NE(f, nullptr);
    const std::string text =
        xyz_text(torus.mesh.positions, truth_normals(torus), [](int i) { return i % 13 == 0; });
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  const auto r = run_curv("estimate " + shell_quoted(dir / "mixed.xyz") +
                          " -m cubic --normals input --csv " + shell_quoted(dir / "k.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("given normals point against their neighbours': reversed"),
            std::string::npos)
      << r.err;
  const auto kept = run_curv("estimate " + shell_quoted(dir / "mixed.xyz") +
                             " -m cubic --normals input --keep-orientation --csv " +
                             shell_quoted(dir / "kept.csv"));
  EXPECT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_NE(kept.err.find("kept as read"), std::string::npos) << kept.err;
  EXPECT_NE(read_file(dir / "k.csv"), read_file(dir / "kept.csv"));
}

}  // namespace
}  // namespace curv::test
