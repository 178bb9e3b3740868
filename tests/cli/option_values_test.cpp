// Malformed option values: every one is a usage error (exit 1, one line on stderr naming the
// flag) found before any input is read or any output exists, and the same option is checked the
// same way in every subcommand that has it. Each case here was accepted (run with a default,
// exit 0) or crashed into an internal error (exit 3, often after writing an output) before the
// subcommands read their options from the shared tables (frontend/options.h).
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

struct Case {
  const char* args;  // after the subcommand and its input
  const char* flag;  // the flag the message must name
};

std::string fandisk() { return shell_quoted(fs::path(CURV_SOURCE_DIR) / "examples/fandisk.off"); }

//! Runs `command INPUT args` in a fresh folder whose outputs are named o.*; expects exit 1, a
//! message naming `flag`, and no file left in the folder.
void expect_usage_error(const std::string& command, const Case& c, const std::string& input) {
  const fs::path dir =
      temp_dir() / ("case" + std::to_string(std::hash<std::string>{}(command + c.args)));
  fs::create_directories(dir);
  const std::string cmd = command + " -q " + input + " " + c.args;
  std::string with_dir = cmd;
  for (size_t at = with_dir.find("@/"); at != std::string::npos; at = with_dir.find("@/", at))
    with_dir.replace(at, 2, shell_quoted(dir).substr(0, shell_quoted(dir).size() - 1) + "/'");
  const CommandResult r = run_curv(with_dir);
  EXPECT_EQ(r.exit_code, 1) << command << " " << c.args << "\n" << r.err;
  EXPECT_NE(r.err.find(c.flag), std::string::npos)
      << command << " " << c.args << ": the message does not name " << c.flag << ":\n"
      << r.err;
  EXPECT_TRUE(fs::is_empty(dir)) << command << " " << c.args << " left an output behind";
}

TEST(OptionValues, SegmentPictureOptionsAreCheckedBeforeAnyWork) {
  for (const Case& c :
       {Case{"-o @/o.seg --png @/o.png --size 8x", "--size"},
        Case{"-o @/o.seg --png @/o.png --size x8", "--size"},
        Case{"-o @/o.seg --png @/o.png --size 1e3x1e3", "--size"},
        Case{"-o @/o.seg --png @/o.png --view ''", "--view"},
        Case{"-o @/o.seg --png @/o.png --view 0,0,-5", "--view"},
        Case{"-o @/o.seg --png @/o.png --view 0,0,0", "--view"},
        Case{"-o @/o.seg --seed ''", "--seed"}, Case{"-o @/o.seg --seed -1", "--seed"},
        Case{"-o @/o.seg --seed 99999999999999999999", "--seed"},
        Case{"-o @/o.seg --sharp-angle nan", "--sharp-angle"},
        Case{"-o @/o.seg --curvature-scale inf", "--curvature-scale"}})
    expect_usage_error("segment", c, fandisk());
}

TEST(OptionValues, NotANumberIsRefusedEverywhere) {
  for (const Case& c : {Case{"-o @/o.ply --region-scale nan", "--region-scale"},
                        Case{"-o @/o.ply --leverage-cutoff nan", "--leverage-cutoff"},
                        Case{"-o @/o.ply --prior-offset nan", "--prior-offset"},
                        Case{"-o @/o.ply -m normal-cycle-ball --radius nan", "--radius"},
                        Case{"-o @/o.ply --radius-abs nan", "--radius-abs"},
                        Case{"-o @/o.ply --wide-region-scale -inf", "--wide-region-scale"},
                        Case{"-o @/o.ply --threads -1", "--threads"}})
    expect_usage_error("estimate", c, fandisk());
  for (const Case& c : {Case{"--clamp nan -o @/rep", "--clamp"},
                        Case{"--threshold nan --csv @/o.csv", "--threshold"}})
    expect_usage_error("compare", c, fandisk());
}

TEST(OptionValues, RenderListsAndNumbersAreUsageErrors) {
  for (const Case& c : {Case{"-o @/o.png --lines contours,,ridges", "line type"},
                        Case{"-o @/o.png --lines ''", "line type"},
                        Case{"-o @/o.png --feature-size ''", "--feature-size"},
                        Case{"-o @/o.png --sc-threshold ''", "--sc-threshold"},
                        Case{"-o @/o.png --fov nan", "--fov"},
                        Case{"-o @/o.png --view 10,20 --lookat 0,0,5,0,0,0", "--lookat"}})
    expect_usage_error("render", c, fandisk());
}

TEST(OptionValues, ListsAreCheckedBeforeTheFirstCase) {
  // eval would run every torus case before failing on the unknown surface.
  for (const Case& c :
       {Case{"-s torus,blob -n 2000", "blob"}, Case{"-t regular,nope -n 2000", "nope"},
        Case{"-n 2000,20x0", "--vertices"}, Case{"-n 2000 --noise 0,nan", "--noise"}})
    expect_usage_error("eval", c, "");
  for (const Case& c : {Case{"--noise nan", "--noise"}, Case{"--near 1,2,x", "--near"}})
    expect_usage_error("trace", c, "");
}

TEST(OptionValues, SegevalOnAMeshWithoutAreaIsBadInput) {
  const fs::path dir = temp_dir() / "no_area";
  fs::create_directories(dir);
  {
    std::FILE* f = std::fopen((dir / "flat.off").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", f);
    std::fclose(f);
    f = std::fopen((dir / "one.seg").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("0\n", f);
    std::fclose(f);
  }
  const CommandResult r =
      run_curv("segeval " + shell_quoted(dir / "flat.off") + " " + shell_quoted(dir / "one.seg") +
               " " + shell_quoted(dir / "one.seg"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("flat.off"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
}

}  // namespace
}  // namespace curv::test
