// PLY reader: ascii, binary_little_endian, binary_big_endian. The vertex element gives x y z
// (any scalar type) and optionally nx ny nz; the face element's vertex_indices (or vertex_index)
// list gives the polygons, the tristrips element's (trimesh2, rtsc) triangle strips; every other
// property and element is skipped, lists included.
#include "curv/io/parse.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstring>
#include <string>

namespace curv::detail {

namespace {

enum class Type : std::uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

bool type_from_name(std::string_view n, Type& t) {
  if (n == "char" || n == "int8")
    t = Type::i8;
  else if (n == "uchar" || n == "uint8")
    t = Type::u8;
  else if (n == "short" || n == "int16")
    t = Type::i16;
  else if (n == "ushort" || n == "uint16")
    t = Type::u16;
  else if (n == "int" || n == "int32")
    t = Type::i32;
  else if (n == "uint" || n == "uint32")
    t = Type::u32;
  else if (n == "float" || n == "float32")
    t = Type::f32;
  else if (n == "double" || n == "float64")
    t = Type::f64;
  else
    return false;
  return true;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8: return 1;
    case Type::i16:
    case Type::u16: return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 0;
}

bool is_integer(Type t) { return t != Type::f32 && t != Type::f64; }

struct Property {
  std::string name;
  Type type = Type::f32;  // scalar type, or the item type of a list
  bool list = false;
  Type count_type = Type::u8;  // lists only
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t cap = 0;  // count as far as the file can hold it (see parse_header)
  long line = 0;          // header line declaring it
  std::vector<Property> props;
};

enum class Encoding { ascii, little, big };

// Raw bytes of a scalar in file order -> host value.
template <class U>
U load_bits(const unsigned char* p, bool swap) {
  U u;
  std::memcpy(&u, p, sizeof(U));
  if (swap) {
    if constexpr (sizeof(U) == 2)
      u = static_cast<U>(__builtin_bswap16(u));
    else if constexpr (sizeof(U) == 4)
      u = __builtin_bswap32(u);
    else if constexpr (sizeof(U) == 8)
      u = __builtin_bswap64(u);
  }
  return u;
}

double load_double(const unsigned char* p, Type t, bool swap) {
  switch (t) {
    case Type::i8: return static_cast<double>(static_cast<std::int8_t>(p[0]));
    case Type::u8: return static_cast<double>(p[0]);
    case Type::i16:
      return static_cast<double>(static_cast<std::int16_t>(load_bits<std::uint16_t>(p, swap)));
    case Type::u16: return static_cast<double>(load_bits<std::uint16_t>(p, swap));
    case Type::i32:
      return static_cast<double>(static_cast<std::int32_t>(load_bits<std::uint32_t>(p, swap)));
    case Type::u32: return static_cast<double>(load_bits<std::uint32_t>(p, swap));
    case Type::f32:
      return static_cast<double>(std::bit_cast<float>(load_bits<std::uint32_t>(p, swap)));
    case Type::f64: return std::bit_cast<double>(load_bits<std::uint64_t>(p, swap));
  }
  return 0;
}

// Integer types only.
long long load_int(const unsigned char* p, Type t, bool swap) {
  switch (t) {
    case Type::i8: return static_cast<std::int8_t>(p[0]);
    case Type::u8: return p[0];
    case Type::i16: return static_cast<std::int16_t>(load_bits<std::uint16_t>(p, swap));
    case Type::u16: return load_bits<std::uint16_t>(p, swap);
    case Type::i32: return static_cast<std::int32_t>(load_bits<std::uint32_t>(p, swap));
    case Type::u32: return load_bits<std::uint32_t>(p, swap);
    default: return 0;
  }
}

// Roles of the vertex and face properties the reader uses.
enum Role : int { skip = -1, px = 0, py, pz, pnx, pny, pnz, pindices, pstrip };

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  std::size_t data_start = 0;
  long data_line = 0;  // lines before the data (ascii line numbers continue from here)
  int vertex = -1, face = -1, strips = -1;  // element indices
  std::vector<int> vertex_roles, face_roles, strip_roles;
  bool normals = false;
};

// Header parsing, in its steps: the magic, the declaration lines (format, element, property), the
// elements and properties the reader uses, the declared counts against the bytes that follow.

// Fails naming `what` when a header line has a token after its last field.
void no_more(const Context& ctx, long ln, std::string_view rest, std::string_view what) {
  std::string_view extra;
  if (next_token(rest, extra))
    ctx.fail_line(ln, "unexpected " + quote(extra) + " after the " + std::string(what));
}

// "format <encoding> 1.0"
Encoding parse_format(const Context& ctx, long ln, std::string_view rest) {
  Encoding encoding = Encoding::ascii;
  std::string_view fmt, ver;
  if (!next_token(rest, fmt) || !next_token(rest, ver))
    ctx.fail_line(ln, "expected 'format <encoding> 1.0'");
  if (fmt == "ascii")
    encoding = Encoding::ascii;
  else if (fmt == "binary_little_endian")
    encoding = Encoding::little;
  else if (fmt == "binary_big_endian")
    encoding = Encoding::big;
  else
    ctx.fail_line(ln, "unsupported PLY format " + quote(fmt));
  if (ver != "1.0") ctx.fail_line(ln, "unsupported PLY version " + quote(ver));
  no_more(ctx, ln, rest, "format");
  return encoding;
}

// "element <name> <count>", after `elements`.
Element parse_element(const Context& ctx, long ln, std::string_view rest,
                      const std::vector<Element>& elements) {
  Element e;
  std::string_view name, count;
  if (!next_token(rest, name) || !next_token(rest, count))
    ctx.fail_line(ln, "expected 'element <name> <count>'");
  long long c = 0;
  if (!parse_int(count, c) || c < 0) ctx.fail_line(ln, "bad element count " + quote(count));
  no_more(ctx, ln, rest, "element count");
  e.name = std::string(name);
  e.count = static_cast<std::uint64_t>(c);
  e.line = ln;
  for (const auto& other : elements)
    if (other.name == e.name && (e.name == "vertex" || e.name == "face" || e.name == "tristrips"))
      ctx.fail_line(ln, "second '" + e.name + "' element");
  return e;
}

// "property <type> <name>" or "property list <count type> <item type> <name>" of element `e`.
Property parse_property(const Context& ctx, long ln, std::string_view rest, const Element& e) {
  Property p;
  std::string_view t1, name;
  if (!next_token(rest, t1)) ctx.fail_line(ln, "expected 'property <type> <name>'");
  if (t1 == "list") {
    std::string_view ct, it;
    if (!next_token(rest, ct) || !next_token(rest, it) || !next_token(rest, name))
      ctx.fail_line(ln, "expected 'property list <count type> <item type> <name>'");
    p.list = true;
    if (!type_from_name(ct, p.count_type))
      ctx.fail_line(ln, "unsupported property type " + quote(ct));
    if (!is_integer(p.count_type))
      ctx.fail_line(ln, "list count type " + quote(ct) + " is not an integer type");
    if (!type_from_name(it, p.type)) ctx.fail_line(ln, "unsupported property type " + quote(it));
  } else {
    if (!type_from_name(t1, p.type)) ctx.fail_line(ln, "unsupported property type " + quote(t1));
    if (!next_token(rest, name)) ctx.fail_line(ln, "expected 'property <type> <name>'");
  }
  no_more(ctx, ln, rest, "property name");
  p.name = std::string(name);
  for (const auto& q : e.props)
    if (q.name == p.name)
      ctx.fail_line(ln, "second property " + quote(name) + " in element " + quote(e.name));
  return p;
}

// The lines after "ply" up to end_header: the encoding, the elements and their properties, where
// the data starts.
void read_declarations(const Context& ctx, Header& h) {
  LineReader lines(ctx.data);
  std::string_view line, rest, tok;
  lines.next(line);  // "ply"
  bool have_format = false, ended = false;
  while (!ended) {
    if (!lines.next(line)) ctx.fail("no end_header (the file ends inside the PLY header)");
    const long ln = lines.line();
    rest = line;
    if (!next_token(rest, tok)) continue;  // blank line
    if (tok == "comment" || tok == "obj_info") continue;
    if (tok == "format") {
      if (have_format) ctx.fail_line(ln, "second format line");
      h.encoding = parse_format(ctx, ln, rest);
      have_format = true;
    } else if (tok == "element") {
      if (!have_format) ctx.fail_line(ln, "element before the format line");
      h.elements.push_back(parse_element(ctx, ln, rest, h.elements));
    } else if (tok == "property") {
      if (h.elements.empty()) ctx.fail_line(ln, "property before any element");
      h.elements.back().props.push_back(parse_property(ctx, ln, rest, h.elements.back()));
    } else if (tok == "end_header") {
      no_more(ctx, ln, rest, "end_header");
      ended = true;
    } else {
      ctx.fail_line(ln, "unexpected " + quote(tok) + " in the PLY header");
    }
  }
  if (!have_format) ctx.fail_line(lines.line(), "no format line in the PLY header");
  h.data_start = lines.position();
  h.data_line = lines.line();
}

// The vertex element's x y z (required) and nx ny nz (all or none).
void locate_vertex_properties(const Context& ctx, Header& h) {
  const Element& ve = h.elements[h.vertex];
  static const char* const kVertexNames[] = {"x", "y", "z", "nx", "ny", "nz"};
  h.vertex_roles.assign(ve.props.size(), skip);
  int found[6] = {-1, -1, -1, -1, -1, -1};
  for (std::size_t k = 0; k < ve.props.size(); ++k)
    for (int r = 0; r < 6; ++r)
      if (ve.props[k].name == kVertexNames[r]) {
        if (ve.props[k].list)
          ctx.fail_line(ve.line,
                        std::string("vertex property '") + kVertexNames[r] + "' is a list");
        h.vertex_roles[k] = r;
        found[r] = static_cast<int>(k);
      }
  for (int r = 0; r < 3; ++r)
    if (found[r] < 0)
      ctx.fail_line(ve.line,
                    std::string("vertex element has no '") + kVertexNames[r] + "' property");
  const int normal_parts = (found[3] >= 0) + (found[4] >= 0) + (found[5] >= 0);
  if (normal_parts != 0 && normal_parts != 3)
    ctx.fail_line(ve.line, "vertex normals need all of 'nx', 'ny' and 'nz'");
  h.normals = normal_parts == 3;
}

// The one integer list of vertex indices of the face or the tristrips element: its roles, with
// `role` at the list.
std::vector<int> locate_index_list(const Context& ctx, const Element& fe, Role role) {
  std::vector<int> roles(fe.props.size(), skip);
  int idx = -1;
  for (std::size_t k = 0; k < fe.props.size(); ++k) {
    const Property& p = fe.props[k];
    if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
    if (idx >= 0)
      ctx.fail_line(fe.line, fe.name + " element has both 'vertex_indices' and 'vertex_index'");
    if (!p.list) ctx.fail_line(fe.line, fe.name + " property '" + p.name + "' is not a list");
    if (!is_integer(p.type))
      ctx.fail_line(fe.line, fe.name + " property '" + p.name + "' does not have an integer type");
    idx = static_cast<int>(k);
    roles[k] = role;
  }
  if (idx < 0 && fe.count > 0)
    ctx.fail_line(fe.line, fe.name + " element has no 'vertex_indices' list");
  return roles;
}

// Locates the elements and properties the reader uses.
void locate_properties(const Context& ctx, Header& h) {
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    if (h.elements[i].name == "vertex") h.vertex = static_cast<int>(i);
    if (h.elements[i].name == "face") h.face = static_cast<int>(i);
    if (h.elements[i].name == "tristrips") h.strips = static_cast<int>(i);
  }
  if (h.vertex < 0) ctx.fail_line(h.data_line, "no vertex element in the PLY header");
  locate_vertex_properties(ctx, h);
  if (h.face >= 0) h.face_roles = locate_index_list(ctx, h.elements[h.face], pindices);
  if (h.strips >= 0) h.strip_roles = locate_index_list(ctx, h.elements[h.strips], pstrip);
}

// Declared counts against the bytes that follow the header. Binary: every entry needs at least
// its scalars and list counts, exactly; a file too short for them is refused here. Ascii: an
// entry needs at least 2 bytes per value; the counts are trusted only that far (`cap`, for
// reservations and the memory budget), and a file too short then fails where it ends.
void check_counts(const Context& ctx, Header& h) {
  const std::size_t available = ctx.data.size() - h.data_start;
  long double need = 0;
  for (Element& e : h.elements) {
    if (e.props.empty() && e.count > 0)
      ctx.fail_line(e.line, "element " + quote(e.name) + " has entries but no properties");
    std::size_t per = 0;
    for (const Property& p : e.props)
      per += h.encoding == Encoding::ascii ? 2
                                           : (p.list ? type_size(p.count_type) : type_size(p.type));
    if (h.encoding == Encoding::ascii) {
      e.cap = std::min<std::uint64_t>(e.count, (available + 1) / std::max<std::size_t>(per, 1));
      continue;
    }
    e.cap = e.count;
    need += static_cast<long double>(e.count) * static_cast<long double>(per);
    // (Counts up to 2^64 - 1 times a few bytes can pass 2^64: such a need is shown as 10^19.)
    const std::string need_text =
        need < 1e19L ? std::to_string(static_cast<unsigned long long>(need)) : "10^19";
    if (need > static_cast<long double>(available))
      ctx.fail_line(e.line, "element " + quote(e.name) + " declares " + std::to_string(e.count) +
                                " entries: the elements need at least " + need_text +
                                " bytes but only " + std::to_string(available) +
                                " follow the header (truncated file or wrong count)");
  }
  const Element& ve = h.elements[h.vertex];
  if (ve.count > static_cast<std::uint64_t>(INT_MAX))
    ctx.fail_line(ve.line, "too many vertices (" + std::to_string(ve.count) + ")");
  if (h.face >= 0 && h.elements[h.face].count > static_cast<std::uint64_t>(INT_MAX))
    ctx.fail_line(h.elements[h.face].line,
                  "too many faces (" + std::to_string(h.elements[h.face].count) + ")");
}

Header parse_header(const Context& ctx) {
  const std::string_view d = ctx.data;
  if (!(d.substr(0, 4) == "ply\n" || d.substr(0, 5) == "ply\r\n"))
    ctx.fail("not a PLY file (bad magic: the first line must be 'ply')");
  if (d.find("\nend_header") == std::string_view::npos)
    ctx.fail("no end_header (the file ends inside the PLY header)");
  Header h;
  read_declarations(ctx, h);
  locate_properties(ctx, h);
  check_counts(ctx, h);
  return h;
}

// Triangle strips, as trimesh2 and rtsc write them: one list of vertex indices in which -1 ends
// a strip. Triangle j of a strip v is (v[j], v[j+1], v[j+2]) for even j and (v[j+1], v[j], v[j+2])
// for odd j, so that every triangle keeps the winding of the first; each strip starts again at
// j = 0. A triangle repeating an index (the glue that joins two strips into one) is dropped and
// counted in `strip_glue`; every other triangle is one input face: its face_source is its number
// among the input faces (the polygons and strip triangles before it, in file order). `fail`
// reports a strip of one or two vertices, which holds no triangle, as a face of two is refused.
template <class Fail>
void add_strips(Surface& s, Parsed& out, const std::vector<int>& items, Fail fail) {
  std::size_t begin = 0;
  long long strip = 0;
  for (std::size_t k = 0; k <= items.size(); ++k) {
    if (k < items.size() && items[k] >= 0) continue;
    const std::size_t n = k - begin;
    if (n == 1 || n == 2)
      fail("triangle strip " + std::to_string(strip) + " has " +
           counted(static_cast<long long>(n), "vertex", "vertices") + " (at least 3 needed)");
    for (std::size_t j = begin; j + 2 < k; ++j) {
      int a = items[j], b = items[j + 1];
      const int c = items[j + 2];
      if ((j - begin) % 2 == 1) std::swap(a, b);
      if (a == b || b == c || a == c) {
        ++out.strip_glue;
        continue;
      }
      if (s.faces.size() >= static_cast<std::size_t>(INT_MAX) || out.polygons == INT_MAX)
        fail("too many triangles");
      s.faces.push_back({a, b, c});
      s.face_source.push_back(out.polygons);
      ++out.polygons;
      ++out.strip_triangles;
    }
    if (n > 0) ++strip;
    begin = k + 1;
  }
}

// The memory a strip list of `n` more items may need: the items and a triangle per item, besides
// what the surface holds already.
long double strip_memory(const Surface& s, long long n) {
  return static_cast<long double>(s.positions.size()) * kBytesPerVertex +
         static_cast<long double>(s.normals.size()) * kBytesPerNormal +
         (static_cast<long double>(s.faces.size()) + static_cast<long double>(n)) *
             kBytesPerTriangle +
         static_cast<long double>(n) * sizeof(int);
}

// Binary data: a bounds-checked cursor.
struct Cursor {
  const unsigned char* p;
  const unsigned char* end;
  bool swap;
  std::size_t left() const { return static_cast<std::size_t>(end - p); }
};

void read_binary(const Context& ctx, const Header& h, Parsed& out) {
  Surface& s = out.surface;
  Cursor c{reinterpret_cast<const unsigned char*>(ctx.data.data()) + h.data_start,
           reinterpret_cast<const unsigned char*>(ctx.data.data()) + ctx.data.size(),
           (h.encoding == Encoding::big) != (std::endian::native == std::endian::big)};
  const long long nv = static_cast<long long>(h.elements[h.vertex].count);
  std::vector<int> corners;
  for (int ei = 0; ei < static_cast<int>(h.elements.size()); ++ei) {
    const Element& e = h.elements[ei];
    const bool is_vertex = ei == h.vertex, is_face = ei == h.face, is_strips = ei == h.strips;
    const std::vector<int>* roles = is_vertex   ? &h.vertex_roles
                                    : is_face   ? &h.face_roles
                                    : is_strips ? &h.strip_roles
                                                : nullptr;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      double v[6] = {0, 0, 0, 0, 0, 0};
      auto truncated = [&]() {
        ctx.fail_element(e.name, i,
                         "unexpected end of file (" + std::to_string(e.count) + " declared)");
      };
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        const int role = roles ? (*roles)[k] : skip;
        if (!p.list) {
          const std::size_t sz = type_size(p.type);
          if (c.left() < sz) truncated();
          if (role >= px && role <= pnz) v[role] = load_double(c.p, p.type, c.swap);
          c.p += sz;
          continue;
        }
        const std::size_t csz = type_size(p.count_type), isz = type_size(p.type);
        if (c.left() < csz) truncated();
        const long long n = load_int(c.p, p.count_type, c.swap);
        c.p += csz;
        if (n < 0) ctx.fail_element(e.name, i, "negative list length " + std::to_string(n));
        if (static_cast<long double>(n) * static_cast<long double>(isz) >
            static_cast<long double>(c.left()))
          ctx.fail_element(e.name, i,
                           "list of " + std::to_string(n) + " items runs past the end of the file");
        if (role == pstrip) {
          ctx.require_memory(0, strip_memory(s, n),
                             e.name + " " + std::to_string(i) + ": a list of " + std::to_string(n) +
                                 " vertex indices");
          corners.clear();
          corners.reserve(static_cast<std::size_t>(n));
          for (long long q = 0; q < n; ++q, c.p += isz) {
            const long long idx = load_int(c.p, p.type, c.swap);
            if (idx < -1)
              ctx.fail_element(e.name, i, "negative vertex index " + std::to_string(idx));
            if (idx >= nv)
              ctx.fail_element(e.name, i,
                               "vertex index " + std::to_string(idx) + " out of range (" +
                                   counted(nv, "vertex", "vertices") + ")");
            corners.push_back(static_cast<int>(idx));
          }
          add_strips(s, out, corners,
                     [&](const std::string& why) { ctx.fail_element(e.name, i, why); });
          continue;
        }
        if (role != pindices) {
          c.p += static_cast<std::size_t>(n) * isz;
          continue;
        }
        if (n < 3)
          ctx.fail_element(e.name, i, counted(n, "vertex", "vertices") + " (at least 3 needed)");
        corners.clear();
        for (long long q = 0; q < n; ++q, c.p += isz) {
          const long long idx = load_int(c.p, p.type, c.swap);
          if (idx < 0) ctx.fail_element(e.name, i, "negative vertex index " + std::to_string(idx));
          if (idx >= nv)
            ctx.fail_element(e.name, i,
                             "vertex index " + std::to_string(idx) + " out of range (" +
                                 counted(nv, "vertex", "vertices") + ")");
          corners.push_back(static_cast<int>(idx));
        }
        if (s.faces.size() + corners.size() - 2 > static_cast<std::size_t>(INT_MAX))
          ctx.fail_element(e.name, i, "too many triangles");
        add_polygon(s, corners.data(), corners.size(), out.polygons);
        ++out.polygons;
        if (n > 3) ++out.triangulated_polygons;
      }
      if (is_vertex) {
        if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
          ctx.fail_element(e.name, i, "non-finite coordinate");
        s.positions.emplace_back(v[0], v[1], v[2]);
        if (h.normals) {
          if (!std::isfinite(v[3]) || !std::isfinite(v[4]) || !std::isfinite(v[5]))
            ctx.fail_element(e.name, i, "non-finite normal");
          s.normals.emplace_back(v[3], v[4], v[5]);
        }
      }
    }
  }
  if (c.left() > 0) ctx.fail(std::to_string(c.left()) + " unexpected bytes after the last element");
}

void read_ascii(const Context& ctx, const Header& h, Parsed& out) {
  Surface& s = out.surface;
  LineReader lines(ctx.data, h.data_start);
  const long base = h.data_line;
  const long long nv = static_cast<long long>(h.elements[h.vertex].count);
  std::string_view line, rest, tok;
  std::vector<int> corners;
  for (int ei = 0; ei < static_cast<int>(h.elements.size()); ++ei) {
    const Element& e = h.elements[ei];
    const bool is_vertex = ei == h.vertex, is_face = ei == h.face, is_strips = ei == h.strips;
    const std::vector<int>* roles = is_vertex   ? &h.vertex_roles
                                    : is_face   ? &h.face_roles
                                    : is_strips ? &h.strip_roles
                                                : nullptr;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      if (!lines.next_content(line, false))
        ctx.fail_line(base + lines.line(), "file ends after " + std::to_string(i) + " of " +
                                               std::to_string(e.count) + " " + quote(e.name) +
                                               " entries");
      const long ln = base + lines.line();
      rest = line;
      double v[6] = {0, 0, 0, 0, 0, 0};
      std::string_view vtok[6];
      auto next_value = [&](const Property& p) {
        if (!next_token(rest, tok))
          ctx.fail_line(ln, "too few values for " + printable(e.name) + " " + std::to_string(i) +
                                " (property " + quote(p.name) + " missing)");
        return tok;
      };
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        const int role = roles ? (*roles)[k] : skip;
        if (!p.list) {
          const std::string_view t = next_value(p);
          double x = 0;
          if (!parse_double(t, x)) ctx.fail_line(ln, "expected a number, found " + quote(t));
          if (role >= px && role <= pnz) {
            v[role] = x;
            vtok[role] = t;
          }
          continue;
        }
        const std::string_view ct = next_value(p);
        long long n = 0;
        if (!parse_int(ct, n)) ctx.fail_line(ln, "expected a list length, found " + quote(ct));
        if (n < 0) ctx.fail_line(ln, "negative list length " + std::to_string(n));
        if (role == pindices) {
          if (n < 3)
            ctx.fail_line(ln,
                          "face with " + counted(n, "vertex", "vertices") + " (at least 3 needed)");
          corners.clear();
        }
        if (role == pstrip) {
          // An ascii item takes at least two bytes: more items than that cannot be on the line.
          if (static_cast<unsigned long long>(n) > rest.size() / 2 + 1)
            ctx.fail_line(ln, "list " + quote(p.name) + " declares " + std::to_string(n) +
                                  " items, more than the line holds");
          ctx.require_memory(ln, strip_memory(s, n),
                             "a list of " + std::to_string(n) + " vertex indices");
          corners.clear();
          corners.reserve(static_cast<std::size_t>(n));
        }
        for (long long q = 0; q < n; ++q) {
          if (!next_token(rest, tok))
            ctx.fail_line(ln, "list " + quote(p.name) + " declares " + std::to_string(n) +
                                  " items but the line ends after " + std::to_string(q));
          if (role != pindices && role != pstrip) {
            double x = 0;
            if (!parse_double(tok, x)) ctx.fail_line(ln, "expected a number, found " + quote(tok));
            continue;
          }
          long long idx = 0;
          if (!parse_int(tok, idx))
            ctx.fail_line(ln, "expected a vertex index, found " + quote(tok));
          if (idx < (role == pstrip ? -1 : 0))
            ctx.fail_line(ln, "negative vertex index " + std::to_string(idx));
          if (idx >= nv)
            ctx.fail_line(ln, "vertex index " + std::to_string(idx) + " out of range (" +
                                  counted(nv, "vertex", "vertices") + ")");
          corners.push_back(static_cast<int>(idx));
        }
        if (role == pindices) {
          if (s.faces.size() + corners.size() - 2 > static_cast<std::size_t>(INT_MAX))
            ctx.fail_line(ln, "too many triangles");
          add_polygon(s, corners.data(), corners.size(), out.polygons);
          ++out.polygons;
          if (n > 3) ++out.triangulated_polygons;
        }
        if (role == pstrip)
          add_strips(s, out, corners, [&](const std::string& why) { ctx.fail_line(ln, why); });
      }
      if (next_token(rest, tok))
        ctx.fail_line(ln, "unexpected " + quote(tok) + " after the " +
                              std::to_string(e.props.size()) + " properties of " +
                              printable(e.name) + " " + std::to_string(i));
      if (is_vertex) {
        for (int r = 0; r < 3; ++r)
          if (!std::isfinite(v[r])) ctx.fail_line(ln, "non-finite coordinate " + quote(vtok[r]));
        s.positions.emplace_back(v[0], v[1], v[2]);
        if (h.normals) {
          for (int r = 3; r < 6; ++r)
            if (!std::isfinite(v[r])) ctx.fail_line(ln, "non-finite normal " + quote(vtok[r]));
          s.normals.emplace_back(v[3], v[4], v[5]);
        }
      }
    }
  }
  if (lines.next_content(line, false))
    ctx.fail_line(base + lines.line(), "unexpected data after the last element");
}

}  // namespace

void parse_ply(const Context& ctx, Parsed& out) {
  const Header h = parse_header(ctx);
  out.format = h.encoding == Encoding::ascii    ? "ply-ascii"
               : h.encoding == Encoding::little ? "ply-binary-le"
                                                : "ply-binary-be";
  const Element& ve = h.elements[h.vertex];
  if (ve.count == 0) ctx.fail("no vertices");
  const bool has_faces = (h.face >= 0 && h.elements[h.face].count > 0) ||
                         (h.strips >= 0 && h.elements[h.strips].count > 0);
  const long long cap_v = static_cast<long long>(ve.cap);
  const long long cap_f = h.face >= 0 ? static_cast<long long>(h.elements[h.face].cap) : 0;
  ctx.require_memory(
      ve.line,
      static_cast<long double>(cap_v) * (kBytesPerVertex + (h.normals ? kBytesPerNormal : 0)) +
          static_cast<long double>(cap_f) * kBytesPerTriangle,
      "declared " + counted(static_cast<long long>(ve.count), "vertex", "vertices") + " and " +
          counted(h.face >= 0 ? static_cast<long long>(h.elements[h.face].count) : 0, "face",
                  "faces"));
  Surface& s = out.surface;
  s.kind = has_faces ? SurfaceKind::mesh : SurfaceKind::point_cloud;
  s.positions.reserve(static_cast<std::size_t>(cap_v));
  if (h.normals) s.normals.reserve(static_cast<std::size_t>(cap_v));
  s.faces.reserve(static_cast<std::size_t>(cap_f));
  s.face_source.reserve(static_cast<std::size_t>(cap_f));
  if (h.encoding == Encoding::ascii)
    read_ascii(ctx, h, out);
  else
    read_binary(ctx, h, out);
  s.input_face_count = out.polygons;
}

}  // namespace curv::detail
