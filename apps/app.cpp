#include "app.h"

#include "curv/core/error.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>

namespace curv::app {

void info(const Globals& g, const std::string& line) {
  if (!g.quiet) std::cerr << line << "\n";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Progress::Progress(const Globals& g, std::string label)
    : quiet_(g.quiet),
      label_(std::move(label)),
      tty_(::isatty(2) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() {
  if (printed_ && tty_) std::fprintf(stderr, "\r%s: done      \n", label_.c_str());
}

void Progress::operator()(double fraction) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  // A terminal gets a live percentage; a log (non-tty stderr) a line every 10% at most.
  const auto gap = tty_ ? std::chrono::milliseconds(500) : std::chrono::milliseconds(3000);
  if (now - start_ < std::chrono::seconds(1) || now - last_ < gap) return;
  if (!tty_ && printed_ && fraction < last_fraction_ + 0.1) return;
  last_ = now;
  last_fraction_ = fraction;
  printed_ = true;
  std::fprintf(stderr, tty_ ? "\r%s: %3.0f%%" : "%s: %3.0f%%\n", label_.c_str(), 100.0 * fraction);
  std::fflush(stderr);
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',') {
      if (cur.empty()) throw UsageError("empty item in list '" + s + "'");
      out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  return out;
}

std::vector<double> parse_numbers(const std::string& s, const char* what) {
  std::vector<double> out;
  for (const std::string& part : split_list(s)) {
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || !std::isfinite(v))
      throw UsageError(std::string(what) + ": '" + part + "' is not a finite number");
    out.push_back(v);
  }
  return out;
}

void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, std::string>> seen;  // (flag, resolved path)
  for (const auto& [flag, path] : outputs) {
    if (path.empty()) continue;
    std::error_code ec;
    std::string resolved = path == "-" ? path : fs::weakly_canonical(path, ec).string();
    if (ec) resolved = path;
    for (const auto& [other, p] : seen)
      if (p == resolved)
        throw UsageError(other + " and " + flag + " name the same file (" + path +
                         "): give each output its own");
    seen.emplace_back(flag, resolved);
  }
}

void add_keep_orientation(CLI::App& sub, bool& keep) {
  sub.add_flag("--keep-orientation", keep,
               "Keep the faces' winding and a cloud's normals as read (default: where adjacent "
               "faces disagree, orient each edge-connected component consistently, a closed one "
               "outward; reverse the given normals of a cloud that point against their "
               "neighbours')");
}

const CLI::Validator& finite_positive() {
  static const CLI::Validator v(
      [](std::string& s) -> std::string {
        double x = 0.0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
        if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(x) || !(x > 0))
          return "expected a finite number > 0, not '" + s + "'";
        return {};
      },
      "POSITIVE");
  return v;
}

std::vector<int> parse_integers(const std::string& s, const char* what, long lo, long hi) {
  std::vector<int> out;
  for (const std::string& part : split_list(s)) {
    long v = 0;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), v);
    if (r.ec != std::errc() || r.ptr != part.data() + part.size() || v < lo || v > hi)
      throw UsageError(std::string(what) + ": '" + part + "' is not an integer in [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

Size parse_size(const std::string& s, const char* what, int lo, int hi, const char* example) {
  const size_t x = s.find_first_of("xX");
  const auto num = [&](const std::string& t) {
    size_t used = 0;
    long v = -1;
    try {
      v = std::stol(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || t.empty() || v < lo || v > hi)
      throw UsageError(std::string(what) + ": expected WxH with " + std::to_string(lo) +
                       " <= W, H <= " + std::to_string(hi) + ", got '" + s + "'");
    return static_cast<int>(v);
  };
  if (x == std::string::npos)
    throw UsageError(std::string(what) + ": expected WxH (e.g. " + example + "), got '" + s + "'");
  Size size;
  size.width = num(s.substr(0, x));
  size.height = num(s.substr(x + 1));
  return size;
}

}  // namespace curv::app
