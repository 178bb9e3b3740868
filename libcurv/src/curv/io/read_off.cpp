// OFF reader: [C][N]OFF header (counts on the same line or the next), `#` comments anywhere,
// blank lines, one vertex per line, one face per line with optional colour components.
#include "curv/io/parse.h"

#include "curv/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstring>
#include <string>

namespace curv::detail {

namespace {

// One vertex line, parsed as both the serial and the parallel loop read it: its tokens into vt
// (up to 12), its numbers into v. `fault` says what is wrong (the serial loop words the message
// from it; `token` indexes vt), checked in this order: the count of numbers, each number, the
// coordinates' finiteness, the normal's.
enum class VertexFault { none, count, number, coordinate, normal };
struct VertexLine {
  VertexFault fault = VertexFault::none;
  std::size_t n = 0, token = 0;  //!< tokens found (more than 11: 12); the faulty token
};

VertexLine parse_vertex_line(std::string_view line, bool colours, bool normals,
                             std::string_view* vt, double* v) {
  const std::size_t want = 3 + (normals ? 3 : 0);
  VertexLine r;
  r.n = split_tokens(line, vt, 11);
  const bool count_ok = colours ? (r.n == want + 3 || r.n == want + 4) : r.n == want;
  auto fail = [&](VertexFault f, std::size_t k) {
    r.fault = f;
    r.token = k;
    return r;
  };
  if (!count_ok) return fail(VertexFault::count, 0);
  for (std::size_t k = 0; k < r.n; ++k)
    if (!parse_double(vt[k], v[k])) return fail(VertexFault::number, k);
  for (std::size_t k = 0; k < want; ++k)
    if (!std::isfinite(v[k])) return fail(k < 3 ? VertexFault::coordinate : VertexFault::normal, k);
  return r;
}

// One face line, as both loops read it: its vertex indices into `corners`. `fault` says what is
// wrong, in the order the line is read: the corner count (`tok`), too few corners (`n`), a
// missing (`k` listed) or bad index (`tok`, `index`), a bad or fifth colour component (`tok`).
enum class FaceFault {
  none,
  count,
  too_few,
  missing,
  index,
  negative,
  out_of_range,
  colour,
  colours
};
struct FaceLine {
  FaceFault fault = FaceFault::none;
  long long n = 0, k = 0, index = 0;
  std::string_view tok;
};

FaceLine parse_face_line(std::string_view line, long long nv, std::vector<int>& corners) {
  FaceLine r;
  auto fail = [&](FaceFault f) {
    r.fault = f;
    return r;
  };
  std::string_view rest = line;
  next_token(rest, r.tok);
  if (!parse_int(r.tok, r.n)) return fail(FaceFault::count);
  if (r.n < 3) return fail(FaceFault::too_few);
  corners.clear();
  for (r.k = 0; r.k < r.n; ++r.k) {
    if (!next_token(rest, r.tok)) return fail(FaceFault::missing);
    if (!parse_int(r.tok, r.index)) return fail(FaceFault::index);
    if (r.index < 0) return fail(FaceFault::negative);
    if (r.index >= nv) return fail(FaceFault::out_of_range);
    corners.push_back(static_cast<int>(r.index));
  }
  // Optional colour: at most 4 numbers.
  int extra = 0;
  while (next_token(rest, r.tok)) {
    double c = 0;
    if (!parse_double(r.tok, c)) return fail(FaceFault::colour);
    if (++extra > 4) return fail(FaceFault::colours);
  }
  return r;
}

// Bodies smaller than this are parsed serially.
constexpr std::size_t kParallelAtLeast = std::size_t{4} << 20;

// The vertex and face lines of an OFF body (`body`: from the first line after the counts) parsed
// on several threads, for the common case: exactly nv + nf content lines, every face a triangle,
// nothing wrong. Chunks of whole lines first count their content lines (LineReader::next_content,
// as the serial loop reads them), which gives each chunk the index of its first line; then each
// chunk parses its lines as the serial loop does, into their places. Returns false, with `s`
// emptied, at anything else (a polygon, a wrong count, any error): the serial loop then reads the
// body again, and so reports what it reports. The values are the same either way: each line is
// parsed by the same functions.
bool parse_off_body_parallel(const Context& ctx, std::string_view body, long long nv, long long nf,
                             bool colours, bool normals, std::size_t cap_v, std::size_t cap_f,
                             Surface& s) {
  const int threads = resolve_threads(ctx.threads);
  if (threads < 2 || body.size() < kParallelAtLeast) return false;
  if (static_cast<std::size_t>(nv) > cap_v || static_cast<std::size_t>(nf) > cap_f) return false;
  const int nchunks = 8 * threads;
  std::vector<std::size_t> start(nchunks + 1, body.size());
  start[0] = 0;
  for (int c = 1; c < nchunks; ++c) {
    const std::size_t from = std::max(start[c - 1], body.size() / nchunks * c);
    const std::size_t nl = body.find('\n', from);
    start[c] = nl == std::string_view::npos ? body.size() : nl + 1;
  }
  auto chunk = [&](int c) { return body.substr(start[c], start[c + 1] - start[c]); };

  // A line is content (LineReader::next_content) when its first non-blank byte is neither '#' nor
  // its end: counted with one search per line.
  std::vector<long long> first(nchunks + 1, 0);
  parallel_for(nchunks, threads, 1, [&](int begin, int end) {
    for (int c = begin; c < end; ++c) {
      const std::string_view text = chunk(c);
      const char* p = text.data();
      const char* const stop = p + text.size();
      long long n = 0;
      while (p < stop) {
        while (p < stop && is_blank(*p)) ++p;
        if (p < stop && *p != '\n' && *p != '#') ++n;
        const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(stop - p));
        p = nl == nullptr ? stop : static_cast<const char*>(nl) + 1;
      }
      first[c + 1] = n;
    }
  });
  for (int c = 0; c < nchunks; ++c) first[c + 1] += first[c];
  if (first[nchunks] != nv + nf) return false;

  s.positions.resize(static_cast<std::size_t>(nv));
  if (normals) s.normals.resize(static_cast<std::size_t>(nv));
  s.faces.resize(static_cast<std::size_t>(nf));
  s.face_source.resize(static_cast<std::size_t>(nf));
  std::atomic<bool> ok{true};
  parallel_for(nchunks, threads, 1, [&](int begin, int end) {
    std::vector<int> corners;
    for (int c = begin; c < end && ok.load(std::memory_order_relaxed); ++c) {
      LineReader lines(chunk(c));
      std::string_view line;
      std::string_view vt[12];
      for (long long i = first[c]; lines.next_content(line); ++i) {
        if (i < nv) {
          double v[11];
          if (parse_vertex_line(line, colours, normals, vt, v).fault != VertexFault::none)
            return ok.store(false);
          s.positions[i] = Vec3(v[0], v[1], v[2]);
          if (normals) s.normals[i] = Vec3(v[3], v[4], v[5]);
        } else {
          const long long f = i - nv;
          if (parse_face_line(line, nv, corners).fault != FaceFault::none || corners.size() != 3)
            return ok.store(false);
          s.faces[f] = {corners[0], corners[1], corners[2]};
          s.face_source[f] = static_cast<int>(f);
        }
      }
    }
  });
  if (!ok) {
    s.positions.clear();
    s.normals.clear();
    s.faces.clear();
    s.face_source.clear();
    return false;
  }
  return true;
}

}  // namespace

void parse_off(const Context& ctx, Parsed& out) {
  LineReader lines(ctx.data, bom_length(ctx.data));
  std::string_view line, rest, tok;
  if (!lines.next_content(line)) ctx.fail("no OFF header (the file holds only comments or blanks)");

  // Header keyword: [C][N]OFF.
  rest = line;
  next_token(rest, tok);
  std::string_view kw = tok;
  bool colours = false, normals = false;
  if (!kw.empty() && kw[0] == 'C') {
    colours = true;
    kw.remove_prefix(1);
  }
  if (!kw.empty() && kw[0] == 'N') {
    normals = true;
    kw.remove_prefix(1);
  }
  if (kw != "OFF") {
    if (tok.size() >= 3 && tok.substr(tok.size() - 3) == "OFF")
      ctx.fail_line(lines.line(), "unsupported OFF variant " + quote(tok) +
                                      " (OFF, COFF, NOFF and CNOFF are read)");
    ctx.fail_line(lines.line(), "not an OFF file (expected 'OFF', found " + quote(tok) + ")");
  }
  std::string_view after_kw = rest;
  if (next_token(after_kw, tok) && tok == "BINARY")
    ctx.fail_line(lines.line(), "binary OFF is not supported");
  out.format = "off";

  // Counts: "nv nf [ne]", on the header line or the next content line.
  if (only_blanks(rest)) {
    if (!lines.next_content(rest)) ctx.fail_line(lines.line(), "file ends before the OFF counts");
  }
  const long counts_line = lines.line();
  std::string_view ct[4];
  const std::size_t nct = split_tokens(rest, ct, 3);
  if (nct < 2 || nct > 3)
    ctx.fail_line(counts_line, "expected the counts 'vertices faces [edges]'");
  long long nv = 0, nf = 0, ne = 0;
  if (!parse_int(ct[0], nv) || nv < 0)
    ctx.fail_line(counts_line, "bad vertex count " + quote(ct[0]));
  if (!parse_int(ct[1], nf) || nf < 0) ctx.fail_line(counts_line, "bad face count " + quote(ct[1]));
  if (nct == 3 && (!parse_int(ct[2], ne) || ne < 0))
    ctx.fail_line(counts_line, "bad edge count " + quote(ct[2]));

  if (nv > INT_MAX) ctx.fail_line(counts_line, "too many vertices (" + std::to_string(nv) + ")");
  if (nf > INT_MAX) ctx.fail_line(counts_line, "too many faces (" + std::to_string(nf) + ")");
  if (nv == 0) ctx.fail("no vertices");
  // The counts are only trusted as far as the rest of the file can hold them (a vertex needs at
  // least 6 bytes, "0 0 0\n", a face 8): reservations and the memory budget use the smaller
  // number, and a file that is too short then fails where it ends, with its line.
  const long long room = static_cast<long long>(lines.remaining()) + 1;
  const long long cap_v = std::min(nv, room / 6), cap_f = std::min(nf, room / 8);
  ctx.require_memory(
      counts_line,
      static_cast<long double>(cap_v) * (kBytesPerVertex + (normals ? kBytesPerNormal : 0)) +
          static_cast<long double>(cap_f) * kBytesPerTriangle,
      "declared " + counted(nv, "vertex", "vertices") + " and " + counted(nf, "face", "faces"));

  Surface& s = out.surface;
  s.positions.reserve(static_cast<std::size_t>(cap_v));
  if (normals) s.normals.reserve(static_cast<std::size_t>(cap_v));
  s.faces.reserve(static_cast<std::size_t>(cap_f));
  s.face_source.reserve(static_cast<std::size_t>(cap_f));

  if (parse_off_body_parallel(ctx, ctx.data.substr(lines.position()), nv, nf, colours, normals,
                              static_cast<std::size_t>(cap_v), static_cast<std::size_t>(cap_f),
                              s)) {
    out.polygons = static_cast<int>(nf);
    s.input_face_count = out.polygons;
    return;
  }

  // Vertices.
  const std::size_t want = 3 + (normals ? 3 : 0);
  const std::string expected =
      colours ? std::to_string(want + 3) + " or " + std::to_string(want + 4) : std::to_string(want);
  std::string_view vt[12];
  for (long long i = 0; i < nv; ++i) {
    if (!lines.next_content(line))
      ctx.fail_line(lines.line(), "file ends after " + std::to_string(i) + " of " +
                                      counted(nv, "vertex", "vertices"));
    double v[11];
    const VertexLine r = parse_vertex_line(line, colours, normals, vt, v);
    switch (r.fault) {
      case VertexFault::none: break;
      case VertexFault::count:
        ctx.fail_line(lines.line(), "expected " + expected + " numbers for vertex " +
                                        std::to_string(i) + ", found " +
                                        (r.n > 11 ? std::string("more") : std::to_string(r.n)));
      case VertexFault::number:
        ctx.fail_line(lines.line(), "expected a number, found " + quote(vt[r.token]));
      case VertexFault::coordinate:
        ctx.fail_line(lines.line(), "non-finite coordinate " + quote(vt[r.token]));
      case VertexFault::normal:
        ctx.fail_line(lines.line(), "non-finite normal " + quote(vt[r.token]));
    }
    s.positions.emplace_back(v[0], v[1], v[2]);
    if (normals) s.normals.emplace_back(v[3], v[4], v[5]);
  }

  // Faces.
  std::vector<int> corners;
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next_content(line))
      ctx.fail_line(lines.line(),
                    "file ends after " + std::to_string(f) + " of " + counted(nf, "face", "faces"));
    const FaceLine r = parse_face_line(line, nv, corners);
    switch (r.fault) {
      case FaceFault::none: break;
      case FaceFault::count:
        ctx.fail_line(lines.line(), "expected the number of vertices of face " + std::to_string(f) +
                                        ", found " + quote(r.tok));
      case FaceFault::too_few:
        ctx.fail_line(lines.line(),
                      "face with " + counted(r.n, "vertex", "vertices") + " (at least 3 needed)");
      case FaceFault::missing:
        ctx.fail_line(lines.line(), "face declares " + counted(r.n, "vertex", "vertices") +
                                        " but lists " + std::to_string(r.k));
      case FaceFault::index:
        ctx.fail_line(lines.line(), "expected a vertex index, found " + quote(r.tok));
      case FaceFault::negative:
        ctx.fail_line(lines.line(), "negative vertex index " + std::to_string(r.index));
      case FaceFault::out_of_range:
        ctx.fail_line(lines.line(), "vertex index " + std::to_string(r.index) + " out of range (" +
                                        counted(nv, "vertex", "vertices") + ")");
      case FaceFault::colour:
        ctx.fail_line(lines.line(), "unexpected " + quote(r.tok) + " after the face's indices");
      case FaceFault::colours:
        ctx.fail_line(lines.line(), "more than 4 colour components after the face's indices");
    }
    if (s.faces.size() + corners.size() - 2 > static_cast<std::size_t>(INT_MAX))
      ctx.fail_line(lines.line(), "too many triangles");
    add_polygon(s, corners.data(), corners.size(), static_cast<int>(f));
    ++out.polygons;
    if (r.n > 3) ++out.triangulated_polygons;
  }
  if (lines.next_content(line))
    ctx.fail_line(lines.line(),
                  "unexpected data after the last of " + counted(nf, "face", "faces"));
  s.input_face_count = out.polygons;
}

}  // namespace curv::detail
