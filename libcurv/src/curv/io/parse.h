#pragma once
//! \file
//! Private to the readers (read.cpp, read_*.cpp): the parsing context, error helpers, number
//! parsing and text scanning shared by the OFF, OBJ, PLY, STL and XYZ parsers. Not installed API
//! (libcurv/src/): nothing outside libcurv/src/curv/io may include it.
#include "curv/core/error.h"
#include "curv/core/fan_triangulation.h"
#include "curv/core/surface.h"
#include "curv/io/read.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace curv::detail {

//! What a format parser hands back to read.cpp.
struct Parsed {
  Surface surface;     //!< positions, faces, face_source, input_face_count, normals
  std::string format;  //!< ReadReport::format
  int polygons = 0;    //!< input faces (polygons and strip triangles)
  int triangulated_polygons = 0;
  int strip_triangles = 0;  //!< ReadReport::strip_triangles
  int strip_glue = 0;       //!< ReadReport::strip_glue
};

//! Everything a parser needs: the bytes, the name for messages, the memory budget.
struct Context {
  std::string_view name;         //!< path as given, used verbatim in messages
  std::string_view data;         //!< the whole file
  std::size_t memory_limit = 0;  //!< bytes (already resolved: never 0 here)
  int threads = 1;               //!< for the parsers that can use several (0: all cores)

  //! Throws "<name>: <reason>".
  [[noreturn]] void fail(std::string_view reason) const;
  //! Throws "<name>:<line>: <reason>" (ascii formats; 1-based line).
  [[noreturn]] void fail_line(long line, std::string_view reason) const;
  //! Throws "<name>: <element> <index>: <reason>" (binary formats; 0-based index).
  [[noreturn]] void fail_element(std::string_view element, std::uint64_t index,
                                 std::string_view reason) const;
  //! Throws (at `line` if > 0) unless `bytes` fits the memory budget.
  void require_memory(long line, long double bytes, std::string_view what) const;
};

//! Bytes the output arrays need per vertex / per triangle (positions, normals, faces,
//! face_source), used for the memory budget.
constexpr std::size_t kBytesPerVertex = sizeof(Vec3);
constexpr std::size_t kBytesPerNormal = sizeof(Vec3);
constexpr std::size_t kBytesPerTriangle = sizeof(Face) + sizeof(int);

//! A token made printable and short for a one-line message: quoted, control bytes as '?',
//! cut after 24 characters.
std::string quote(std::string_view token);
//! The same without the quotes (for names the messages show bare, such as PLY element names).
std::string printable(std::string_view token);

//! Parses the whole token as a decimal floating-point number (a leading '+' is accepted;
//! "nan"/"inf" parse to non-finite values, overflow to +-inf, underflow to 0 or a subnormal).
bool parse_double(std::string_view token, double& out);
//! Parses the whole token as a decimal integer (a leading '+' is accepted).
bool parse_int(std::string_view token, long long& out);

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

//! Splits `rest` at blanks: the next token into `token`, advancing `rest`. False when no token.
inline bool next_token(std::string_view& rest, std::string_view& token) {
  std::size_t i = 0;
  const std::size_t n = rest.size();
  while (i < n && is_blank(rest[i])) ++i;
  if (i == n) {
    rest = {};
    return false;
  }
  std::size_t j = i;
  while (j < n && !is_blank(rest[j])) ++j;
  token = rest.substr(i, j - i);
  rest = rest.substr(j);
  return true;
}

//! Splits `line` into at most `max` tokens stored in `tokens`; returns their number, or max + 1
//! when the line holds more than `max`.
inline std::size_t split_tokens(std::string_view line, std::string_view* tokens, std::size_t max) {
  std::size_t n = 0;
  std::string_view tok;
  while (next_token(line, tok)) {
    if (n == max) return max + 1;
    tokens[n++] = tok;
  }
  return n;
}

//! True if `rest` holds only blanks.
inline bool only_blanks(std::string_view rest) {
  for (char c : rest)
    if (!is_blank(c)) return false;
  return true;
}

//! "1 vertex", "8 vertices".
inline std::string counted(long long n, std::string_view one, std::string_view many) {
  std::string s = std::to_string(n);
  s += ' ';
  s += n == 1 ? one : many;
  return s;
}

//! ASCII case-insensitive equality.
bool iequals(std::string_view a, std::string_view b);

//! Line-by-line reading of a text buffer, counting lines from 1. Lines end at '\n'; a trailing
//! '\r' stays in the line and counts as a blank.
class LineReader {
 public:
  explicit LineReader(std::string_view data, std::size_t start = 0) : data_(data), pos_(start) {}
  //! The next line (without '\n'); false at the end of the data.
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const std::size_t end = data_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? data_.size() : end;
    line = data_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? data_.size() : end + 1;
    ++line_;
    return true;
  }
  //! The next line with a `#` comment removed that is not blank; false at the end.
  bool next_content(std::string_view& line, bool hash_comments = true) {
    while (next(line)) {
      if (hash_comments) {
        const std::size_t h = line.find('#');
        if (h != std::string_view::npos) line = line.substr(0, h);
      }
      if (!only_blanks(line)) return true;
    }
    return false;
  }
  long line() const { return line_; }            //!< number of the last line returned
  std::size_t position() const { return pos_; }  //!< offset of the next line
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  long line_ = 0;
};

//! Length of a UTF-8 byte order mark at the start of `data` (0 or 3).
inline std::size_t bom_length(std::string_view data) {
  return data.size() >= 3 && data.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
}

// The format parsers. Each fills `out` or throws InputError.
void parse_off(const Context& ctx, Parsed& out);
void parse_obj(const Context& ctx, Parsed& out);
void parse_ply(const Context& ctx, Parsed& out);
void parse_stl(const Context& ctx, Parsed& out);
void parse_xyz(const Context& ctx, Parsed& out);

}  // namespace curv::detail
