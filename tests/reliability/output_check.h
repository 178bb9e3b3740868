#pragma once
// Checks of the files the `curv` command writes: each parses as its format says and holds no
// non-finite number. Every check returns "" when the file is fine, else one line saying what is
// wrong (so a test can print it with the file's name).
#include "support/test_support.h"

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

namespace curv::test {

//! CSV with a header: every row has the header's column count; a field that reads as a number
//! must be finite (strtod also reads "nan" and "inf"). `rows` >= 0: the number of data rows.
std::string check_csv(const std::filesystem::path& p, long rows = -1);
//! PLY (ascii or binary, either byte order) as the suite writes it: header, every element's
//! data to the end of the file, every float/double property finite. `vertices` >= 0: the vertex
//! count; `faces` >= 0: the face count.
std::string check_ply(const std::filesystem::path& p, long vertices = -1, long faces = -1);
//! JSON that parses (nlohmann) and whose numbers are all finite.
std::string check_json(const std::filesystem::path& p);
//! PNG: signature, an IHDR with a non-zero size, chunk CRCs, IEND last.
std::string check_png(const std::filesystem::path& p);
//! SVG or HTML text: the closing tag present, no "nan" or "inf" word anywhere.
std::string check_markup(const std::filesystem::path& p, const std::string& closing_tag);
//! Princeton .seg: one non-negative integer per line, `faces` lines.
std::string check_seg(const std::filesystem::path& p, long faces);
//! The names in `dir` (files and directories, hidden ones included) that are not in `expected`:
//! a temporary file left behind shows here.
std::set<std::string> unexpected_entries(const std::filesystem::path& dir,
                                         const std::set<std::string>& expected);

//! Dispatches on the extension (.csv .ply .json .png .svg .html .seg); `rows` is the row count
//! for CSV and .seg, the vertex count for PLY (-1: unchecked). A directory (a report): each file.
std::string check_output(const std::filesystem::path& p, long rows = -1);

//! Whether this build runs under AddressSanitizer (tests that run many commands on large inputs
//! then keep to the small ones, and say so).
constexpr bool kSanitizedBuild =
#if defined(__SANITIZE_ADDRESS__)
    true;
#else
    false;
#endif

}  // namespace curv::test
