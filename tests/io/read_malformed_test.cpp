// The malformed corpus (tests/data/malformed): every file must throw InputError with exactly the
// one-line message of expected.tsv ("{file}" stands for the path as given), within 5 s, and every
// file of the folder must be listed.
#include "curv/core/error.h"
#include "curv/io/read.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;

fs::path corpus_dir() { return curv::test::test_data_dir() / "malformed"; }

// expected.tsv: "file<TAB>message" per line; '#' lines and blank lines are comments.
std::map<std::string, std::string> manifest() {
  std::map<std::string, std::string> m;
  std::ifstream in(corpus_dir() / "expected.tsv");
  EXPECT_TRUE(in) << "cannot open expected.tsv";
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const std::size_t tab = line.find('\t');
    EXPECT_NE(tab, std::string::npos) << "expected.tsv:" << n << ": no tab";
    if (tab == std::string::npos) continue;
    const bool inserted = m.emplace(line.substr(0, tab), line.substr(tab + 1)).second;
    EXPECT_TRUE(inserted) << "expected.tsv:" << n << ": file listed twice";
  }
  return m;
}

std::string substitute(std::string message, const std::string& path) {
  const std::string key = "{file}";
  for (std::size_t pos = message.find(key); pos != std::string::npos;
       pos = message.find(key, pos + path.size()))
    message.replace(pos, key.size(), path);
  return message;
}

struct Outcome {
  bool input_error = false;
  std::string what;
};

// Reads `path` on a worker thread; a reader that does not answer within the budget ends the
// test binary (a hang must fail loudly, not block the suite).
Outcome read_with_deadline(const std::string& path, const curv::ReadOptions& options) {
  constexpr auto kBudget = std::chrono::seconds(5);
  auto task = std::make_shared<std::packaged_task<Outcome()>>([path, options]() {
    Outcome o;
    try {
      curv::read_surface(path, options);
      o.what = "(no exception)";
    } catch (const curv::InputError& e) {
      o.input_error = true;
      o.what = e.what();
    } catch (const std::exception& e) {
      o.what = std::string("other exception: ") + e.what();
    }
    return o;
  });
  std::future<Outcome> result = task->get_future();
  std::thread([task]() { (*task)(); }).detach();
  if (result.wait_for(kBudget) != std::future_status::ready) {
    std::fprintf(stderr, "FATAL: reading %s took more than 5 s (hang?)\n", path.c_str());
    std::fflush(stderr);
    std::_Exit(3);
  }
  return result.get();
}

}  // namespace

TEST(ReadMalformed, EveryFileThrowsItsExactMessageQuickly) {
  const auto m = manifest();
  ASSERT_GE(m.size(), 24u);
  for (const auto& [file, expected] : m) {
    const std::string path = (corpus_dir() / file).string();
    ASSERT_TRUE(fs::is_regular_file(path)) << file << " is listed but missing";
    const auto t0 = std::chrono::steady_clock::now();
    const Outcome o = read_with_deadline(path, {});
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(o.input_error) << file << ": " << o.what;
    EXPECT_EQ(o.what, substitute(expected, path)) << file;
    EXPECT_EQ(o.what.find('\n'), std::string::npos) << file << ": message is not one line";
    EXPECT_LT(seconds, 5.0) << file;
  }
}

TEST(ReadMalformed, EveryFileOfTheFolderIsInTheManifest) {
  const auto m = manifest();
  std::set<std::string> listed;
  for (const auto& kv : m) listed.insert(kv.first);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(corpus_dir())) {
    const std::string name = entry.path().filename().string();
    if (name == "expected.tsv" || name == "make_binary.py") continue;
    ++files;
    EXPECT_TRUE(listed.count(name)) << name << " is not in expected.tsv";
  }
  EXPECT_EQ(files, static_cast<int>(m.size()));
}

TEST(ReadMalformed, MessagesNameThePathAsGivenAndMemoryVersionAgrees) {
  // read_surface_from_memory with the file's bytes and the same name gives the same message.
  const auto m = manifest();
  for (const auto& [file, expected] : m) {
    const std::string path = (corpus_dir() / file).string();
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    try {
      curv::read_surface_from_memory("some/dir/" + file, bytes.str());
      ADD_FAILURE() << file << ": no exception";
    } catch (const curv::InputError& e) {
      EXPECT_EQ(std::string(e.what()), substitute(expected, "some/dir/" + file)) << file;
    }
  }
}
