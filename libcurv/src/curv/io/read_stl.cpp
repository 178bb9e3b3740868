// STL reader, binary and ascii. A binary file is recognised by its size (84 + 50 x the declared
// triangle count), whatever its first bytes say: binary headers often start with "solid". The
// triangle soup is welded by exact position equality, vertices numbered in order of first
// appearance.
#include "curv/io/parse.h"

#include <bit>
#include <climits>
#include <cmath>
#include <cstring>
#include <string>

namespace curv::detail {

namespace {

// Exact-position welding: an open-addressing hash table over the float bit patterns (with -0
// folded onto +0, since -0 == +0 is the same position).
class Welder {
 public:
  explicit Welder(std::size_t expected_vertices) {
    std::size_t cap = 16;
    while (cap < 2 * expected_vertices) cap *= 2;
    slots_.assign(cap, -1);
    mask_ = cap - 1;
  }
  //! Index of the vertex at (x, y, z), appending it to `positions` if new.
  int weld(std::vector<Vec3>& positions, double x, double y, double z) {
    x += 0.0, y += 0.0, z += 0.0;  // -0 -> +0
    const Vec3 p(x, y, z);
    std::size_t i = hash(p) & mask_;
    while (slots_[i] >= 0) {
      if (positions[slots_[i]] == p) return slots_[i];
      i = (i + 1) & mask_;
    }
    const int idx = static_cast<int>(positions.size());
    slots_[i] = idx;
    positions.push_back(p);
    if (2 * positions.size() > slots_.size()) grow(positions);
    return idx;
  }

 private:
  static std::size_t hash(const Vec3& p) {
    std::uint64_t h = std::bit_cast<std::uint64_t>(p.x()) * 0x9E3779B97F4A7C15ull;
    h ^= std::bit_cast<std::uint64_t>(p.y()) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= std::bit_cast<std::uint64_t>(p.z()) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    // splitmix64 finaliser: every input bit reaches the low bits the mask keeps.
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 31;
    return static_cast<std::size_t>(h);
  }
  void grow(const std::vector<Vec3>& positions) {
    std::vector<int> old = std::move(slots_);
    slots_.assign(old.size() * 2, -1);
    mask_ = slots_.size() - 1;
    for (int idx : old) {
      if (idx < 0) continue;
      const Vec3& p = positions[idx];
      std::size_t i = hash(p) & mask_;
      while (slots_[i] >= 0) i = (i + 1) & mask_;
      slots_[i] = idx;
    }
  }
  std::vector<int> slots_;
  std::size_t mask_ = 0;
};

bool starts_with_solid(std::string_view d) {
  std::size_t i = 0;
  while (i < d.size() && (is_blank(d[i]) || d[i] == '\n')) ++i;
  return d.substr(i, 5) == "solid" && (i + 5 == d.size() || is_blank(d[i + 5]) || d[i + 5] == '\n');
}

void parse_binary(const Context& ctx, std::uint64_t n, Parsed& out) {
  out.format = "stl-binary";
  if (n == 0) ctx.fail("no triangles");
  if (n > static_cast<std::uint64_t>(INT_MAX) / 3) ctx.fail("too many triangles");
  ctx.require_memory(0, static_cast<long double>(n) * (kBytesPerTriangle + 3 * kBytesPerVertex),
                     "declared " + counted(static_cast<long long>(n), "triangle", "triangles"));
  Surface& s = out.surface;
  s.faces.reserve(n);
  s.face_source.reserve(n);
  Welder welder(n / 2);
  const auto* p = reinterpret_cast<const unsigned char*>(ctx.data.data()) + 84;
  const bool swap = std::endian::native == std::endian::big;
  for (std::uint64_t t = 0; t < n; ++t, p += 50) {
    Face f;
    for (int k = 0; k < 3; ++k) {
      double c[3];
      for (int j = 0; j < 3; ++j) {
        std::uint32_t u;
        std::memcpy(&u, p + 12 + 12 * k + 4 * j, 4);
        if (swap) u = __builtin_bswap32(u);
        c[j] = static_cast<double>(std::bit_cast<float>(u));
        if (!std::isfinite(c[j])) ctx.fail_element("triangle", t, "non-finite coordinate");
      }
      f[k] = welder.weld(s.positions, c[0], c[1], c[2]);
    }
    s.faces.push_back(f);
    s.face_source.push_back(static_cast<int>(t));
  }
  out.polygons = static_cast<int>(n);
}

// Whitespace-separated tokens over the whole text, with line numbers.
class Tokens {
 public:
  explicit Tokens(std::string_view d) : d_(d) {}
  bool next(std::string_view& tok) {
    while (pos_ < d_.size() && (is_blank(d_[pos_]) || d_[pos_] == '\n')) {
      if (d_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == d_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < d_.size() && !is_blank(d_[pos_]) && d_[pos_] != '\n') ++pos_;
    tok = d_.substr(start, pos_ - start);
    return true;
  }
  //! Skips the rest of the current line.
  void skip_line() {
    while (pos_ < d_.size() && d_[pos_] != '\n') ++pos_;
  }
  long line() const { return line_; }

 private:
  std::string_view d_;
  std::size_t pos_ = 0;
  long line_ = 1;
};

void parse_ascii(const Context& ctx, Parsed& out) {
  out.format = "stl-ascii";
  // At least ~ 60 bytes per facet ("facet normal 0 0 0 outer loop vertex 0 0 0 ..."): bounds the
  // output before anything is read.
  const long double max_tris = static_cast<long double>(ctx.data.size()) / 60.0L;
  ctx.require_memory(0, max_tris * (kBytesPerTriangle + 3 * kBytesPerVertex),
                     "the file's triangles");
  Surface& s = out.surface;
  Welder welder(static_cast<std::size_t>(max_tris / 4));
  Tokens in(ctx.data.substr(bom_length(ctx.data)));
  std::string_view tok;
  auto expect = [&](const char* kw) {
    if (!in.next(tok))
      ctx.fail_line(in.line(), std::string("file ends where '") + kw + "' was expected");
    if (!iequals(tok, kw))
      ctx.fail_line(in.line(), std::string("expected '") + kw + "', found " + quote(tok));
  };
  auto number = [&](bool coordinate) {
    if (!in.next(tok)) ctx.fail_line(in.line(), "file ends where a number was expected");
    double x = 0;
    if (!parse_double(tok, x)) ctx.fail_line(in.line(), "expected a number, found " + quote(tok));
    if (coordinate && !std::isfinite(x))
      ctx.fail_line(in.line(), "non-finite coordinate " + quote(tok));
    return x;
  };
  int solids = 0;
  while (in.next(tok)) {
    if (!iequals(tok, "solid"))
      ctx.fail_line(in.line(), (solids == 0 ? "expected 'solid', found "
                                            : "expected 'solid' or the end of the file, found ") +
                                   quote(tok));
    ++solids;
    in.skip_line();  // the solid's name
    for (;;) {
      if (!in.next(tok)) ctx.fail_line(in.line(), "file ends inside a solid (no 'endsolid')");
      if (iequals(tok, "endsolid")) {
        in.skip_line();
        break;
      }
      if (!iequals(tok, "facet"))
        ctx.fail_line(in.line(), "expected 'facet' or 'endsolid', found " + quote(tok));
      expect("normal");
      for (int j = 0; j < 3; ++j) number(false);
      expect("outer");
      expect("loop");
      Face f;
      for (int k = 0; k < 3; ++k) {
        expect("vertex");
        const double x = number(true), y = number(true), z = number(true);
        f[k] = welder.weld(s.positions, x, y, z);
      }
      expect("endloop");
      expect("endfacet");
      if (s.faces.size() == static_cast<std::size_t>(INT_MAX / 3))
        ctx.fail_line(in.line(), "too many triangles");
      s.face_source.push_back(static_cast<int>(s.faces.size()));
      s.faces.push_back(f);
    }
  }
  if (solids == 0) ctx.fail("no 'solid' in the file");
  if (s.faces.empty()) ctx.fail("no triangles");
  out.polygons = static_cast<int>(s.faces.size());
}

}  // namespace

void parse_stl(const Context& ctx, Parsed& out) {
  const std::string_view d = ctx.data;
  std::uint64_t n = 0;
  bool binary_size = false;
  if (d.size() >= 84) {
    std::uint32_t u;
    std::memcpy(&u, d.data() + 80, 4);
    if (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
    n = u;
    binary_size = 84 + 50 * n == d.size();
  }
  if (binary_size) {
    parse_binary(ctx, n, out);
  } else if (starts_with_solid(d) && std::memchr(d.data(), 0, d.size()) == nullptr) {
    parse_ascii(ctx, out);
  } else if (d.size() < 84) {
    ctx.fail("not an STL file: too short for a binary STL (" + std::to_string(d.size()) +
             " bytes) and not ascii ('solid ...')");
  } else {
    ctx.fail("binary STL declares " + counted(static_cast<long long>(n), "triangle", "triangles") +
             " (" + std::to_string(84 + 50 * n) + " bytes) but the file has " +
             std::to_string(d.size()) + " bytes");
  }
  out.surface.input_face_count = out.polygons;
}

}  // namespace curv::detail
