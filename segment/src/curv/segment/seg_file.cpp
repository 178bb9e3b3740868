#include "curv/segment/seg_file.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"
#include "curv/io/write.h"
#include "curv/segment/palette.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace curv::segment {

namespace {
std::string where(const std::string& name, long line) {
  return name + ":" + std::to_string(line) + ": ";
}
bool blank(char ch) { return ch == ' ' || ch == '\t' || ch == '\r'; }
//! A token as messages show it: at most 40 bytes, bytes outside printable ASCII as \xNN.
std::string shown(const std::string& token) {
  std::string out;
  const std::size_t n = std::min<std::size_t>(token.size(), 40);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ch = static_cast<unsigned char>(token[i]);
    if (ch >= 0x20 && ch < 0x7f) {
      out.push_back(static_cast<char>(ch));
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out.push_back(hex[ch >> 4]);
      out.push_back(hex[ch & 15]);
    }
  }
  if (token.size() > n) out += "...";
  return out;
}
}  // namespace

std::vector<int> parse_seg(const std::string& name, const std::string& text, int expected_faces) {
  if (expected_faces < 0) throw UsageError("parse_seg: negative face count");
  std::vector<int> labels;
  labels.reserve(static_cast<std::size_t>(expected_faces));
  std::size_t pos = 0;
  long line = 0;
  const std::size_t n = text.size();
  while (pos < n) {
    ++line;
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = n;
    std::size_t a = pos, b = end;
    while (a < b && blank(text[a])) ++a;
    while (b > a && blank(text[b - 1])) --b;
    if (a == b) {
      // An empty last line (after the final newline) is not a label; any other empty line is.
      if (end == n) break;
      throw InputError(where(name, line) + "empty line (expected one integer label per face)");
    }
    if (static_cast<long>(labels.size()) >= expected_faces)
      throw InputError(where(name, line) + "more labels than the mesh's " +
                       std::to_string(expected_faces) +
                       " faces (one label per line, one line per face)");
    const std::string token = text.substr(a, b - a);
    if (token[0] == '-') {
      // Negative (or a malformed number starting with '-').
      long long v = 0;
      const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
      if (r.ec == std::errc() && r.ptr == token.data() + token.size())
        throw InputError(where(name, line) + "negative label " + shown(token) +
                         " (labels are 0, 1, 2, ...)");
      throw InputError(where(name, line) + "not an integer: '" + shown(token) + "'");
    }
    int v = 0;
    const char* first = token.data() + (token[0] == '+' ? 1 : 0);
    // from_chars would take a sign after the '+' ("+-4" as -4): a digit must follow it.
    if (first == token.data() + token.size() || *first < '0' || *first > '9')
      throw InputError(where(name, line) + "not an integer: '" + shown(token) + "'");
    const auto r = std::from_chars(first, token.data() + token.size(), v);
    if (r.ec == std::errc::result_out_of_range)
      throw InputError(where(name, line) + "label out of range: " + shown(token));
    if (r.ec != std::errc() || r.ptr != token.data() + token.size() ||
        first == token.data() + token.size())
      throw InputError(where(name, line) + "not an integer: '" + shown(token) + "'");
    labels.push_back(v);
    pos = end + 1;
  }
  if (static_cast<long>(labels.size()) != expected_faces)
    throw InputError(where(name, line + (n > 0 && text.back() == '\n' ? 1 : 0)) + "found " +
                     std::to_string(labels.size()) + " labels, the mesh has " +
                     std::to_string(expected_faces) +
                     " faces (one label per line, one line per face)");
  return labels;
}

std::vector<int> read_seg(const std::string& path, int expected_faces) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return parse_seg(path, s.str(), expected_faces);
}

std::string format_seg(const std::vector<int>& labels) {
  std::string out;
  out.reserve(labels.size() * 3);
  char buf[16];
  for (int l : labels) {
    if (l < 0) throw UsageError("write_seg: negative label");
    const auto r = std::to_chars(buf, buf + sizeof buf, l);
    out.append(buf, r.ptr);
    out.push_back('\n');
  }
  return out;
}

void write_seg(const std::string& path, const std::vector<int>& labels) {
  write_file_atomically(path, format_seg(labels));
}

void write_segmentation_ply(const std::string& path, const Surface& mesh,
                            const std::vector<int>& face_label, const ColoredPlyOptions& options) {
  if (face_label.size() != mesh.faces.size())
    throw UsageError("write_segmentation_ply: one label per triangle is needed");
  const std::vector<Rgb> colors = face_colors(face_label);
  std::string header = "ply\nformat ";
  header += options.ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  header += "comment curv segment: one colour per region\n";
  header += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
  header += "property double x\nproperty double y\nproperty double z\n";
  header += "element face " + std::to_string(mesh.faces.size()) + "\n";
  header += "property list uchar int vertex_indices\n";
  header += "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  AtomicFile file(path);
  file.write(header);
  std::string buf;
  if (options.ascii) {
    for (const Vec3& p : mesh.positions) {
      buf.clear();
      for (int k = 0; k < 3; ++k) {
        if (k) buf.push_back(' ');
        append_number(buf, p[k]);
      }
      buf.push_back('\n');
      file.write(buf);
    }
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const Face& fv = mesh.faces[f];
      buf = "3 " + std::to_string(fv[0]) + " " + std::to_string(fv[1]) + " " +
            std::to_string(fv[2]) + " " + std::to_string(colors[f][0]) + " " +
            std::to_string(colors[f][1]) + " " + std::to_string(colors[f][2]) + "\n";
      file.write(buf);
    }
  } else {
    static_assert(std::numeric_limits<double>::is_iec559 &&
                  std::endian::native == std::endian::little);
    buf.reserve(1 << 20);
    auto put = [&](const void* data, std::size_t size) {
      buf.append(static_cast<const char*>(data), size);
      if (buf.size() > (1 << 20) - 64) {
        file.write(buf);
        buf.clear();
      }
    };
    for (const Vec3& p : mesh.positions)
      for (int k = 0; k < 3; ++k) {
        const double x = p[k];
        put(&x, sizeof x);
      }
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const unsigned char three = 3;
      put(&three, 1);
      for (int k = 0; k < 3; ++k) {
        const std::int32_t i = mesh.faces[f][k];
        put(&i, sizeof i);
      }
      put(colors[f].data(), 3);
    }
    file.write(buf);
  }
  file.commit();
}

}  // namespace curv::segment
