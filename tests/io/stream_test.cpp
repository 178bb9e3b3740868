// Inputs without a size (pipes, devices): what the stream shows first decides whether more is
// read. A link to /dev/zero was read up to the memory limit (4 GB in 7 s and on) before the
// parser saw that it is no mesh; now its first bytes refuse it: a PLY without its magic, a text
// format with a NUL byte, a binary STL by its declared count. A real file through a FIFO reads as
// the file does.
#include "support/test_support.h"

#include "curv/core/error.h"
#include "curv/io/read.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

//! The message of reading `path` (with a 256 MiB limit, so a regression fails fast), or "".
std::string read_error(const fs::path& path) {
  ReadOptions o;
  o.memory_limit = std::size_t{256} << 20;
  try {
    read_surface(path.string(), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Streams, EndlessZerosAreRefusedByTheirFirstBytes) {
  const fs::path dir = temp_dir();
  const struct {
    const char* ext;
    const char* message;
  } cases[] = {{"ply", "not a PLY file"},
               {"off", "NUL byte"},
               {"obj", "NUL byte"},
               {"xyz", "NUL byte"},
               {"stl", "no triangles"}};  // 80 zero bytes, then a count of 0
  for (const auto& c : cases) {
    const fs::path link = dir / (std::string("zero.") + c.ext);
    fs::create_symlink("/dev/zero", link);
    const std::string err = read_error(link);
    EXPECT_NE(err.find(c.message), std::string::npos) << c.ext << ": " << err;
    EXPECT_EQ(err.find("memory limit"), std::string::npos) << c.ext << ": read to the limit";
  }
}

TEST(Streams, AFileThroughAFifoReadsAsTheFile) {
  const fs::path src = fs::path(CURV_SOURCE_DIR) / "examples" / "fandisk.off";
  const fs::path fifo = temp_dir() / "pipe.off";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    out << std::ifstream(src, std::ios::binary).rdbuf();
  });
  const Surface piped = read_surface(fifo.string());
  writer.join();
  const Surface file = read_surface(src.string());
  EXPECT_EQ(piped.positions, file.positions);
  EXPECT_EQ(piped.faces, file.faces);
}

}  // namespace
}  // namespace curv::test
