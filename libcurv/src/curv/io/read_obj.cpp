// OBJ reader: v, vn, vt, f (v, v/vt, v//vn, v/vt/vn corners, 1-based or negative relative
// indices, polygons); every other statement is ignored. Indices must refer to elements defined
// earlier in the file.
#include "curv/io/parse.h"

#include <array>
#include <climits>
#include <cmath>
#include <cstdio>
#include <string>

namespace curv::detail {

namespace {

struct Counts {
  std::size_t v = 0, vn = 0, f = 0;
  long binary_line = 0;  // first line holding a control byte (not text), or 0
  unsigned binary_byte = 0;
};

// Counts the lines starting with "v ", "vn " and "f " (for reservation and the memory budget)
// and finds the first control byte: OBJ ignores unknown statements, so binary data would
// otherwise pass as an empty file.
Counts prescan(std::string_view data) {
  Counts c;
  long line = 1;
  for (char ch : data) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if (u == '\n')
      ++line;
    else if ((u < 0x20 && u != '\t' && u != '\r' && u != '\v' && u != '\f') || u == 0x7f) {
      c.binary_line = line;
      c.binary_byte = u;
      return c;
    }
  }
  std::size_t pos = 0;
  while (pos < data.size()) {
    std::size_t i = pos;
    while (i < data.size() && (data[i] == ' ' || data[i] == '\t')) ++i;
    if (i + 1 < data.size()) {
      const char a = data[i], b = data[i + 1];
      if (a == 'v' && is_blank(b))
        ++c.v;
      else if (a == 'v' && b == 'n' && i + 2 < data.size() && is_blank(data[i + 2]))
        ++c.vn;
      else if (a == 'f' && is_blank(b))
        ++c.f;
    }
    const std::size_t nl = data.find('\n', i);
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  return c;
}

// Resolves an OBJ index (1-based, or negative relative to the `defined` elements so far) to a
// 0-based one, or throws naming `what` ("vertex", "normal", "texture").
int resolve(const Context& ctx, long line, std::string_view token, std::size_t defined,
            const char* what) {
  long long idx = 0;
  if (!parse_int(token, idx))
    ctx.fail_line(line, std::string("expected a ") + what + " index, found " + quote(token));
  if (idx == 0)
    ctx.fail_line(line, std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
  const long long n = static_cast<long long>(defined);
  const long long r = idx > 0 ? idx - 1 : n + idx;
  if (r < 0 || r >= n)
    ctx.fail_line(line, std::string(what) + " index " + std::to_string(idx) + " out of range (" +
                            std::to_string(n) + " defined so far)");
  return static_cast<int>(r);
}

// Normals become per-vertex normals when the file's corners give each vertex one normal:
// either the corners pair vertex i with normal i (and there are as many normals as vertices),
// or every corner names a normal, all corners of a vertex name the same value and every vertex
// is referenced. Otherwise the normals are per corner (split at creases): not read.
void adopt_vertex_normals(Surface& s, std::vector<Vec3>& vn,
                          const std::vector<std::array<int, 3>>& face_vn) {
  bool identity = vn.size() == s.positions.size();
  bool complete = true;
  for (std::size_t t = 0; t < s.faces.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (face_vn[t][k] < 0) complete = false;
      if (face_vn[t][k] != s.faces[t][k]) identity = false;
    }
  if (identity) {
    s.normals = std::move(vn);
  } else if (complete) {
    std::vector<int> of(s.positions.size(), -1);
    bool ok = true;
    for (std::size_t t = 0; t < s.faces.size() && ok; ++t)
      for (int k = 0; k < 3 && ok; ++k) {
        int& slot = of[s.faces[t][k]];
        const int n = face_vn[t][k];
        if (slot < 0)
          slot = n;
        else if (slot != n && vn[slot] != vn[n])
          ok = false;
      }
    for (std::size_t v = 0; v < of.size() && ok; ++v)
      if (of[v] < 0) ok = false;
    if (ok) {
      s.normals.resize(s.positions.size());
      for (std::size_t v = 0; v < of.size(); ++v) s.normals[v] = vn[of[v]];
    }
  }
}

}  // namespace

void parse_obj(const Context& ctx, Parsed& out) {
  out.format = "obj";
  const Counts pre = prescan(ctx.data);
  if (pre.binary_line > 0) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", pre.binary_byte);
    ctx.fail_line(pre.binary_line, std::string("not a text file (control byte ") + hex + ")");
  }
  if (pre.v > static_cast<std::size_t>(INT_MAX)) ctx.fail("too many vertices");
  ctx.require_memory(0,
                     static_cast<long double>(pre.v) * kBytesPerVertex +
                         static_cast<long double>(pre.vn) * kBytesPerNormal +
                         static_cast<long double>(pre.f) * kBytesPerTriangle,
                     "the file's " + counted(static_cast<long long>(pre.v), "vertex", "vertices") +
                         " and " + counted(static_cast<long long>(pre.f), "face", "faces"));
  Surface& s = out.surface;
  s.positions.reserve(pre.v);
  s.faces.reserve(pre.f);
  s.face_source.reserve(pre.f);
  std::vector<Vec3> vn;
  vn.reserve(pre.vn);
  std::size_t vt_count = 0;

  // Normal index of every triangle corner (-1: none), kept only once a corner names a normal.
  std::vector<std::array<int, 3>> face_vn;
  bool any_vn = false;

  LineReader lines(ctx.data, bom_length(ctx.data));
  std::string_view line, rest, tok;
  std::string_view vals[8];
  std::vector<int> corners, corner_vn;
  while (lines.next_content(line)) {
    rest = line;
    next_token(rest, tok);
    const long ln = lines.line();
    if (tok == "v") {
      const std::size_t n = split_tokens(rest, vals, 7);
      if (n < 3 || n == 5 || n > 7)
        ctx.fail_line(ln, "expected 3 coordinates (optionally w or a colour) for a vertex, found " +
                              (n > 7 ? std::string("more than 7 numbers")
                                     : counted(static_cast<long long>(n), "number", "numbers")));
      double v[7];
      for (std::size_t k = 0; k < n; ++k)
        if (!parse_double(vals[k], v[k]))
          ctx.fail_line(ln, "expected a number, found " + quote(vals[k]));
      for (std::size_t k = 0; k < 3; ++k)
        if (!std::isfinite(v[k])) ctx.fail_line(ln, "non-finite coordinate " + quote(vals[k]));
      if (s.positions.size() == static_cast<std::size_t>(INT_MAX))
        ctx.fail_line(ln, "too many vertices");
      s.positions.emplace_back(v[0], v[1], v[2]);
    } else if (tok == "vn") {
      const std::size_t n = split_tokens(rest, vals, 3);
      if (n != 3)
        ctx.fail_line(ln, "expected 3 numbers for a normal, found " +
                              (n > 3 ? std::string("more") : std::to_string(n)));
      double v[3];
      for (std::size_t k = 0; k < 3; ++k) {
        if (!parse_double(vals[k], v[k]))
          ctx.fail_line(ln, "expected a number, found " + quote(vals[k]));
        if (!std::isfinite(v[k])) ctx.fail_line(ln, "non-finite normal " + quote(vals[k]));
      }
      if (vn.size() == static_cast<std::size_t>(INT_MAX)) ctx.fail_line(ln, "too many normals");
      vn.emplace_back(v[0], v[1], v[2]);
    } else if (tok == "vt") {
      ++vt_count;
    } else if (tok == "f") {
      corners.clear();
      corner_vn.clear();
      bool has_vn = false;
      while (next_token(rest, tok)) {
        // v, v/vt, v//vn, v/vt/vn
        const std::size_t s1 = tok.find('/');
        const std::string_view pv = tok.substr(0, s1);
        std::string_view pt, pn;
        bool with_n = false;
        if (s1 != std::string_view::npos) {
          const std::string_view after = tok.substr(s1 + 1);
          const std::size_t s2 = after.find('/');
          pt = after.substr(0, s2);
          if (s2 != std::string_view::npos) {
            pn = after.substr(s2 + 1);
            with_n = true;
            if (pn.empty() || pn.find('/') != std::string_view::npos)
              ctx.fail_line(ln, "bad face corner " + quote(tok));
          } else if (pt.empty()) {
            ctx.fail_line(ln, "bad face corner " + quote(tok));
          }
        }
        corners.push_back(resolve(ctx, ln, pv, s.positions.size(), "vertex"));
        if (!pt.empty()) resolve(ctx, ln, pt, vt_count, "texture");
        if (with_n) {
          corner_vn.push_back(resolve(ctx, ln, pn, vn.size(), "normal"));
          has_vn = true;
        } else {
          corner_vn.push_back(-1);
        }
      }
      if (corners.size() < 3)
        ctx.fail_line(ln,
                      "face with " +
                          counted(static_cast<long long>(corners.size()), "vertex", "vertices") +
                          " (at least 3 needed)");
      if (out.polygons == INT_MAX ||
          s.faces.size() + corners.size() - 2 > static_cast<std::size_t>(INT_MAX))
        ctx.fail_line(ln, "too many faces");
      if (has_vn && !any_vn) {
        any_vn = true;
        face_vn.assign(s.faces.size(), {-1, -1, -1});
      }
      if (any_vn)
        for (std::size_t i = 1; i + 1 < corners.size(); ++i)
          face_vn.push_back({corner_vn[0], corner_vn[i], corner_vn[i + 1]});
      add_polygon(s, corners.data(), corners.size(), out.polygons);
      ++out.polygons;
      if (corners.size() > 3) ++out.triangulated_polygons;
    }
    // Every other statement (vp, g, o, s, l, p, usemtl, mtllib, ...) is ignored.
  }
  s.input_face_count = out.polygons;

  if (any_vn) adopt_vertex_normals(s, vn, face_vn);
}

}  // namespace curv::detail
