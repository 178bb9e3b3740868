// libFuzzer target for one mesh / point-cloud reader: the input is the whole file, read as
// file_name_for(CURV_FUZZ_TARGET) ("fuzz.off", "fuzz.ply", ...). CMake builds this file once per
// surface target (off, obj, ply_ascii, ply_binary_le, ply_binary_be, stl_ascii, stl_binary, xyz);
// the targets of one reader differ by their seed corpus and dictionary.
#include "harness_surface.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#ifndef CURV_FUZZ_TARGET
#error "CURV_FUZZ_TARGET must name the target (\"off\", \"ply_ascii\", ...)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string name = curv::fuzz::file_name_for(CURV_FUZZ_TARGET);
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::string broken = curv::fuzz::check_surface_input(name, bytes);
  if (!broken.empty()) {
    std::fprintf(stderr, "curv fuzz %s: broken guarantee: %s\n", CURV_FUZZ_TARGET, broken.c_str());
    std::abort();
  }
  return 0;
}
