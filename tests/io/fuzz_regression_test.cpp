// Replays the fuzzers' findings: every file of fuzz/regressions/<target>/ (inputs that once broke a
// reader, minimised) and of fuzz/seeds/<target>/ goes through the reader of its target with the
// very checks the fuzz target makes (fuzz/harness_*.h): no crash (run under CURV_SANITIZE=ON for
// memory errors: scripts/sanitize.sh), and either a result keeping the reader's guarantees (finite
// coordinates, indices in range, face_source and report consistent, ...) or an InputError with a
// one-line message naming the file.
#include "../../fuzz/harness_csv.h"
#include "../../fuzz/harness_surface.h"
#if __has_include("curv/segment/seg_file.h")
#include "../../fuzz/harness_seg.h"
#define CURV_FUZZ_REPLAY_SEG 1
#else
#define CURV_FUZZ_REPLAY_SEG 0
#endif
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(CURV_SOURCE_DIR) / "fuzz";

std::vector<std::string> all_targets() {
  std::vector<std::string> t(std::begin(curv::fuzz::kSurfaceTargets),
                             std::end(curv::fuzz::kSurfaceTargets));
  t.insert(t.end(), std::begin(curv::fuzz::kCsvTargets), std::end(curv::fuzz::kCsvTargets));
  t.emplace_back(curv::fuzz::kSegTarget);
  return t;
}

// Runs one input through the checks of its target; "" when the guarantees hold.
std::string check(const std::string& target, const std::string& bytes) {
  for (std::string_view t : curv::fuzz::kSurfaceTargets)
    if (t == target)
      return curv::fuzz::check_surface_input(curv::fuzz::file_name_for(target), bytes);
  if (target == "curvature_csv" || target == "truth_csv") {
    const fs::path path = curv::test::temp_dir() / curv::fuzz::file_name_for(target);
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    return target == "truth_csv" ? curv::fuzz::check_truth_csv_file(path.string())
                                 : curv::fuzz::check_curvature_csv_file(path.string());
  }
#if CURV_FUZZ_REPLAY_SEG
  if (target == curv::fuzz::kSegTarget) return curv::fuzz::check_seg_input(bytes);
#endif
  return "no reader for target " + target;
}

class FuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzRegression, InputsReadOrThrowOneLineInputError) {
  const std::string target = GetParam();
#if !CURV_FUZZ_REPLAY_SEG
  if (target == curv::fuzz::kSegTarget)
    GTEST_SKIP()
        << "curv/segment/seg_file.h is not on this test's include path (link curv::segment)";
#endif
  const std::vector<fs::path> files = curv::test::fuzz_inputs(target);
  ASSERT_FALSE(files.empty()) << "no seeds nor regressions for target " << target;
  for (const fs::path& f : files) EXPECT_EQ(check(target, curv::test::read_file(f)), "") << f;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression, ::testing::ValuesIn(all_targets()),
                         [](const ::testing::TestParamInfo<std::string>& target) {
                           return target.param;
                         });

// A folder of fuzz/regressions/ or fuzz/seeds/ that names no target would never be replayed (the
// options target's are replayed by tests/apps/options_fuzz_regression_test.cpp).
TEST(FuzzRegressionLayout, EveryFolderNamesATarget) {
  std::vector<std::string> targets = all_targets();
  targets.emplace_back(curv::fuzz::kOptionsTarget);
  const std::set<std::string> known(targets.begin(), targets.end());
  for (const char* kind : {"regressions", "seeds"}) {
    const fs::path dir = kFuzzDir / kind;
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory()) {
        EXPECT_TRUE(known.count(e.path().filename().string())) << e.path();
      }
  }
}

// The harness's checks can fail: a reader result that breaks a guarantee is reported.
TEST(FuzzRegressionHarness, BrokenGuaranteesAreReported) {
  curv::Surface s;
  s.positions = {curv::Vec3(0, 0, 0), curv::Vec3(1, 0, 0), curv::Vec3(0, 1, 0)};
  s.faces = {{0, 1, 2}};
  s.face_source = {0};
  s.input_face_count = 1;
  s.source = "fuzz.off";
  curv::ReadReport r;
  r.format = "off";
  r.polygons = 1;
  r.boundary_edges = 3;
  EXPECT_EQ(curv::fuzz::check_surface("fuzz.off", s, r), "");
  curv::Surface bad = s;
  bad.faces[0][2] = 3;
  EXPECT_EQ(curv::fuzz::check_surface("fuzz.off", bad, r), "face index out of range");
  bad = s;
  bad.positions[1].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(curv::fuzz::check_surface("fuzz.off", bad, r), "non-finite position");
  bad = s;
  bad.face_source = {1};
  EXPECT_EQ(curv::fuzz::check_surface("fuzz.off", bad, r),
            "face_source does not start at polygon 0");
  curv::ReadReport wrong = r;
  wrong.degenerate_faces = 1;
  EXPECT_EQ(curv::fuzz::check_surface("fuzz.off", s, wrong), "report.degenerate_faces is wrong");
  EXPECT_EQ(curv::fuzz::check_message("fuzz.off:3: bad", "fuzz.off", true), "");
  EXPECT_EQ(curv::fuzz::check_message("fuzz.off:3: bad\nmore", "fuzz.off", true),
            "message is not one line");
  EXPECT_EQ(curv::fuzz::check_message("other.off:3: bad", "fuzz.off", true),
            "message does not start with 'fuzz.off:': other.off:3: bad");
  EXPECT_EQ(curv::fuzz::check_message("fuzz.off: '\x01'", "fuzz.off", true),
            "message holds control byte 1");
}

}  // namespace
