#pragma once
//! \file The checks of the segmentation-label reader (curv::segment::parse_seg, the .seg files of
//! the Princeton Segmentation Benchmark) for the fuzz target seg. See harness_common.h.
#include "harness_common.h"

#include "curv/core/error.h"
#include "curv/segment/seg_file.h"

#include <cstddef>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

namespace curv::fuzz {

//! The face count the seg target expects of an input: its number of lines (as the reader counts
//! them: a final newline ends the last line) plus -1, 0 or +1 chosen by the input's size, so that
//! a third of the inputs have the right count and the others exercise both count mismatches.
inline int seg_expected_faces(std::string_view bytes) {
  long long lines = 0;
  for (char c : bytes) lines += c == '\n';
  if (!bytes.empty() && bytes.back() != '\n') ++lines;
  const long long delta = static_cast<long long>(bytes.size() % 3) - 1;
  const long long n = lines + delta;
  return n < 0 ? 0 : static_cast<int>(n);
}

//! Parses `bytes` as "fuzz.seg" for seg_expected_faces(bytes) faces and checks the outcome:
//! exactly that many labels, all >= 0; or an InputError with a one-line message naming the file
//! (no newline or carriage return in it).
inline std::string check_seg_input(const std::string& bytes) {
  const std::string name = file_name_for(kSegTarget);
  const int expected = seg_expected_faces(bytes);
  try {
    const std::vector<int> labels = segment::parse_seg(name, bytes, expected);
    if (labels.size() != static_cast<std::size_t>(expected))
      return "label count differs from the face count";
    for (int l : labels)
      if (l < 0) return "negative label accepted";
    return "";
  } catch (const InputError& e) {
    // One line, naming the file, printable and short (the offending token is shown cut to 40
    // bytes, control bytes as \xNN).
    return check_message(e.what(), name, /*printable=*/true);
  } catch (const std::exception& e) {
    return std::string("unexpected exception (not InputError): ") + e.what();
  } catch (...) {
    return "unexpected non-standard exception";
  }
}

}  // namespace curv::fuzz
