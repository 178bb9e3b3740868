// Shared helpers of the readers: messages, number parsing (see parse.h).
#include "curv/io/parse.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace curv::detail {

void Context::fail(std::string_view reason) const {
  std::string msg(name);
  msg += ": ";
  msg += reason;
  throw InputError(msg);
}

void Context::fail_line(long line, std::string_view reason) const {
  std::string msg(name);
  msg += ':';
  msg += std::to_string(line);
  msg += ": ";
  msg += reason;
  throw InputError(msg);
}

void Context::fail_element(std::string_view element, std::uint64_t index,
                           std::string_view reason) const {
  std::string msg(name);
  msg += ": ";
  msg += printable(element);  // a PLY element name: any bytes but blanks
  msg += ' ';
  msg += std::to_string(index);
  msg += ": ";
  msg += reason;
  throw InputError(msg);
}

void Context::require_memory(long line, long double bytes, std::string_view what) const {
  if (bytes <= static_cast<long double>(memory_limit)) return;
  std::string reason(what);
  reason += " would need about ";
  reason += std::to_string(
      static_cast<unsigned long long>(std::min(bytes, static_cast<long double>(UINT64_MAX))));
  reason += " bytes, more than the memory limit of ";
  reason += std::to_string(memory_limit);
  reason += " bytes";
  if (line > 0) fail_line(line, reason);
  fail(reason);
}

std::string printable(std::string_view token) {
  constexpr std::size_t kMax = 24;
  std::string out;
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > kMax) out += "...";
  return out;
}

std::string quote(std::string_view token) { return "'" + printable(token) + "'"; }

bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token[0] == '+') {
    token.remove_prefix(1);
    if (token.empty() || token[0] == '-' || token[0] == '+') return false;
  }
  const char* first = token.data();
  const char* last = first + token.size();
  auto [ptr, ec] = std::from_chars(first, last, out, std::chars_format::general);
  if (ptr != last) return false;
  if (ec == std::errc()) return true;
  if (ec != std::errc::result_out_of_range) return false;
  // Overflow or underflow: the syntax is valid; let strtod give +-HUGE_VAL (inf) or the
  // nearest subnormal / zero.
  const std::string copy(token);
  out = std::strtod(copy.c_str(), nullptr);
  return true;
}

bool parse_int(std::string_view token, long long& out) {
  if (!token.empty() && token[0] == '+') {
    token.remove_prefix(1);
    if (token.empty() || token[0] == '-' || token[0] == '+') return false;
  }
  const char* first = token.data();
  const char* last = first + token.size();
  auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace curv::detail
