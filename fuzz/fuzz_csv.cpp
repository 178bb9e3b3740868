// libFuzzer target for one CSV reader of libcurv/include/curv/io/write.h (CURV_FUZZ_TARGET is
// "curvature_csv" or "truth_csv"). These readers take a path, so each input is written to one
// file in a private temporary directory first (under /dev/shm unless TMPDIR is set).
#include "harness_csv.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#ifndef CURV_FUZZ_TARGET
#error "CURV_FUZZ_TARGET must name the target (\"curvature_csv\" or \"truth_csv\")"
#endif

namespace {

std::string g_path;

void remove_dir() {
  std::error_code ec;
  std::filesystem::remove_all(std::filesystem::path(g_path).parent_path(), ec);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // TMPDIR if set, else /dev/shm (a file system in memory: /tmp on an overlay disk costs
  // milliseconds per input), else /tmp.
  const char* tmp = std::getenv("TMPDIR");
  std::string base = tmp != nullptr && *tmp != '\0' ? tmp : "";
  if (base.empty()) base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  std::string dir = base + "/curv-fuzz-XXXXXX";
  if (::mkdtemp(dir.data()) == nullptr) {
    std::perror("curv fuzz: mkdtemp");
    std::abort();
  }
  g_path = dir + "/" + curv::fuzz::file_name_for(CURV_FUZZ_TARGET);
  std::atexit(remove_dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(g_path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) {
      std::perror("curv fuzz: writing the input");
      std::abort();
    }
  }
  constexpr std::string_view target = CURV_FUZZ_TARGET;
  const std::string broken = target == "truth_csv" ? curv::fuzz::check_truth_csv_file(g_path)
                                                   : curv::fuzz::check_curvature_csv_file(g_path);
  if (!broken.empty()) {
    std::fprintf(stderr, "curv fuzz %s: broken guarantee: %s\n", CURV_FUZZ_TARGET, broken.c_str());
    std::abort();
  }
  return 0;
}
