// Determinism: every command that writes a file writes the same bytes with 1 and 2 threads and
// on a second run (PLY, CSV, .seg, PNG, SVG, JSON, the HTML report). Measured times are the only
// thing allowed to differ: the `seconds` and `timings` objects of the JSON files and the `seconds`
// / `us_per_vertex` columns of the compare and eval tables are dropped before comparing.
#include "reliability/output_check.h"
#include "support/test_support.h"

#include "curv/io/read.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

// Small inputs shared by the tests: a noisy irregular torus (mesh, with truth), its vertices as an
// XYZ point cloud, and a segmentation of the torus to score.
struct Inputs {
  fs::path dir, mesh, truth, cloud;
  Inputs() {
    dir = temp_dir();
    mesh = dir / "torus.off";
    truth = dir / "truth.csv";
    cloud = dir / "torus.xyz";
    const auto r = run_curv("generate -s torus -t irregular -n 2500 --noise 0.1 --seed 3 -o " +
                            shell_quoted(mesh) + " --truth " + shell_quoted(truth) + " -q");
    if (r.exit_code != 0) throw std::runtime_error("generate failed: " + r.err);
    const Surface s = read_surface(mesh.string());
    std::ofstream xyz(cloud);
    xyz.precision(17);
    for (const Vec3& p : s.positions) xyz << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
};
const Inputs& inputs() {
  static Inputs in;
  return in;
}

// The comparable content of an output: the bytes, less measured times.
std::string comparable(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".json") {
    std::ifstream in(p);
    nlohmann::json j = nlohmann::json::parse(in);
    std::vector<nlohmann::json*> todo = {&j};
    while (!todo.empty()) {
      nlohmann::json* x = todo.back();
      todo.pop_back();
      if (x->is_object()) {
        x->erase("seconds");  // render --stats, compare -o report.json
        x->erase("timings");  // segment --json
        for (auto& [k, v] : x->items()) todo.push_back(&v);
      } else if (x->is_array()) {
        for (auto& v : *x) todo.push_back(&v);
      }
    }
    return j.dump(1);
  }
  std::string bytes = read_file(p);
  if (ext == ".csv") {
    // Drop the timing columns by the header's names.
    std::istringstream in(bytes);
    std::string line, out;
    std::vector<bool> keep;
    while (std::getline(in, line)) {
      std::vector<std::string> fields;
      std::string cur;
      for (char c : line) {
        if (c == ',') {
          fields.push_back(cur);
          cur.clear();
        } else {
          cur += c;
        }
      }
      fields.push_back(cur);
      if (keep.empty())
        for (const auto& f : fields) keep.push_back(f != "seconds" && f != "us_per_vertex");
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (i >= keep.size() || keep[i]) out += fields[i] + ",";
      out += "\n";
    }
    return out;
  }
  return bytes;
}

// Every file under `dir` (recursively) by relative path.
std::map<std::string, std::string> outputs_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = comparable(e.path());
  return out;
}

// Runs `curv <args>` (every "@" replaced by a fresh output directory) with -j 1, -j 2 and -j 2
// again (or three times without a thread flag) and expects the same outputs each time.
void expect_deterministic(const std::string& args, bool threads = true, int min_files = 1) {
  std::vector<std::map<std::string, std::string>> runs;
  fs::path first;
  for (int t : {1, 2, 2}) {
    const fs::path dir = temp_dir() / "out";
    fs::create_directories(dir);
    std::string cmd = args;
    for (std::size_t at = cmd.find('@'); at != std::string::npos; at = cmd.find('@', at))
      cmd.replace(at, 1, dir.string() + "/");
    const auto r = run_curv(cmd + (threads ? " -j " + std::to_string(t) : "") + " -q");
    ASSERT_EQ(r.exit_code, 0) << "curv " << cmd << "\n" << r.err;
    runs.push_back(outputs_of(dir));
    if (first.empty()) first = dir;
  }
  ASSERT_GE(static_cast<int>(runs[0].size()), min_files) << args;
  for (const auto& [name, content] : runs[0]) {
    ASSERT_TRUE(runs[1].count(name) && runs[2].count(name)) << name;
    EXPECT_TRUE(content == runs[1].at(name))
        << "curv " << args << ": " << name
        << (threads ? " differs between -j 1 and -j 2" : " differs between runs");
    EXPECT_TRUE(runs[1].at(name) == runs[2].at(name))
        << "curv " << args << ": " << name << " differs between runs";
    if (fs::path(name).extension() != ".off") {
      EXPECT_EQ(check_output(first / name), "") << name;
    }
  }
  EXPECT_EQ(runs[0].size(), runs[1].size());
}

TEST(Determinism, Generate) {
  expect_deterministic(
      "generate -s monkey-saddle -t mixed -n 1500 --noise 0.2 --seed 7 -o @m.off --truth @t.csv",
      false, 2);
}

TEST(Determinism, EstimateEveryMethodOnAMesh) {
  const auto& in = inputs();
  for (const char* m :
       {"robust", "robust-edge", "rusinkiewicz", "normal-cycle", "normal-cycle-ball", "cubic"}) {
    SCOPED_TRACE(m);
    expect_deterministic(
        "estimate " + shell_quoted(in.mesh) + " -m " + m + " -o @k.ply --csv @k.csv", true, 2);
  }
  expect_deterministic("estimate " + shell_quoted(in.mesh) +
                           " --derivatives --ascii -o @k.ply --csv @k.csv --diagnostics @d.csv "
                           "--refine-normals @n.ply --normals robust:1",
                       true, 4);
}

TEST(Determinism, EstimateOnAPointCloud) {
  const auto& in = inputs();
  for (const char* m : {"robust", "cubic"}) {
    SCOPED_TRACE(m);
    expect_deterministic(
        "estimate " + shell_quoted(in.cloud) + " -m " + m + " -o @k.ply --csv @k.csv --derivatives",
        true, 2);
  }
}

TEST(Determinism, EvalTable) {
  expect_deterministic(
      "eval -s torus,sphere -t irregular -n 600 --noise 0,0.2 -m robust,rusinkiewicz,cubic --csv "
      "@e.csv");
  expect_deterministic("eval -s sphere -n 600 -m robust,cubic --point-cloud --csv @e.csv");
}

TEST(Determinism, CompareTableAndReport) {
  const auto& in = inputs();
  // The report: sheets (PNG), stats.csv, report.json, index.html.
  expect_deterministic("compare " + shell_quoted(in.mesh) +
                           " --methods robust,rusinkiewicz,cubic --truth " +
                           shell_quoted(in.truth) + " --csv @c.csv -o @report --size 200x170",
                       true, 5);
}

TEST(Determinism, SegmentAndSegeval) {
  const auto& in = inputs();
  expect_deterministic(
      "segment " + shell_quoted(in.mesh) +
          " -m robust -o @s.seg --ply @s.ply --json @s.json --png @s.png --size 96x96",
      true, 4);
  // segeval has no thread flag: three runs.
  const fs::path dir = temp_dir();
  ASSERT_EQ(run_curv("segment " + shell_quoted(in.mesh) + " -m rusinkiewicz -k 4 -o " +
                     shell_quoted(dir / "a.seg") + " -q")
                .exit_code,
            0);
  ASSERT_EQ(run_curv("segment " + shell_quoted(in.mesh) + " -m cubic -k 5 -o " +
                     shell_quoted(dir / "b.seg") + " -q")
                .exit_code,
            0);
  expect_deterministic("segeval " + shell_quoted(in.mesh) + " " + shell_quoted(dir / "a.seg") +
                           " " + shell_quoted(dir / "b.seg") + " --json @e.json",
                       false);
}

TEST(Determinism, RenderDrawingAndSheet) {
  const auto& in = inputs();
  expect_deterministic("render " + shell_quoted(in.mesh) +
                           " --size 160x120 --lines contours,suggestive,ridges,valleys,boundaries "
                           "-o @r.png --svg @r.svg --stats @r.json",
                       true, 3);
  expect_deterministic(
      "render " + shell_quoted(in.mesh) +
          " --compare robust,rusinkiewicz --size 120x100 -o @c.png --stats @c.json",
      true, 2);
}

TEST(Determinism, TraceOnAMeshAndACloud) {
  const auto& in = inputs();
  expect_deterministic(
      "trace " + shell_quoted(in.mesh) + " --vertex 10 --csv @t.csv --weights @w.ply", true, 2);
  expect_deterministic(
      "trace " + shell_quoted(in.cloud) + " --vertex 10 --csv @t.csv --weights @w.ply", true, 2);
}

}  // namespace
}  // namespace curv::test
