// A vertex of huge valence: one 20,000-corner polygon, fan-triangulated, has a hub adjacent to
// every other vertex, and every other vertex's one-ring holds the hub. Each neighbourhood and the
// work per vertex are bounded, so the estimators and the segmenter run in the memory of an
// ordinary mesh of that size. Before: `robust` took 24 GB (all pairs of the hub's one-ring),
// `cubic` 25 s (every 2-ring was the whole polygon), `normal-cycle-ball` work quadratic in the
// corners (every ball was the whole polygon) and the pruning of every region walked the hub's
// 20,000 faces; the reader's orientation check walked them once per edge. The vertices where a
// bound bites are `truncated` (tests/estimators/truncated_test.cpp).
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

//! `curv args` with its address space limited to `mib` MiB (exit 2 "out of memory" beyond it).
int run_in(int mib, const std::string& args, std::string& err) {
  const fs::path e = temp_dir() / "stderr.txt";
  const std::string cmd = "sh -c \"ulimit -v " + std::to_string(mib * 1024) + "; exec '" +
                          curv_exe().string() + "' " + args + "\" >/dev/null 2>'" + e.string() +
                          "' </dev/null";
  const int status = std::system(cmd.c_str());
  err = read_file(e);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

fs::path polygon(int corners) {
  const fs::path p = temp_dir() / ("polygon" + std::to_string(corners) + ".obj");
  std::FILE* f = std::fopen(p.c_str(), "w");
  for (int i = 0; i < corners; ++i) {
    const double t = 2.0 * std::numbers::pi * i / corners;
    std::fprintf(f, "v %.12f %.12f 0\n", std::cos(t), std::sin(t));
  }
  std::fputs("f", f);
  for (int i = 1; i <= corners; ++i) std::fprintf(f, " %d", i);
  std::fputs("\n", f);
  std::fclose(f);
  return p;
}

// 1.5 GiB of address space: the libraries, thread stacks and the mesh fit several times over
// (an ordinary 20,000-vertex mesh needs well under 200 MB resident).
constexpr int kAddressSpaceMiB = 1536;

TEST(HighValence, EveryEstimatorRunsInBoundedMemoryAroundAHub) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: no ulimit -v under it "
                  "(the release suite runs this test)";
#endif
  const fs::path mesh = polygon(20000);
  const fs::path dir = temp_dir();
  for (const char* m :
       {"robust", "robust-edge", "cubic", "rusinkiewicz", "normal-cycle", "normal-cycle-ball"}) {
    std::string err;
    const int rc = run_in(kAddressSpaceMiB,
                          "estimate -q " + shell_quoted(mesh) + " -m " + m + " --csv " +
                              shell_quoted(dir / (std::string(m) + ".csv")),
                          err);
    EXPECT_EQ(rc, 0) << m << ": " << err;
    EXPECT_TRUE(fs::exists(dir / (std::string(m) + ".csv"))) << m;
  }
  std::string err;
  EXPECT_EQ(run_in(kAddressSpaceMiB,
                   "segment -q " + shell_quoted(mesh) + " -o " + shell_quoted(dir / "p.seg"), err),
            0)
      << err;
}

}  // namespace
}  // namespace curv::test
