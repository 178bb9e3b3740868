#include "reliability/output_check.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace curv::test {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Whether `field` reads completely as a number that is not finite.
bool non_finite_number(const std::string& field) {
  if (field.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && !std::isfinite(v);
}

// A word "nan", "inf" or "infinity" (any case) between non-alphanumeric characters.
bool has_non_finite_word(const std::string& text) {
  const std::string t = lower(text);
  for (const char* w : {"nan", "inf"}) {
    const std::size_t n = std::strlen(w);
    for (std::size_t at = t.find(w); at != std::string::npos; at = t.find(w, at + 1)) {
      const bool left = at == 0 || !std::isalnum(static_cast<unsigned char>(t[at - 1]));
      std::size_t e = at + n;
      if (std::string_view(w) == "inf" && t.compare(e, 5, "inity") == 0) e += 5;
      const bool right = e >= t.size() || !std::isalnum(static_cast<unsigned char>(t[e]));
      if (left && right) return true;
    }
  }
  return false;
}

struct PlyProperty {
  std::string name, type, count_type;  // count_type non-empty: a list
};
struct PlyElement {
  std::string name;
  long count = 0;
  std::vector<PlyProperty> props;
};

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}
bool is_float_type(const std::string& t) {
  return t == "float" || t == "float32" || t == "double" || t == "float64";
}

// Reads one binary scalar as a double (integers converted), advancing `at`.
bool read_binary(const std::string& data, std::size_t& at, const std::string& type, bool big_endian,
                 double& value) {
  const int n = type_size(type);
  if (n == 0 || at + n > data.size()) return false;
  std::array<unsigned char, 8> b{};
  std::memcpy(b.data(), data.data() + at, n);
  at += n;
  if (big_endian) std::reverse(b.begin(), b.begin() + n);
  if (type == "float" || type == "float32") {
    float f;
    std::memcpy(&f, b.data(), 4);
    value = f;
  } else if (type == "double" || type == "float64") {
    std::memcpy(&value, b.data(), 8);
  } else if (n == 1) {
    value = (type == "char" || type == "int8") ? static_cast<signed char>(b[0]) : b[0];
  } else if (n == 2) {
    std::uint16_t u;
    std::memcpy(&u, b.data(), 2);
    value = (type == "short" || type == "int16") ? static_cast<std::int16_t>(u) : u;
  } else {
    std::uint32_t u;
    std::memcpy(&u, b.data(), 4);
    value = (type == "int" || type == "int32") ? static_cast<std::int32_t>(u) : u;
  }
  return true;
}

void check_json_value(const nlohmann::json& j, const std::string& where, std::string& err) {
  if (!err.empty()) return;
  if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    err = "non-finite number at " + where;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      check_json_value(it.value(), where + "/" + it.key(), err);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      check_json_value(j[i], where + "/" + std::to_string(i), err);
  }
}

std::uint32_t be32(const std::string& d, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(d[at])} << 24) |
         (std::uint32_t{static_cast<unsigned char>(d[at + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(d[at + 2])} << 8) |
         std::uint32_t{static_cast<unsigned char>(d[at + 3])};
}

std::uint32_t crc32(const char* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= static_cast<unsigned char>(p[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

}  // namespace

std::string check_csv(const fs::path& p, long rows) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "cannot open";
  std::string line;
  if (!std::getline(in, line) || line.empty()) return "no header";
  const std::size_t cols = split(line, ',').size();
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto fields = split(line, ',');
    if (fields.size() != cols)
      return "row " + std::to_string(n) + " has " + std::to_string(fields.size()) +
             " fields, the header " + std::to_string(cols);
    for (std::size_t c = 0; c < fields.size(); ++c)
      if (non_finite_number(fields[c]))
        return "row " + std::to_string(n) + " column " + std::to_string(c + 1) + ": " + fields[c];
  }
  if (rows >= 0 && n != rows) return std::to_string(n) + " rows, expected " + std::to_string(rows);
  return "";
}

std::string check_ply(const fs::path& p, long vertices, long faces) {
  const std::string data = read_file(p);
  const std::size_t end = data.find("end_header\n");
  if (data.rfind("ply\n", 0) != 0 || end == std::string::npos) return "no PLY header";
  std::istringstream header(data.substr(0, end));
  std::string line, format;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    if (kw == "format") {
      ls >> format;
    } else if (kw == "element") {
      PlyElement e;
      ls >> e.name >> e.count;
      elements.push_back(e);
    } else if (kw == "property") {
      if (elements.empty()) return "property before any element";
      PlyProperty pr;
      ls >> pr.type;
      if (pr.type == "list") ls >> pr.count_type >> pr.type;
      ls >> pr.name;
      if (type_size(pr.type) == 0) return "unknown property type " + pr.type;
      elements.back().props.push_back(pr);
    }
  }
  std::size_t at = end + std::strlen("end_header\n");
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  if (!ascii && !big && format != "binary_little_endian") return "unknown format " + format;
  std::istringstream text(ascii ? data.substr(at) : std::string());
  for (const PlyElement& e : elements) {
    if (e.name == "vertex" && vertices >= 0 && e.count != vertices)
      return std::to_string(e.count) + " vertices, expected " + std::to_string(vertices);
    if (e.name == "face" && faces >= 0 && e.count != faces)
      return std::to_string(e.count) + " faces, expected " + std::to_string(faces);
    for (long i = 0; i < e.count; ++i) {
      for (const PlyProperty& pr : e.props) {
        long items = 1;
        double v = 0;
        if (!pr.count_type.empty()) {
          if (ascii ? !(text >> v) : !read_binary(data, at, pr.count_type, big, v))
            return e.name + " " + std::to_string(i) + ": truncated";
          items = static_cast<long>(v);
        }
        for (long k = 0; k < items; ++k) {
          if (ascii) {
            std::string tok;
            if (!(text >> tok)) return e.name + " " + std::to_string(i) + ": truncated";
            char* endp = nullptr;
            v = std::strtod(tok.c_str(), &endp);
            if (endp != tok.c_str() + tok.size())
              return e.name + " " + std::to_string(i) + ": bad number " + tok;
          } else if (!read_binary(data, at, pr.type, big, v)) {
            return e.name + " " + std::to_string(i) + ": truncated";
          }
          if (is_float_type(pr.type) && !std::isfinite(v))
            return e.name + " " + std::to_string(i) + " " + pr.name + " is not finite";
        }
      }
    }
  }
  if (!ascii && at != data.size())
    return std::to_string(data.size() - at) + " bytes after the last element";
  if (ascii) {
    std::string extra;
    if (text >> extra) return "data after the last element";
  }
  return "";
}

std::string check_json(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "cannot open";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    return std::string("does not parse: ") + e.what();
  }
  std::string err;
  check_json_value(j, "", err);
  return err;
}

std::string check_png(const fs::path& p) {
  const std::string d = read_file(p);
  static const char kSig[] = "\x89PNG\r\n\x1a\n";
  if (d.size() < 8 || d.compare(0, 8, kSig, 8) != 0) return "no PNG signature";
  std::size_t at = 8;
  bool first = true;
  while (at + 12 <= d.size()) {
    const std::uint32_t len = be32(d, at);
    if (at + 12 + len > d.size()) return "chunk runs past the end";
    const std::string type = d.substr(at + 4, 4);
    if (crc32(d.data() + at + 4, 4 + len) != be32(d, at + 8 + len)) return "bad CRC in " + type;
    if (first && (type != "IHDR" || len != 13 || be32(d, at + 8) == 0 || be32(d, at + 12) == 0))
      return "bad IHDR";
    first = false;
    at += 12 + len;
    if (type == "IEND") return at == d.size() ? "" : "data after IEND";
  }
  return "no IEND";
}

std::string check_markup(const fs::path& p, const std::string& closing_tag) {
  const std::string t = read_file(p);
  if (t.find(closing_tag) == std::string::npos) return "no " + closing_tag;
  if (has_non_finite_word(t)) return "a nan or inf word";
  return "";
}

std::string check_seg(const fs::path& p, long faces) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "cannot open";
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line.find_first_not_of("0123456789") != std::string::npos)
      return "line " + std::to_string(n) + " is not a label: " + line.substr(0, 20);
  }
  if (faces >= 0 && n != faces)
    return std::to_string(n) + " labels, expected " + std::to_string(faces);
  return "";
}

std::set<std::string> unexpected_entries(const fs::path& dir,
                                         const std::set<std::string>& expected) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!expected.count(name)) out.insert(name);
  }
  return out;
}

std::string check_output(const fs::path& p, long rows) {
  if (!fs::exists(p)) return "missing";
  if (fs::is_directory(p)) {  // a report: every file in it
    int n = 0;
    for (const auto& e : fs::recursive_directory_iterator(p)) {
      if (!e.is_regular_file()) continue;
      ++n;
      const std::string problem = check_output(e.path());
      if (!problem.empty()) return e.path().filename().string() + ": " + problem;
    }
    return n > 0 ? "" : "empty directory";
  }
  const std::string ext = p.extension().string();
  if (ext == ".csv") return check_csv(p, rows);
  if (ext == ".ply") return check_ply(p, rows);
  if (ext == ".json") return check_json(p);
  if (ext == ".png") return check_png(p);
  if (ext == ".svg") return check_markup(p, "</svg>");
  if (ext == ".html") return check_markup(p, "</html>");
  if (ext == ".seg") return check_seg(p, rows);
  return "no check for extension " + ext;
}

}  // namespace curv::test
