#pragma once
//! \file Shared by the fuzz targets (fuzz/*.cpp) and their regression replay
//! (tests/io/fuzz_regression_test.cpp): every `check_*` function runs one input reader on one
//! input and returns "" when the reader kept its documented guarantees, or a description of the
//! broken guarantee. The fuzz targets abort on a non-empty answer (so libFuzzer saves the input);
//! the test asserts it is empty. Header-only, so both builds compile the very same checks.
#include <string>
#include <string_view>

namespace curv::fuzz {

//! The fuzz targets. Each reads its input as a file called file_name_for(target); the regression
//! corpus of a target lives in fuzz/regressions/<target>/.
inline constexpr std::string_view kSurfaceTargets[] = {
    "off", "obj", "ply_ascii", "ply_binary_le", "ply_binary_be", "stl_ascii", "stl_binary", "xyz"};
inline constexpr std::string_view kSegTarget = "seg";
inline constexpr std::string_view kCsvTargets[] = {"curvature_csv", "truth_csv"};
//! The `curv` command line (harness_options.h; replayed by tests/apps, which links the command).
inline constexpr std::string_view kOptionsTarget = "options";

//! The file name a target gives its input: "fuzz.off", "fuzz.ply" (both PLY targets), "fuzz.stl",
//! "fuzz.seg", "fuzz.csv", ... The readers choose the format by this extension.
inline std::string file_name_for(std::string_view target) {
  const std::size_t cut = target.find('_');
  std::string_view ext = target.substr(0, cut);
  if (target.ends_with("_csv")) ext = "csv";
  return "fuzz." + std::string(ext);
}

//! The guarantee every InputError message keeps: non-empty, starts with "<name>:", one line (no
//! '\n' or '\r'), at most `max_length` bytes; with `printable` also no other control byte (the
//! readers of libcurv/src/curv/io quote tokens, turning control bytes into '?').
inline std::string check_message(const std::string& what, const std::string& name, bool printable,
                                 std::size_t max_length = 512) {
  if (what.rfind(name + ":", 0) != 0) return "message does not start with '" + name + ":': " + what;
  if (what.size() <= name.size() + 2) return "message has no reason: " + what;
  if (what.size() > max_length)
    return "message longer than " + std::to_string(max_length) + " bytes (" +
           std::to_string(what.size()) + ")";
  for (char ch : what) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '\n' || c == '\r') return "message is not one line";
    if (printable && (c < 0x20 || c == 0x7f))
      return "message holds control byte " + std::to_string(static_cast<int>(c));
  }
  return "";
}

}  // namespace curv::fuzz
