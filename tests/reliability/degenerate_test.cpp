// Degenerate geometry everywhere: zero-area and sliver triangles, faces repeating a vertex,
// duplicate and coincident vertices, isolated vertices, vertices with fewer than 3 neighbours,
// flat regions, boundaries, non-manifold vertices and edges, tiny components; point clouds with
// duplicates, collinear and coplanar points. Every estimator (library and command), the segmenter
// and the renderer (command) must give each vertex a status or fail with a clear one-line error,
// and never write a non-finite number.
#include "reliability/output_check.h"
#include "support/test_support.h"

#include "curv/core/curvature.h"
#include "curv/core/error.h"
#include "curv/estimators/estimate.h"
#include "curv/io/write.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kMeshMethods = {"robust",       "robust-edge",       "rusinkiewicz",
                                               "normal-cycle", "normal-cycle-ball", "cubic"};
const std::vector<std::string> kCloudMethods = {"robust", "cubic"};

struct Case {
  std::string name;
  Surface surface;
  std::vector<int>
      unreferenced;  // vertices no face uses: status `unreferenced` from every mesh method
};

int add_vertex(Surface& s, double x, double y, double z) {
  s.positions.emplace_back(x, y, z);
  return s.num_vertices() - 1;
}
void add_face(Surface& s, int a, int b, int c) { s.faces.push_back({a, b, c}); }

// A gently curved 7 x 7 grid (boundary, 2-neighbour corners) with every defect attached.
Case kitchen_sink() {
  Case c{"kitchen_sink", {}, {}};
  Surface& s = c.surface;
  const int n = 7;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) add_vertex(s, i, j, 0.05 * std::sin(i) * std::cos(j));
  auto at = [n](int i, int j) { return j * n + i; };
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      add_face(s, at(i, j), at(i + 1, j), at(i + 1, j + 1));
      add_face(s, at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  // A flat patch inside the grid: the lower-left 3 x 3 vertices at z = 0.
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) s.positions[at(i, j)].z() = 0;
  // Isolated vertex.
  c.unreferenced.push_back(add_vertex(s, 3, 3, 4));
  // Zero-area triangle (collinear corners) hanging off the grid's edge.
  {
    const int a = add_vertex(s, 7, 0, 0), b = add_vertex(s, 8, 0, 0);
    add_face(s, at(6, 0), a, b);
  }
  // A face repeating a vertex index.
  add_face(s, at(2, 2), at(2, 2), at(3, 2));
  // Sliver: a needle of height 1e-9 on the grid's top edge.
  {
    const int a = add_vertex(s, 3.5, 6 + 1e-9, 0);
    add_face(s, at(3, 6), a, at(4, 6));
  }
  // Coincident vertex: a copy of (5, 5)'s position, used by its own triangle.
  {
    const Vec3 p = s.positions[at(5, 5)];
    const int d = add_vertex(s, p.x(), p.y(), p.z());
    const int e = add_vertex(s, p.x() + 0.5, p.y() + 0.2, p.z() + 0.7);
    add_face(s, d, at(6, 5), e);
  }
  // Non-manifold vertex (a bowtie at the corner (6, 6)) and a non-manifold edge (a third face on
  // the interior edge (1, 1)-(2, 2)).
  {
    const int a = add_vertex(s, 7, 7, 0.3), b = add_vertex(s, 6.5, 7.5, -0.2);
    add_face(s, at(6, 6), a, b);
    const int t = add_vertex(s, 1.5, 1.5, 1.0);
    add_face(s, at(1, 1), at(2, 2), t);
  }
  // Tiny component: a tetrahedron of edge 1e-7 far away (every vertex has 3 neighbours), and a
  // lone triangle (2 neighbours each).
  {
    const double h = 1e-7;
    const int a = add_vertex(s, 50, 50, 50), b = add_vertex(s, 50 + h, 50, 50),
              d = add_vertex(s, 50, 50 + h, 50), e = add_vertex(s, 50, 50, 50 + h);
    add_face(s, a, d, b);
    add_face(s, a, b, e);
    add_face(s, a, e, d);
    add_face(s, b, d, e);
    const int u = add_vertex(s, -20, 0, 0), v = add_vertex(s, -19, 0, 0),
              w = add_vertex(s, -20, 1, 0);
    add_face(s, u, v, w);
  }
  set_identity_face_source(s);
  return c;
}

// Flat everywhere: a planar grid.
Case flat_grid() {
  Case c{"flat_grid", {}, {}};
  const int n = 6;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) add_vertex(c.surface, i, j, 0);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      add_face(c.surface, j * n + i, j * n + i + 1, (j + 1) * n + i + 1);
      add_face(c.surface, j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i);
    }
  set_identity_face_source(c.surface);
  return c;
}

// Only zero-area faces: every vertex on one line.
Case collinear_strip() {
  Case c{"collinear_strip", {}, {}};
  for (int i = 0; i < 8; ++i) add_vertex(c.surface, i, 2 * i, 0);
  for (int i = 0; i + 2 < 8; ++i) add_face(c.surface, i, i + 1, i + 2);
  set_identity_face_source(c.surface);
  return c;
}

// Every vertex at the same point.
Case coincident_fan() {
  Case c{"coincident_fan", {}, {}};
  for (int i = 0; i < 6; ++i) add_vertex(c.surface, 1, 1, 1);
  for (int i = 1; i + 1 < 6; ++i) add_face(c.surface, 0, i, i + 1);
  set_identity_face_source(c.surface);
  return c;
}

// One triangle.
Case single_triangle() {
  Case c{"single_triangle", {}, {}};
  add_vertex(c.surface, 0, 0, 0);
  add_vertex(c.surface, 1, 0, 0);
  add_vertex(c.surface, 0, 1, 0);
  add_face(c.surface, 0, 1, 2);
  set_identity_face_source(c.surface);
  return c;
}

std::vector<Case> mesh_cases() {
  return {kitchen_sink(), flat_grid(), collinear_strip(), coincident_fan(), single_triangle()};
}

Surface cloud_of(std::vector<Vec3> p) {
  Surface s;
  s.kind = SurfaceKind::point_cloud;
  s.positions = std::move(p);
  return s;
}

// Point clouds: a curved patch with duplicated points and an outlier, collinear points, coplanar
// points, all points equal, three points.
std::vector<Case> cloud_cases() {
  std::vector<Vec3> patch;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) patch.emplace_back(0.1 * i, 0.1 * j, 0.2 * (0.1 * i) * (0.1 * i));
  for (int k = 0; k < 30; ++k) patch.push_back(patch[5 * k]);  // exact duplicates
  patch.emplace_back(40, 40, 40);                              // far outlier
  std::vector<Vec3> line, plane, same(25, Vec3(2, 2, 2)), three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (int i = 0; i < 40; ++i) line.emplace_back(i, 0.5 * i, 0);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) plane.emplace_back(i, j, 0);
  return {{"cloud_duplicates_outlier", cloud_of(patch), {}},
          {"cloud_collinear", cloud_of(line), {}},
          {"cloud_coplanar", cloud_of(plane), {}},
          {"cloud_all_equal", cloud_of(same), {}},
          {"cloud_three_points", cloud_of(three), {}}};
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Every vertex: a known status, finite numbers, zeros where there is no estimate.
void expect_statuses_and_finite(const CurvatureField& f, const Case& c, const std::string& method) {
  ASSERT_EQ(f.size(), c.surface.num_vertices()) << c.name << " " << method;
  for (int i = 0; i < f.size(); ++i) {
    const VertexCurvature& v = f.vertices[i];
    const int st = static_cast<int>(v.status);
    ASSERT_TRUE(st >= 0 && st < kVertexStatusCount) << c.name << " " << method << " vertex " << i;
    EXPECT_TRUE(std::isfinite(v.k1) && std::isfinite(v.k2) && finite(v.d1) && finite(v.d2) &&
                finite(v.normal))
        << c.name << " " << method << " vertex " << i << " (" << status_name(v.status) << ")";
    for (double d : v.dcurv)
      EXPECT_TRUE(std::isfinite(d)) << c.name << " " << method << " vertex " << i;
    if (!status_has_estimate(v.status)) {
      EXPECT_EQ(v.k1, 0.0) << c.name << " " << method << " vertex " << i;
      EXPECT_EQ(v.k2, 0.0) << c.name << " " << method << " vertex " << i;
    } else {
      EXPECT_GE(v.k1, v.k2) << c.name << " " << method << " vertex " << i;
    }
  }
  for (int u : c.unreferenced)
    EXPECT_EQ(f.vertices[u].status, VertexStatus::unreferenced)
        << c.name << " " << method << " vertex " << u;
}

TEST(DegenerateLibrary, EveryMeshMethodGivesEachVertexAStatus) {
  for (const Case& c : mesh_cases()) {
    for (const std::string& m : kMeshMethods) {
      EstimateOptions o;
      o.method = parse_method(m);
      RunOptions run;
      run.derivatives = method_info(o.method).derivatives;
      try {
        expect_statuses_and_finite(estimate_curvature(c.surface, o, run), c, m);
      } catch (const InputError& e) {
        // A clear refusal is allowed: one line.
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << c.name << " " << m;
      }
    }
  }
}

TEST(DegenerateLibrary, EveryCloudMethodGivesEachPointAStatus) {
  for (const Case& c : cloud_cases()) {
    for (const std::string& m : kCloudMethods) {
      EstimateOptions o;
      o.method = parse_method(m);
      RunOptions run;
      run.derivatives = true;
      try {
        expect_statuses_and_finite(estimate_curvature(c.surface, o, run), c, m);
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << c.name << " " << m;
      }
    }
  }
}

// The kitchen sink's known answers: the isolated vertex is unreferenced everywhere, the grid's
// interior away from the defects is estimated, the zero-area triangle's far corners get no
// estimate from the per-face methods.
TEST(DegenerateLibrary, KitchenSinkStatusesWhereTheyAreKnown) {
  const Case c = kitchen_sink();
  const int interior = 4 * 7 + 3;  // grid vertex (3, 4): all its neighbours are regular
  for (const std::string& m : kMeshMethods) {
    EstimateOptions o;
    o.method = parse_method(m);
    const CurvatureField f = estimate_curvature(c.surface, o);
    EXPECT_TRUE(status_has_estimate(f.vertices[interior].status))
        << m << ": " << status_name(f.vertices[interior].status);
    EXPECT_EQ(f.vertices[c.unreferenced[0]].status, VertexStatus::unreferenced) << m;
  }
}

// The command on each case: every estimator, segment, render, compare, trace. Exit 0 with
// outputs that parse and hold only finite numbers (the CSV's status column names each vertex's
// status), or exit 2 with one line; never a crash, never a temporary file left behind.
void run_everything(const fs::path& input, const Case& c, bool mesh) {
  const long nv = c.surface.num_vertices();
  auto run = [&](const std::string& args, const std::vector<std::pair<std::string, long>>& outs) {
    const fs::path dir = temp_dir();
    std::string cmd = args;
    for (std::size_t at = cmd.find('@'); at != std::string::npos; at = cmd.find('@', at))
      cmd.replace(at, 1, dir.string() + "/");
    const auto r = run_curv(cmd + " -q");
    const std::string what = c.name + ": curv " + args;
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << what << ": exit " << r.exit_code << "\n"
                                                      << r.err;
    std::set<std::string> expected;
    if (r.exit_code == 2) {
      EXPECT_EQ(count_lines(r.err), 1) << what << "\n" << r.err;
    } else if (r.exit_code == 0) {
      for (const auto& [name, rows] : outs) {
        expected.insert(name);
        EXPECT_EQ(check_output(dir / name, rows), "") << what << ": " << name;
      }
    }
    const auto extra = unexpected_entries(dir, expected);
    EXPECT_TRUE(extra.empty()) << what << ": left behind " << *extra.begin();
    return dir;
  };
  for (const std::string& m : mesh ? kMeshMethods : kCloudMethods) {
    const fs::path dir =
        run("estimate " + shell_quoted(input) + " -m " + m + " -o @k.ply --csv @k.csv",
            {{"k.ply", nv}, {"k.csv", nv}});
    if (fs::exists(dir / "k.csv") && !c.unreferenced.empty()) {
      std::ifstream csv(dir / "k.csv");
      std::string line;
      std::vector<std::string> rows;
      while (std::getline(csv, line)) rows.push_back(line);
      for (int u : c.unreferenced)
        EXPECT_TRUE(rows.size() > static_cast<std::size_t>(u + 1) &&
                    rows[u + 1].ends_with(",unreferenced"))
            << c.name << " " << m << " vertex " << u;
    }
  }
  run("trace " + shell_quoted(input) + " --vertex 0 --csv @t.csv --weights @t.ply",
      {{"t.csv", -1}, {"t.ply", nv}});
  run("compare " + shell_quoted(input) + " --csv @c.csv", {{"c.csv", -1}});
  if (!mesh) return;
  const long nf = c.surface.num_faces();
  run("segment " + shell_quoted(input) +
          " -m rusinkiewicz -o @s.seg --ply @s.ply --json @s.json --png @s.png --size 64x64",
      {{"s.seg", nf}, {"s.ply", nv}, {"s.json", -1}, {"s.png", -1}});
  run("segment " + shell_quoted(input) + " -m robust -k 3 -o @s.seg", {{"s.seg", nf}});
  run("render " + shell_quoted(input) +
          " -m rusinkiewicz --size 96x80 --lines contours,suggestive,ridges,valleys,boundaries "
          "-o @r.png --svg @r.svg --stats @r.json",
      {{"r.png", -1}, {"r.svg", -1}, {"r.json", -1}});
  run("render " + shell_quoted(input) + " --size 96x80 --shade lambert -o @r.png", {{"r.png", -1}});
  run("compare " + shell_quoted(input) + " --methods robust,rusinkiewicz -o @rep --size 200x170",
      {{"rep", -1}});
}

TEST(DegenerateCommand, MeshesThroughEveryCommand) {
  for (const Case& c : mesh_cases()) {
    const fs::path p = temp_dir() / (c.name + ".off");
    write_off(p.string(), c.surface);
    run_everything(p, c, true);
  }
}

TEST(DegenerateCommand, PointCloudsThroughEveryCommand) {
  for (const Case& c : cloud_cases()) {
    const fs::path p = temp_dir() / (c.name + ".xyz");
    std::ofstream out(p);
    out.precision(17);
    for (const Vec3& v : c.surface.positions) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    out.close();
    run_everything(p, c, false);
  }
}

}  // namespace
}  // namespace curv::test
