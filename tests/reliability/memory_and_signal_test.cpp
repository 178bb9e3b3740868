// No lost work, no exhausted machine: inputs whose declared size exceeds the available memory are
// refused with one line before anything is allocated, and Ctrl-C (SIGINT) or SIGTERM during a
// long write leaves neither a partial output nor a temporary file.
#include "reliability/output_check.h"
#include "support/test_support.h"

#include "curv/core/error.h"
#include "curv/io/read.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

extern char** environ;

namespace curv::test {
namespace {

namespace fs = std::filesystem;

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string le32(std::uint32_t v) {
  std::string s(4, '\0');
  std::memcpy(s.data(), &v, 4);
  return s;
}

// MemAvailable of /proc/meminfo in bytes (0 when unknown).
std::uint64_t mem_available() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  std::uint64_t kb = 0;
  while (in >> key >> kb) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return kb * 1024;
  }
  return 0;
}

// Tiny files declaring about 10^12 elements (or the format's maximum): exit 2, one line naming
// the file, fast, nothing written.
TEST(MemoryGuard, TinyFilesDeclaringHugeCountsAreRefusedByTheCommand) {
  const fs::path dir = temp_dir();
  const std::string header_ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"huge.off", "OFF\n1000000000000 1000000000000 0\n0 0 0\n"},
      {"huge_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n0 0 0\n"},
      {"huge_binary.ply", header_ply + std::string(12, '\0')},
      {"huge_faces.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
       "property float y\nproperty float z\nelement face 2000000000\n"
       "property list uchar int vertex_indices\nend_header\n" +
           std::string(36, '\0')},
      // Binary STL: 80-byte header, then a count of 4294967295 triangles and one triangle.
      {"huge.stl", std::string(80, 'x') + le32(0xffffffffu) + std::string(50, '\0')},
      {"huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1000000000000\n"},
  };
  for (const auto& [name, bytes] : files) {
    write_bytes(dir / name, bytes);
    const fs::path out = temp_dir();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_curv("estimate " + shell_quoted(dir / name) + " -o " +
                            shell_quoted(out / "k.ply") + " -q");
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << name << ": " << r.err;
    EXPECT_LT(secs, 5.0) << name;  // the target for every malformed input
    EXPECT_TRUE(fs::is_empty(out)) << name;
  }
}

// The declared counts against a memory limit, in the library: the refusal names the need and the
// limit; the same file reads under a limit that fits it.
TEST(MemoryGuard, DeclaredCountsAndFileSizeAgainstTheLimit) {
  const fs::path p = temp_dir() / "cloud.xyz";
  std::string text;
  for (int i = 0; i < 1000; ++i) text += std::to_string(i) + " 0 0\n";
  write_bytes(p, text);
  ReadOptions tight;
  tight.memory_limit = 4000;  // the file alone has 8890 bytes
  try {
    read_surface(p.string(), tight);
    ADD_FAILURE() << "a file larger than the memory limit was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the memory limit of 4000 bytes"),
              std::string::npos)
        << e.what();
  }
  ReadOptions roomy;
  roomy.memory_limit = 1 << 20;
  EXPECT_EQ(read_surface(p.string(), roomy).num_vertices(), 1000);
}

// With the default limit (the machine's MemAvailable): a file larger than the available memory
// is refused before it is read. The file is sparse (a valid header, then a hole): it takes no
// disk space and costs nothing to create.
TEST(MemoryGuard, FileLargerThanTheAvailableMemoryIsRefusedBeforeReading) {
  const std::uint64_t avail = mem_available();
  if (avail == 0) GTEST_SKIP() << "no MemAvailable in /proc/meminfo";
  const fs::path p = temp_dir() / "sparse.ply";
  const std::uint64_t size = avail + (std::uint64_t{1} << 30);
  const std::uint64_t n = size / 12;
  write_bytes(p, "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
                     "\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  std::error_code ec;
  fs::resize_file(p, size, ec);
  if (ec)
    GTEST_SKIP() << "cannot make a sparse file of " << size << " bytes here: " << ec.message();
  const fs::path out = temp_dir();
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_curv("estimate " + shell_quoted(p) + " -m rusinkiewicz -o " +
                          shell_quoted(out / "k.ply") + " -q");
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::remove(p, ec);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("larger than the memory limit"), std::string::npos) << r.err;
  EXPECT_LT(secs, 5.0);  // refused up front, not after reading gigabytes
  EXPECT_TRUE(fs::is_empty(out));
}

bool has_temp_file(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

// A signal while an output is being written (its temporary file exists): the process exits with
// 128 + signal and leaves nothing in the output directory.
void expect_clean_interrupt(int sig) {
  static const fs::path mesh = [] {
    const fs::path m = temp_dir() / "big.off";
    const auto r = run_curv("generate -s torus -n 400000 -o " + shell_quoted(m) + " -q");
    if (r.exit_code != 0) throw std::runtime_error("generate failed: " + r.err);
    return m;
  }();
  int hit = 0;
  for (int attempt = 0; attempt < 5 && hit == 0; ++attempt) {
    const fs::path dir = temp_dir();
    const pid_t pid =
        spawn_curv({"estimate", mesh.string(), "-m", "normal-cycle", "--ascii", "-o",
                    (dir / "k.ply").string(), "--csv", (dir / "k.csv").string(), "-q"});
    ASSERT_GT(pid, 0);
    bool sent = false;
    int status = 0;
    for (;;) {
      if (::waitpid(pid, &status, WNOHANG) == pid) break;
      if (!sent && has_temp_file(dir)) {
        ::kill(pid, sig);
        sent = true;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (!sent) continue;  // finished before any write was seen: try again
    ++hit;
    ASSERT_TRUE(WIFEXITED(status))
        << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    // Neither a temporary file nor any output: the run did not finish, so not even the PLY
    // finished before the CSV was interrupted is kept (one run's outputs come together or not).
    EXPECT_FALSE(has_temp_file(dir));
    for (const auto& e : fs::directory_iterator(dir))
      ADD_FAILURE() << "left behind " << e.path().filename().string();
  }
  EXPECT_EQ(hit, 1) << "no write was ever in progress to interrupt";
}

TEST(Interrupt, CtrlCDuringAWriteLeavesNoPartialFile) { expect_clean_interrupt(SIGINT); }
TEST(Interrupt, SigtermDuringAWriteLeavesNoPartialFile) { expect_clean_interrupt(SIGTERM); }
TEST(Interrupt, SigquitDuringAWriteLeavesNoPartialFile) { expect_clean_interrupt(SIGQUIT); }

// Ctrl-C while a report is being written over an earlier one: the earlier report stays byte
// for byte and the half-built one goes (before, its finished files had replaced the earlier
// report's under their final names, beside the earlier index.html).
TEST(Interrupt, CtrlCDuringAReportKeepsTheEarlierReport) {
  const fs::path dir = temp_dir();
  const fs::path rep = dir / "rep";
  const std::string input = (fs::path(CURV_SOURCE_DIR) / "examples" / "fandisk.off").string();
  const auto first =
      run_curv("compare -q " + shell_quoted(input) +
               " --methods rusinkiewicz,normal-cycle --what curvature -o " + shell_quoted(rep));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto earlier = directory_snapshot(rep);
  int hit = 0;
  for (int attempt = 0; attempt < 5 && hit == 0; ++attempt) {
    const pid_t pid = spawn_curv({"compare", input, "--methods", "rusinkiewicz,cubic,robust-edge",
                                  "-o", rep.string(), "-q"});
    ASSERT_GT(pid, 0);
    bool sent = false;
    int status = 0;
    for (;;) {
      if (::waitpid(pid, &status, WNOHANG) == pid) break;
      if (!sent) {
        // The staging directory beside rep, once the report has its first file.
        for (const auto& e : fs::directory_iterator(dir))
          if (e.path().filename().string().rfind(".rep.tmp.", 0) == 0 &&
              fs::exists(e.path() / "stats.csv")) {
            ::kill(pid, SIGINT);
            sent = true;
          }
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (!sent) continue;
    ++hit;
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    EXPECT_EQ(names, (std::vector<std::string>{"rep"}));
    EXPECT_EQ(directory_snapshot(rep), earlier);
  }
  EXPECT_EQ(hit, 1) << "the report was never caught while being written";
}

}  // namespace
}  // namespace curv::test
