// Mutation fuzzing of the readers: the valid files of tests/data/valid, with random byte flips,
// deletions, insertions, truncations and duplications (a fixed seed, so failures reproduce). Every
// input must either read into a surface that keeps the reader's guarantees or throw InputError
// with a one-line message; nothing else (no other exception, crash or hang). Run under
// CURV_SANITIZE=ON for memory errors.
#include "curv/core/error.h"
#include "curv/io/read.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string mutate(std::string data, std::mt19937_64& rng) {
  static const char kBytes[] = "0123456789 \n\r\t-+.eE#nNaif/v\xff\x7f\x80";
  const int count = 1 + static_cast<int>(rng() % 8);
  for (int m = 0; m < count && !data.empty(); ++m) {
    const std::size_t pos = rng() % data.size();
    switch (rng() % 6) {
      case 0: data[pos] = static_cast<char>(rng()); break;
      case 1: data.erase(pos, 1 + rng() % 16); break;
      case 2: data.insert(pos, 1, kBytes[rng() % (sizeof kBytes - 1)]); break;
      case 3: data.resize(pos); break;
      case 4: data.insert(pos, data.substr(rng() % data.size(), rng() % 32)); break;
      default: data[pos] = kBytes[rng() % (sizeof kBytes - 1)]; break;
    }
  }
  return data;
}

}  // namespace

TEST(ReadFuzz, MutatedValidFilesReadOrThrowInputError) {
  std::vector<std::pair<std::string, std::string>> seeds;
  for (const auto& entry :
       std::filesystem::directory_iterator(curv::test::test_data_dir() / "valid")) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    seeds.emplace_back(entry.path().filename().string(), bytes.str());
  }
  ASSERT_FALSE(seeds.empty());
  std::mt19937_64 rng(20070704);
  constexpr int kIterations = 30000;
  curv::ReadOptions options;
  options.memory_limit = std::size_t{1} << 28;  // a bad count must be refused, not allocated
  int read_ok = 0, refused = 0;
  for (int it = 0; it < kIterations; ++it) {
    const auto& [name, original] = seeds[rng() % seeds.size()];
    const std::string data = mutate(original, rng);
    try {
      curv::ReadReport report;
      const curv::Surface s = curv::read_surface_from_memory(name, data, options, &report);
      ++read_ok;
      ASSERT_GT(s.num_vertices(), 0) << name << " iteration " << it;
      ASSERT_EQ(s.face_source.size(), s.faces.size()) << name << " iteration " << it;
      ASSERT_EQ(s.is_mesh(), !s.faces.empty()) << name << " iteration " << it;
      ASSERT_TRUE(s.normals.empty() || s.normals.size() == s.positions.size())
          << name << " iteration " << it;
      for (const auto& f : s.faces)
        for (int k : f) ASSERT_TRUE(k >= 0 && k < s.num_vertices()) << name << " iteration " << it;
      for (const auto& p : s.positions) ASSERT_TRUE(p.allFinite()) << name << " iteration " << it;
      for (const auto& n : s.normals) ASSERT_TRUE(n.allFinite()) << name << " iteration " << it;
    } catch (const curv::InputError& e) {
      ++refused;
      const std::string what = e.what();
      ASSERT_EQ(what.find('\n'), std::string::npos) << what;
      ASSERT_EQ(what.rfind(name, 0), 0u) << "message does not start with the name: " << what;
    }
  }
  // Both outcomes must occur, or the mutations are not exercising the readers.
  EXPECT_GT(read_ok, 100);
  EXPECT_GT(refused, 100);
}
