#include "app.h"

#include "curv/core/error.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <exception>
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
