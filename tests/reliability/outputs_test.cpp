// What a run leaves on disk when writing goes wrong: a full disk (a file-size limit stands in
// for it: the same failed write, without filling a real disk), an output that is a FIFO, two
// outputs naming one file, temporaries of killed processes and names near NAME_MAX. Each case
// was mishandled before outputs were staged and written through one checked path: the PNG came
// out truncated with exit 0, the FIFO was replaced by a regular file, the second output
// overwrote the first, the finished outputs of a failed run stayed, and a 244-character name
// could not be written.
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

std::string example(const char* name) {
  return shell_quoted(fs::path(CURV_SOURCE_DIR) / "examples" / name);
}

//! `curv args` with a file-size limit of `blocks` x 512 bytes: writes past it fail with EFBIG, as
//! they would with ENOSPC on a full disk. Returns the exit code; stderr in `err`.
int run_limited(int blocks, const std::string& args, std::string& err) {
  const fs::path e = temp_dir() / "stderr.txt";
  const std::string inner =
      "ulimit -f " + std::to_string(blocks) + "; exec '" + curv_exe().string() + "' " + args;
  std::string quoted;
  for (char c : inner) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  const std::string cmd = "sh -c '" + quoted + "' >/dev/null 2>'" + e.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  err = read_file(e);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Outputs, AFullDiskFailsThePngInsteadOfTruncatingIt) {
  const fs::path dir = temp_dir();
  std::string err;
  // A 1000x1000 drawing is well over 4 KiB of PNG.
  const int rc =
      run_limited(8,
                  "render -q " + example("nefertiti_lowres.obj") +
                      " -m rusinkiewicz --size 1000x1000 -o " + shell_quoted(dir / "o.png"),
                  err);
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("o.png"), std::string::npos) << err;
  EXPECT_TRUE(entries(dir).empty()) << "left: " << testing::PrintToString(entries(dir));
}

TEST(Outputs, AFailedRunKeepsNoneOfTheOutputsItFinished) {
  const fs::path dir = temp_dir();
  std::string err;
  // The .seg (about 40 KB) fits under 300 KB; the PLY written after it (about 600 KB) does not.
  const int rc =
      run_limited(600,
                  "segment -q " + example("fandisk.off") + " -o " + shell_quoted(dir / "o.seg") +
                      " --ply " + shell_quoted(dir / "s.ply"),
                  err);
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("s.ply"), std::string::npos) << err;
  EXPECT_TRUE(entries(dir).empty()) << "left: " << testing::PrintToString(entries(dir));
  // Without the limit the same run writes both.
  const auto ok = run_curv("segment -q " + example("fandisk.off") + " -o " +
                           shell_quoted(dir / "o.seg") + " --ply " + shell_quoted(dir / "s.ply"));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"o.seg", "s.ply"}));
}

TEST(Outputs, AFifoIsWrittenIntoNotReplaced) {
  const fs::path dir = temp_dir();
  const fs::path fifo = dir / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    received.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  const auto r = run_curv("estimate -q " + example("fandisk.off") + " -m rusinkiewicz --csv " +
                          shell_quoted(fifo));
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced by a regular file";
  EXPECT_EQ(received.rfind("k1,k2,", 0), 0u) << received.substr(0, 80);
  EXPECT_EQ(count_lines(received), 6476);  // the header and one row per fandisk vertex
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"pipe.csv"}));
}

TEST(Outputs, StandardOutputIsDash) {
  const auto r = run_curv("estimate -q " + example("fandisk.off") + " -m rusinkiewicz --csv -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("k1,k2,", 0), 0u);
  EXPECT_EQ(count_lines(r.out), 6476);
}

TEST(Outputs, TwoOutputsNamingOneFileAreAUsageError) {
  const fs::path dir = temp_dir();
  const std::string same = shell_quoted(dir / "same");
  const std::string other_spelling = shell_quoted(dir / "." / "same");
  for (const std::string& args :
       {"estimate -q " + example("fandisk.off") + " -o " + same + " --csv " + other_spelling,
        "segment -q " + example("fandisk.off") + " -o " + same + " --json " + same,
        "render -q " + example("fandisk.off") + " -o " + same + " --stats " + other_spelling,
        "generate -q -n 100 -o " + same + " --truth " + same}) {
    const auto r = run_curv(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("same file"), std::string::npos) << r.err;
    EXPECT_TRUE(entries(dir).empty()) << args;
  }
}

TEST(Outputs, TemporariesOfDeadProcessesAreRemovedByTheNextWrite) {
  const fs::path dir = temp_dir();
  // A pid far above any this machine hands out (pid_max is at most 2^22).
  const fs::path stale = dir / ".k.csv.tmp.99999999.0";
  const fs::path other = dir / ".other.csv.tmp.99999999.0";  // another output's: kept
  std::ofstream(stale) << "half";
  std::ofstream(other) << "half";
  const auto r = run_curv("estimate -q " + example("fandisk.off") + " -m rusinkiewicz --csv " +
                          shell_quoted(dir / "k.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(entries(dir), (std::vector<std::string>{".other.csv.tmp.99999999.0", "k.csv"}));
}

TEST(Outputs, NamesUpToNameMaxAreWritten) {
  const fs::path dir = temp_dir();
  const std::string name = std::string(244, 'n') + ".csv";  // 248 characters
  const auto r = run_curv("estimate -q " + example("fandisk.off") + " -m rusinkiewicz --csv " +
                          shell_quoted(dir / name));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(entries(dir), (std::vector<std::string>{name}));
}

TEST(Outputs, ASymbolicLinkKeepsPointingAtItsReplacedTarget) {
  const fs::path dir = temp_dir();
  std::ofstream(dir / "real.csv") << "old";
  fs::create_symlink("real.csv", dir / "link.csv");
  const auto r = run_curv("estimate -q " + example("fandisk.off") + " -m rusinkiewicz --csv " +
                          shell_quoted(dir / "link.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_EQ(read_file(dir / "real.csv").rfind("k1,k2,", 0), 0u);
}

}  // namespace
}  // namespace curv::test
