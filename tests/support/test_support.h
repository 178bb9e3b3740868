#pragma once
// Paths and small helpers shared by the test executables.
#include <sys/types.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace curv::test {

//! tests/data inside the repository.
std::filesystem::path test_data_dir();
//! ../shared/data beside the repository, or "" when absent (a user's clone).
std::filesystem::path shared_data_dir();
//! The files of fuzz/regressions/<target>/ and fuzz/seeds/<target>/ (hidden files left out),
//! sorted: the inputs the fuzz regression tests replay.
std::vector<std::filesystem::path> fuzz_inputs(const std::string& target);
//! The built `curv` executable.
std::filesystem::path curv_exe();
//! A fresh empty temporary directory, removed at process exit.
std::filesystem::path temp_dir();

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};
//! Runs `curv` with the given argument string (shell-quoted by the caller), capturing output.
CommandResult run_curv(const std::string& args);

//! A path in single quotes, for run_curv's argument string (test paths hold no quote).
//! The whole file as bytes (empty when it cannot be read).
std::string read_file(const std::filesystem::path& p);
//! Every file directly in `dir`, by name, with its bytes.
std::map<std::string, std::string> directory_snapshot(const std::filesystem::path& dir);
//! Starts `curv args...` without waiting (stdout to /dev/null, stderr to `err`): the pid, or -1.
pid_t spawn_curv(const std::vector<std::string>& args,
                 const std::filesystem::path& err = "/dev/null");

inline std::string shell_quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
//! The number of newline characters in s (a one-line message has exactly one).
inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace curv::test

//! Skips the current test with a clear message when ../shared/data is missing.
#define CURV_REQUIRE_SHARED_DATA()                                                       \
  do {                                                                                   \
    if (::curv::test::shared_data_dir().empty())                                         \
      GTEST_SKIP() << "../shared/data is absent (a user's clone): test needs real data"; \
  } while (0)
