// Stress: every `curv` command on every mesh and point cloud of ../shared/data (real scans, CAD
// exports, the Princeton benchmark's models). Each run must exit 0 (or 2 with a one-line message
// when the reader itself refuses the file), write every output it was asked for, each of which
// parses and holds no non-finite number, and leave no temporary file behind.
//
// Cost tiers keep the suite lean (vertex counts of the files: ../shared/data/README.md):
// - small meshes (<= kAllMethodsVertices): estimate with every mesh method, segment, render,
//   trace, compare;
// - medium meshes (<= kFastMethodsVertices): the same with the fast methods only (rusinkiewicz,
//   normal-cycle, cubic; the robust estimator's speed on these is measured by curv_bench), and
//   the default method (robust) for the estimate;
// - large meshes and clouds (the 437K dragon, the 1M armadillo, the 362K registered bunny scans):
//   estimate with the fast method only (rusinkiewicz, cubic on the cloud), PLY output;
// - the other point clouds: robust (<= 2 x kAllMethodsVertices) and cubic, trace, compare.
// Under AddressSanitizer (about 10x slower) the tiers shrink and the files beyond them are named
// as skipped in the test's output.
#include "reliability/output_check.h"
#include "support/test_support.h"

#include "curv/core/error.h"
#include "curv/io/read.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <vector>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

const long kAllMethodsVertices = kSanitizedBuild ? 3'000 : 10'000;
const long kFastMethodsVertices = kSanitizedBuild ? 12'000 : 50'000;
const bool kLargeMeshes = !kSanitizedBuild;
// Files at least this big hold the large meshes and clouds (the tiers above them).
const std::uintmax_t kLargeFileBytes = 4'000'000;

struct Input {
  fs::path path;
  bool readable = false;  // read_surface accepts it
  bool mesh = false;
  long vertices = 0, faces = 0;  // faces: input polygons
  std::string error;             // the reader's message when not readable
};

Input load(const fs::path& p) {
  Input in;
  in.path = p;
  try {
    ReadReport r;
    const Surface s = read_surface(p.string(), {}, &r);
    in.readable = true;
    in.mesh = s.is_mesh();
    in.vertices = s.num_vertices();
    in.faces = r.polygons;
  } catch (const InputError& e) {
    in.error = e.what();
  }
  return in;
}

// Runs `curv <args>` writing into a fresh directory; `outputs` maps each file name the command
// must write to the row count its check expects (-1: unchecked). Checks the exit code, the
// outputs and that the directory holds nothing else. Returns the directory.
fs::path run_and_check(const Input& in, const std::string& args,
                       const std::map<std::string, long>& outputs) {
  const fs::path dir = temp_dir();
  std::string cmd = args;
  for (const auto& [name, rows] : outputs) {
    const std::string marker = "@" + name;
    const std::size_t at = cmd.find(marker);
    if (at != std::string::npos) cmd.replace(at, marker.size(), shell_quoted(dir / name));
  }
  const auto r = run_curv(cmd + " -q");
  const std::string what = in.path.filename().string() + ": curv " + args;
  if (!in.readable) {
    // A file the reader refuses: exit 2, one line, nothing written.
    EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << what << "\n" << r.err;
    EXPECT_TRUE(fs::is_empty(dir)) << what;
    return dir;
  }
  EXPECT_EQ(r.exit_code, 0) << what << "\n" << r.err;
  if (r.exit_code != 0) return dir;
  std::set<std::string> expected;
  for (const auto& [name, rows] : outputs) {
    expected.insert(name);
    const std::string problem = check_output(dir / name, rows);
    EXPECT_EQ(problem, "") << what << ": " << name;
  }
  const auto extra = unexpected_entries(dir, expected);
  EXPECT_TRUE(extra.empty()) << what << ": left behind " << *extra.begin();
  return dir;
}

std::vector<fs::path> files_in(const std::string& sub) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(shared_data_dir() / sub))
    if (e.is_regular_file() && e.path().extension() != ".md") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The meshes: meshes/ and the benchmark's psb/<id>/<id>.off.
std::vector<fs::path> all_meshes() {
  std::vector<fs::path> out = files_in("meshes");
  for (const auto& e : fs::directory_iterator(shared_data_dir() / "psb"))
    if (e.is_directory()) out.push_back(e.path() / (e.path().filename().string() + ".off"));
  std::sort(out.begin(), out.end());
  return out;
}

// Files left out by the tiers: named in the output; none in a release build.
void note_skipped(const std::vector<std::string>& skipped) {
  if (!kSanitizedBuild) {
    EXPECT_TRUE(skipped.empty()) << "a file fits no tier: " << skipped.front();
    return;
  }
  if (skipped.empty()) return;
  std::cout << "[ lean     ] AddressSanitizer build: skipped";
  for (const auto& s : skipped) std::cout << " " << s;
  std::cout << " (the release suite runs them)\n";
}

// Every command on one mesh with the given estimators; the first one's curvature CSV feeds the
// segmenter.
void every_command_on_mesh(const Input& in, const std::vector<std::string>& methods,
                           const std::vector<std::string>& compared) {
  const long v = in.vertices, f = in.faces;
  fs::path first_csv;
  for (const auto& m : methods) {
    const fs::path dir = run_and_check(
        in, "estimate " + shell_quoted(in.path) + " -m " + m + " -o @k.ply --csv @k.csv",
        {{"k.ply", v}, {"k.csv", v}});
    if (first_csv.empty()) first_csv = dir / "k.csv";
  }
  if (!in.readable) return;
  run_and_check(in,
                "segment " + shell_quoted(in.path) + " --curvature " + shell_quoted(first_csv) +
                    " -o @s.seg --ply @s.ply --json @s.json --png @s.png --size 64x64",
                {{"s.seg", f}, {"s.ply", v}, {"s.json", -1}, {"s.png", -1}});
  run_and_check(in,
                "render " + shell_quoted(in.path) +
                    " -m rusinkiewicz --size 128x96 -o @r.png --svg @r.svg --stats @r.json",
                {{"r.png", -1}, {"r.svg", -1}, {"r.json", -1}});
  run_and_check(in, "trace " + shell_quoted(in.path) + " --vertex 0 --csv @t.csv --weights @t.ply",
                {{"t.csv", -1}, {"t.ply", v}});
  std::string list;
  for (const auto& m : compared) list += (list.empty() ? "" : ",") + m;
  run_and_check(in, "compare " + shell_quoted(in.path) + " --methods " + list + " --csv @c.csv",
                {{"c.csv", static_cast<long>(compared.size())}});
}

TEST(StressSharedData, EveryCommandOnEverySmallAndMediumMesh) {
  CURV_REQUIRE_SHARED_DATA();
  int small = 0, medium = 0;
  std::vector<std::string> skipped;
  for (const fs::path& p : all_meshes()) {
    const Input in = load(p);
    SCOPED_TRACE(p.string());
    if (in.readable && in.vertices > kFastMethodsVertices) {  // the next test, if large
      if (fs::file_size(p) < kLargeFileBytes) skipped.push_back(p.filename().string());
      continue;
    }
    const std::vector<std::string> fast = {"rusinkiewicz", "normal-cycle", "cubic"};
    if (!in.readable || in.vertices <= kAllMethodsVertices) {
      const std::vector<std::string> all = {"robust",       "robust-edge",       "rusinkiewicz",
                                            "normal-cycle", "normal-cycle-ball", "cubic"};
      every_command_on_mesh(in, all, all);
      ++small;
    } else {
      // The default method too, for the estimate (not under the sanitizers: ~10x slower there).
      std::vector<std::string> methods = fast;
      if (!kSanitizedBuild) methods.insert(methods.begin(), "robust");
      every_command_on_mesh(in, methods, fast);
      ++medium;
    }
  }
  note_skipped(skipped);
  std::cout << "[ stress   ] " << small << " meshes with every method, " << medium
            << " with the fast ones\n";
  EXPECT_GE(small + medium, 3);
}

TEST(StressSharedData, LargeMeshesAndCloudsWithTheFastMethod) {
  CURV_REQUIRE_SHARED_DATA();
  std::vector<std::string> skipped;
  int n = 0;
  std::vector<fs::path> files = all_meshes();
  for (const fs::path& p : files_in("clouds")) files.push_back(p);
  for (const fs::path& p : files) {
    if (fs::file_size(p) < kLargeFileBytes)
      continue;  // cheap pre-filter: the small files are above
    const Input in = load(p);
    if (!in.readable || in.vertices <= kFastMethodsVertices) continue;
    if (!kLargeMeshes) {
      skipped.push_back(p.filename().string());
      continue;
    }
    SCOPED_TRACE(p.string());
    // The PLY only: the CSV of a million vertices costs more to write and scan than to estimate.
    run_and_check(in,
                  "estimate " + shell_quoted(p) + " -m " + (in.mesh ? "rusinkiewicz" : "cubic") +
                      " -o @k.ply",
                  {{"k.ply", in.vertices}});
    ++n;
  }
  note_skipped(skipped);
  if (kLargeMeshes) {
    EXPECT_GE(n, 1);
  }
}

TEST(StressSharedData, EveryCommandOnEveryPointCloud) {
  CURV_REQUIRE_SHARED_DATA();
  std::vector<std::string> skipped;
  int n = 0;
  for (const fs::path& p : files_in("clouds")) {
    const Input in = load(p);
    SCOPED_TRACE(p.string());
    if (in.readable && in.vertices > kFastMethodsVertices) {  // the previous test, if large
      if (fs::file_size(p) < kLargeFileBytes) skipped.push_back(p.filename().string());
      continue;
    }
    // robust on the small clouds only: on the 362K registered bunny scans it needs far more
    // memory than its neighbourhoods should (reported with this test), cubic is the fast one.
    std::vector<std::string> methods = {"cubic"};
    if (!in.readable || in.vertices <= kAllMethodsVertices * 2)
      methods.insert(methods.begin(), "robust");
    const long v = in.vertices;
    for (const auto& m : methods)
      run_and_check(in, "estimate " + shell_quoted(p) + " -m " + m + " -o @k.ply --csv @k.csv",
                    {{"k.ply", v}, {"k.csv", v}});
    if (!in.readable) continue;
    run_and_check(in, "trace " + shell_quoted(p) + " --vertex 0 --csv @t.csv --weights @t.ply",
                  {{"t.csv", -1}, {"t.ply", v}});
    std::string list = methods[0] + (methods.size() > 1 ? "," + methods[1] : "");
    run_and_check(in, "compare " + shell_quoted(p) + " --methods " + list + " --csv @c.csv",
                  {{"c.csv", static_cast<long>(methods.size())}});
    ++n;
  }
  note_skipped(skipped);
  EXPECT_GE(n, 1);
}

// The benchmark's models: our segmentation and each human one scored against all human ones.
TEST(StressSharedData, SegevalOnThePrincetonModels) {
  CURV_REQUIRE_SHARED_DATA();
  int n = 0;
  std::vector<std::string> skipped;
  for (const auto& e : fs::directory_iterator(shared_data_dir() / "psb")) {
    if (!e.is_directory()) continue;
    const std::string id = e.path().filename().string();
    const Input in = load(e.path() / (id + ".off"));
    ASSERT_TRUE(in.readable) << in.error;
    if (kSanitizedBuild && in.vertices > kFastMethodsVertices) {
      skipped.push_back("psb/" + id);
      continue;
    }
    std::string refs;
    for (const auto& s : fs::directory_iterator(e.path()))
      if (s.path().extension() == ".seg") refs += " " + shell_quoted(s.path());
    ASSERT_FALSE(refs.empty()) << e.path();
    const fs::path seg =
        run_and_check(in, "segment " + shell_quoted(in.path) + " -m rusinkiewicz -o @s.seg",
                      {{"s.seg", in.faces}}) /
        "s.seg";
    run_and_check(
        in, "segeval " + shell_quoted(in.path) + " " + shell_quoted(seg) + refs + " --json @e.json",
        {{"e.json", -1}});
    ++n;
  }
  note_skipped(skipped);
  EXPECT_GE(n, 1);
}

// eval and generate take no input file: one small run of each with every method.
TEST(StressCommands, EvalWithEveryMethod) {
  const Input none{"eval", true, false, 0, 0, ""};
  run_and_check(
      none,
      "eval -s torus,monkey-saddle -t irregular -n 400 --noise 0,0.2 "
      "-m robust,robust-edge,rusinkiewicz,normal-cycle,normal-cycle-ball,cubic --csv @e.csv",
      {{"e.csv", 2 * 2 * 6}});
  run_and_check(none, "eval -s sphere -n 400 -m robust,cubic --point-cloud --csv @e.csv",
                {{"e.csv", 2}});
}

}  // namespace
}  // namespace curv::test
