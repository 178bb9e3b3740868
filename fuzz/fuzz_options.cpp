// libFuzzer target for the `curv` command's option parsing: the input is an argument vector,
// words split at NUL or newline bytes, parsed and checked as harness_options.h says (no job runs,
// no file is read or written).
#include "harness_options.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string broken =
      curv::fuzz::check_options_input(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!broken.empty()) {
    std::fprintf(stderr, "curv fuzz options: broken guarantee: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
