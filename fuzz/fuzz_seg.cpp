// libFuzzer target for the .seg label reader (curv::segment::parse_seg): the input is the whole
// file, parsed for seg_expected_faces(input) faces (harness_seg.h).
#include "harness_seg.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::string broken = curv::fuzz::check_seg_input(bytes);
  if (!broken.empty()) {
    std::fprintf(stderr, "curv fuzz seg: broken guarantee: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
