// Replays the option parser's fuzz inputs: every file of fuzz/regressions/options/ (argument
// vectors that once broke the `curv` command line, minimised) and fuzz/seeds/options/ goes
// through the checks of the fuzz target (fuzz/harness_options.h): parsed by the command's own
// app, the chosen subcommand's option checks run, and nothing but a CLI11 parse error, a
// UsageError or an InputError comes out.
#include "../../fuzz/harness_options.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

TEST(FuzzOptions, SeedsAndRegressionsParseOrFailAsUsage) {
  const std::vector<fs::path> files =
      curv::test::fuzz_inputs(std::string(curv::fuzz::kOptionsTarget));
  ASSERT_FALSE(files.empty()) << "no seeds nor regressions for the options target";
  for (const fs::path& f : files)
    EXPECT_EQ(curv::fuzz::check_options_input(curv::test::read_file(f)), "") << f;
}

TEST(FuzzOptions, WordsSplitAtNulAndNewline) {
  using curv::fuzz::argument_words;
  using namespace std::string_literals;
  EXPECT_EQ(argument_words("estimate\nin.off\0-o\n\nx"s),
            (std::vector<std::string>{"estimate", "in.off", "-o", "", "x"}));
  EXPECT_EQ(argument_words("a\n"), (std::vector<std::string>{"a"}));
  EXPECT_TRUE(argument_words("").empty());
}

// The checks are the subcommand's own: a bad value of a table row or of a list is a UsageError
// there, a realistic command line passes them, and no job runs (the input does not exist).
TEST(FuzzOptions, ChecksAreTheSubcommandsOptionChecks) {
  const auto check = [](std::vector<std::string> words) {
    std::vector<const char*> argv{"curv"};
    for (const std::string& w : words) argv.push_back(w.c_str());
    curv::app::CommandLine cli;
    cli.parse(static_cast<int>(argv.size()), argv.data());
    ASSERT_TRUE(cli.job().check);
    cli.job().check();
  };
  EXPECT_NO_THROW(check({"estimate", "missing.off", "-o", "out.ply", "--normals", "robust:2"}));
  EXPECT_THROW(check({"estimate", "missing.off", "-o", "out.ply", "--threads", "x"}),
               curv::UsageError);
  EXPECT_THROW(check({"render", "missing.off", "-o", "o.png", "--size", "10x"}), curv::UsageError);
  EXPECT_THROW(check({"render", "missing.off", "-o", "o.png", "--compare", "robust,,cubic"}),
               curv::UsageError);
  EXPECT_THROW(check({"segment", "missing.off", "--png", "p.png", "--size", "ax1"}),
               curv::UsageError);
  EXPECT_THROW(check({"generate", "-o", "m.off", "--vertices", "many"}), curv::UsageError);
  EXPECT_THROW(check({"estimate", "--no-such-flag"}), CLI::ParseError);
  EXPECT_EQ(curv::fuzz::check_command_line({}), "");  // no subcommand: CLI11's parse error
}

}  // namespace
