// Real meshes and clouds of ../shared/data: every file reads, and its counts match the table of
// ../shared/data/README.md (parsed at run time) plus the facts its text states (unreferenced
// vertices, holes, crack loops, a pinched vertex, normals). Also the load time of the big files.
#include "curv/core/topology.h"
#include "curv/io/read.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Row {
  long long vertices = -1;
  std::optional<long long> faces;  // absent for point clouds ("—")
  bool quads = false;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// First integer of a cell, commas as thousands separators ("2,010 (exact weld)" -> 2010).
std::optional<long long> leading_number(const std::string& cell) {
  std::string digits;
  for (char c : cell) {
    if (c >= '0' && c <= '9')
      digits += c;
    else if (c == ',' && !digits.empty())
      continue;
    else
      break;
  }
  if (digits.empty()) return std::nullopt;
  return std::stoll(digits);
}

// The README's table rows: "| meshes/x.ply | what | source | licence | V | F |".
std::map<std::string, Row> readme_table(const fs::path& readme) {
  std::map<std::string, Row> rows;
  std::ifstream in(readme);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| meshes/", 0) != 0 && line.rfind("| clouds/", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t pos = 1;
    while (pos < line.size()) {
      const std::size_t bar = line.find('|', pos);
      if (bar == std::string::npos) break;
      cells.push_back(trim(line.substr(pos, bar - pos)));
      pos = bar + 1;
    }
    if (cells.size() < 3) continue;
    Row r;
    const auto v = leading_number(cells[cells.size() - 2]);
    if (v) r.vertices = *v;
    const std::string& f = cells.back();
    r.faces = leading_number(f);
    r.quads = f.find("quads") != std::string::npos;
    rows[cells[0]] = r;
  }
  return rows;
}

// Connected components of the graph of boundary edges: the number of holes (boundary loops)
// when boundary vertices are manifold.
int boundary_loops(const curv::Surface& s) {
  const curv::MeshTopology topo(s);
  std::vector<int> parent(s.num_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<char> on_boundary(s.num_vertices(), 0);
  for (const auto& e : topo.edges()) {
    if (e.face_count != 1) continue;
    on_boundary[e.v0] = on_boundary[e.v1] = 1;
    parent[find(e.v0)] = find(e.v1);
  }
  int loops = 0;
  for (int v = 0; v < s.num_vertices(); ++v)
    if (on_boundary[v] && find(v) == v) ++loops;
  return loops;
}

}  // namespace

TEST(ReadSharedData, EveryFileMatchesTheReadmeTable) {
  CURV_REQUIRE_SHARED_DATA();
  const fs::path root = curv::test::shared_data_dir();
  const auto table = readme_table(root / "README.md");
  ASSERT_GE(table.size(), 16u) << "README table not found";
  int files = 0;
  for (const char* folder : {"meshes", "clouds"}) {
    for (const auto& entry : fs::directory_iterator(root / folder)) {
      const std::string rel = std::string(folder) + "/" + entry.path().filename().string();
      SCOPED_TRACE(rel);
      ++files;
      const auto it = table.find(rel);
      ASSERT_NE(it, table.end()) << "no README row";
      const Row& row = it->second;
      curv::ReadReport r;
      const curv::Surface s = curv::read_surface(entry.path().string(), {}, &r);
      EXPECT_EQ(s.source, entry.path().string());
      EXPECT_EQ(s.num_vertices(), row.vertices);
      if (!row.faces) {
        EXPECT_FALSE(s.is_mesh());
        EXPECT_TRUE(s.faces.empty());
        continue;
      }
      ASSERT_TRUE(s.is_mesh());
      EXPECT_EQ(s.input_face_count, *row.faces);
      EXPECT_EQ(r.polygons, *row.faces);
      if (row.quads) {
        EXPECT_EQ(r.triangulated_polygons, *row.faces);
        EXPECT_EQ(s.num_faces(), 2 * *row.faces);
      }
      ASSERT_EQ(s.face_source.size(), s.faces.size());
      for (std::size_t t = 1; t < s.face_source.size(); ++t)
        ASSERT_LE(s.face_source[t - 1], s.face_source[t]);
      EXPECT_EQ(s.face_source.back(), s.input_face_count - 1);
    }
  }
  EXPECT_EQ(files, 16);
}

TEST(ReadSharedData, FactsStatedInTheReadme) {
  CURV_REQUIRE_SHARED_DATA();
  const fs::path root = curv::test::shared_data_dir();
  curv::ReadReport r;
  auto read = [&](const char* rel) { return curv::read_surface((root / rel).string(), {}, &r); };

  // "ascii PLY with extra vertex properties (confidence, intensity), 5 holes, 1,113 unreferenced"
  curv::Surface s = read("meshes/stanford_bunny_bun_zipper.ply");
  EXPECT_EQ(r.format, "ply-ascii");
  EXPECT_EQ(r.unreferenced_vertices, 1113);
  EXPECT_EQ(boundary_loops(s), 5);
  EXPECT_EQ(s.num_faces(), 69451);

  // "binary STL ...: near-duplicate vertices leave 16 crack loops when welded exactly"
  s = read("meshes/trimesh_featuretype.stl");
  EXPECT_EQ(r.format, "stl-binary");
  EXPECT_EQ(s.num_vertices(), 2010);
  EXPECT_EQ(s.num_faces(), 3476);
  EXPECT_EQ(boundary_loops(s), 16);
  EXPECT_EQ(r.duplicate_positions, 0);  // exact weld leaves none

  // "the cow ...; one pinched non-manifold vertex"
  s = read("meshes/cow_sugcon.obj");
  EXPECT_EQ(r.nonmanifold_vertices, 1);
  EXPECT_EQ(r.nonmanifold_edges, 0);

  // Closed meshes: no boundary.
  for (const char* rel :
       {"meshes/nefertiti_lowres.obj", "meshes/fandisk.off", "meshes/max_planck_decimated.obj",
        "meshes/rocker_arm.off", "meshes/fandisk_noisy0.1.off"}) {
    read(rel);
    EXPECT_EQ(r.boundary_edges, 0) << rel;
    EXPECT_EQ(r.unreferenced_vertices, 0) << rel;
  }
  // fandisk: "numbers written like 1e-006"
  s = read("meshes/fandisk.off");
  EXPECT_EQ(s.positions[0], curv::Vec3(1e-6, 15.3644, -1.47466));

  // "one real range scan, ascii PLY with an extra range_grid element a reader must skip"
  s = read("clouds/stanford_bunny_scan_bun000.ply");
  EXPECT_EQ(r.format, "ply-ascii");
  EXPECT_FALSE(s.is_mesh());
  EXPECT_EQ(s.num_vertices(), 40256);
  EXPECT_FALSE(r.normals_read);

  // "point cloud with unit normals (x y z nx ny nz)"
  s = read("clouds/cgal_kitten_normals.xyz");
  EXPECT_TRUE(r.normals_read);
  ASSERT_EQ(s.normals.size(), 5210u);
  constexpr double kUnitTolerance = 1e-5;  // normals are printed with 6 significant digits
  for (const auto& n : s.normals) ASSERT_NEAR(n.norm(), 1.0, kUnitTolerance);

  // "binary PLY with a scan_id per point, no normals"
  s = read("clouds/stanford_bunny_10scans_registered.ply");
  EXPECT_EQ(r.format, "ply-binary-le");
  EXPECT_FALSE(r.normals_read);
}

// The largest meshes read the same with and without the report. Their load times are printed for
// the reader, not tested (speed is measured by bench/curv_bench, which reports load_s per input).
TEST(ReadSharedData, LargestMeshesReadTheSameWithTheReport) {
  CURV_REQUIRE_SHARED_DATA();
  const fs::path root = curv::test::shared_data_dir();
  for (const char* rel :
       {"meshes/armadillo_cc2_synthetic.ply", "meshes/stanford_dragon_vrip.ply"}) {
    const std::string path = (root / rel).string();
    auto t0 = std::chrono::steady_clock::now();
    const curv::Surface s = curv::read_surface(path);
    const double plain =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    curv::ReadReport r;
    t0 = std::chrono::steady_clock::now();
    const curv::Surface t = curv::read_surface(path, {}, &r);
    const double with_report =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ timing ] %s: %d vertices, %d triangles: %.3f s read, %.3f s with the report\n",
                rel, s.num_vertices(), s.num_faces(), plain, with_report);
    EXPECT_EQ(s.positions, t.positions);
    EXPECT_EQ(s.faces, t.faces);
    EXPECT_GT(s.num_faces(), 800000) << rel;
  }
}
