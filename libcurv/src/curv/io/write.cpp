#include "curv/io/write.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"
#include "curv/io/parse.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

namespace curv {

void append_number(std::string& out, double x) {
  char buf[32];
  if (x == 0.0) x = 0.0;  // no "-0"
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}

namespace {

// The shortest text that reads back as the same float.
void append_float(std::string& out, float x) {
  char buf[24];
  if (x == 0.0f || !std::isfinite(x)) x = 0.0f;
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}

void append_int(std::string& out, long long x) {
  char buf[24];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}

template <typename T>
void append_binary(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));  // the suite runs on little-endian machines only (checked below)
}

static_assert(std::endian::native == std::endian::little, "binary PLY writer assumes little-endian");

// Values written for a vertex without an estimate: finite zeros, never NaN.
double finite_or_zero(double x) { return std::isfinite(x) ? x : 0.0; }

// The face element of a PLY header (meshes only).
void append_ply_face_header(std::string& s, const Surface& surface) {
  if (!surface.is_mesh()) return;
  s += "element face ";
  append_int(s, surface.num_faces());
  s += "\nproperty list uchar int vertex_indices\n";
}

// An output file written in chunks of about 1 MiB through a reused buffer, so a large file needs
// no file-sized string: on the project's machines the fresh pages of a 150 MB string (and the
// copies of its growth) cost more than formatting it. The bytes written are the same.
class ChunkedFile {
 public:
  explicit ChunkedFile(const std::string& path) : file_(path) { buf_.reserve(kChunk + 4096); }
  std::string& buf() { return buf_; }
  //! Hands the buffer to the file once it holds a chunk.
  void spill() {
    if (buf_.size() >= kChunk) {
      file_.write(buf_);
      buf_.clear();
    }
  }
  void commit() {
    file_.write(buf_);
    buf_.clear();
    file_.commit();
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;
  AtomicFile file_;
  std::string buf_;
};

// The faces of a PLY body, ascii or binary little-endian.
void append_ply_faces(ChunkedFile& out, const Surface& surface, bool ascii) {
  std::string& s = out.buf();
  for (const auto& f : surface.faces) {
    out.spill();
    if (ascii) {
      s += "3 ";
      for (int k = 0; k < 3; ++k) {
        append_int(s, f[k]);
        s += k < 2 ? ' ' : '\n';
      }
    } else {
      s += static_cast<char>(3);
      for (int k = 0; k < 3; ++k) append_binary<int32_t>(s, f[k]);
    }
  }
}

}  // namespace

double robust_curvature_limit(const CurvatureField& field) {
  std::vector<double> h;
  h.reserve(field.vertices.size());
  for (const auto& v : field.vertices)
    if (status_has_estimate(v.status) && std::isfinite(v.mean())) h.push_back(std::abs(v.mean()));
  if (h.empty()) return 1.0;
  auto it = h.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(h.size() - 1));
  std::nth_element(h.begin(), it, h.end());
  return *it > 0.0 ? *it : 1.0;
}

std::array<unsigned char, 3> diverging_color(double h, double limit) {
  // Blue (concave) - white - red (convex), linear in each half.
  double t = std::clamp(h / limit, -1.0, 1.0);
  const double blue[3] = {0.23, 0.30, 0.75}, red[3] = {0.71, 0.02, 0.15}, white[3] = {0.97, 0.97, 0.97};
  const double* end = t < 0 ? blue : red;
  t = std::abs(t);
  std::array<unsigned char, 3> rgb{};
  for (int i = 0; i < 3; ++i)
    rgb[i] = static_cast<unsigned char>(std::lround(255.0 * ((1 - t) * white[i] + t * end[i])));
  return rgb;
}

void write_off(const std::string& path, const Surface& mesh) {
  ChunkedFile out(path);
  std::string& s = out.buf();
  s += "OFF\n";
  append_int(s, mesh.num_vertices());
  s += ' ';
  append_int(s, mesh.num_faces());
  s += " 0\n";
  for (const auto& p : mesh.positions) {
    out.spill();
    for (int k = 0; k < 3; ++k) {
      append_number(s, p[k]);
      s += k < 2 ? ' ' : '\n';
    }
  }
  for (const auto& f : mesh.faces) {
    out.spill();
    s += "3 ";
    for (int k = 0; k < 3; ++k) {
      append_int(s, f[k]);
      s += k < 2 ? ' ' : '\n';
    }
  }
  out.commit();
}

void write_curvature_ply(const std::string& path, const Surface& surface,
                         const CurvatureField& field, const CurvaturePlyOptions& options) {
  if (field.size() != surface.num_vertices())
    throw UsageError("write_curvature_ply: curvature field and surface sizes differ");
  const bool deriv = options.derivatives && field.has_derivatives;
  static const char* kNames[] = {"x",   "y",   "z",   "nx",  "ny",  "nz",  "k1",  "k2",
                                 "d1x", "d1y", "d1z", "d2x", "d2y", "d2z"};
  ChunkedFile out(path);
  std::string& s = out.buf();
  s += "ply\nformat ";
  s += options.ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  s += "comment curv curvature: k1 >= k2 signed, outward normals, quality = mean curvature\n";
  s += "element vertex ";
  append_int(s, surface.num_vertices());
  s += '\n';
  for (const char* n : kNames) s += std::string("property double ") + n + "\n";
  if (deriv) s += "property double a\nproperty double b\nproperty double c\nproperty double d\n";
  const bool se = field.standard_error.size() == field.vertices.size();
  if (se) s += "property double se_k1\nproperty double se_k2\n";
  s += "property double quality\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n";
  append_ply_face_header(s, surface);
  s += "end_header\n";

  const double limit = robust_curvature_limit(field);
  std::vector<double> row;
  row.reserve(21);
  for (int i = 0; i < surface.num_vertices(); ++i) {
    out.spill();
    const auto& v = field.vertices[i];
    const bool has = status_has_estimate(v.status);
    const Vec3& p = surface.positions[i];
    row.assign({p.x(), p.y(), p.z(), v.normal.x(), v.normal.y(), v.normal.z()});
    if (has) {
      row.insert(row.end(), {v.k1, v.k2, v.d1.x(), v.d1.y(), v.d1.z(), v.d2.x(), v.d2.y(), v.d2.z()});
    } else {
      row.insert(row.end(), 8, 0.0);
    }
    if (deriv) row.insert(row.end(), v.dcurv.begin(), v.dcurv.end());
    if (se) {
      const auto& e = field.standard_error[i];
      row.insert(row.end(), {has ? double{e[0]} : 0.0, has ? double{e[1]} : 0.0});
    }
    row.push_back(has ? v.mean() : 0.0);
    std::array<unsigned char, 3> rgb = has ? diverging_color(v.mean(), limit)
                                           : std::array<unsigned char, 3>{128, 128, 128};
    for (auto& x : row) x = finite_or_zero(x);
    if (options.ascii) {
      for (double x : row) {
        append_number(s, x);
        s += ' ';
      }
      append_int(s, rgb[0]);
      s += ' ';
      append_int(s, rgb[1]);
      s += ' ';
      append_int(s, rgb[2]);
      s += '\n';
    } else {
      for (double x : row) append_binary(s, x);
      s.append(reinterpret_cast<const char*>(rgb.data()), 3);
    }
  }
  append_ply_faces(out, surface, options.ascii);
  out.commit();
}

void write_curvature_csv(const std::string& path, const CurvatureField& field) {
  const bool deriv = field.has_derivatives;
  ChunkedFile out(path);
  std::string& s = out.buf();
  const bool se = field.standard_error.size() == field.vertices.size();
  s += "k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,nx,ny,nz";
  if (deriv) s += ",a,b,c,d";
  if (se) s += ",se_k1,se_k2";
  s += ",status\n";
  for (size_t i = 0; i < field.vertices.size(); ++i) {
    const VertexCurvature& v = field.vertices[i];
    out.spill();
    const bool has = status_has_estimate(v.status);
    const double vals[11] = {v.k1,       v.k2,       v.d1.x(),   v.d1.y(),   v.d1.z(),  v.d2.x(),
                             v.d2.y(),   v.d2.z(),   v.normal.x(), v.normal.y(), v.normal.z()};
    for (int k = 0; k < 11; ++k) {
      append_number(s, (has || k >= 8) ? finite_or_zero(vals[k]) : 0.0);
      s += ',';
    }
    if (deriv)
      for (double c : v.dcurv) {
        append_number(s, has ? finite_or_zero(c) : 0.0);
        s += ',';
      }
    if (se)
      for (float e : field.standard_error[i]) {
        append_float(s, has ? e : 0.0f);
        s += ',';
      }
    s += status_name(v.status);
    s += '\n';
  }
  out.commit();
}

void write_diagnostics_csv(const std::string& path, const CurvatureField& field) {
  const auto& d = field.diagnostics;
  const size_t n = field.vertices.size();
  if (d.iterations.size() != n || d.sigma.size() != n || d.mean_weight.size() != n || d.samples.size() != n)
    throw UsageError("this method records no per-vertex diagnostics");
  std::string s = "iterations,sigma,mean_weight,samples,status\n";
  for (size_t i = 0; i < n; ++i) {
    append_int(s, d.iterations[i]);
    s += ',';
    append_number(s, finite_or_zero(d.sigma[i]));
    s += ',';
    append_number(s, finite_or_zero(d.mean_weight[i]));
    s += ',';
    append_int(s, d.samples[i]);
    s += ',';
    s += status_name(field.vertices[i].status);
    s += '\n';
  }
  write_file_atomically(path, s);
}

void write_normals_ply(const std::string& path, const Surface& surface,
                       const std::vector<Vec3>& normals, bool ascii) {
  if (normals.size() != surface.positions.size())
    throw UsageError("write_normals_ply: one normal per vertex is required");
  ChunkedFile out(path);
  std::string& s = out.buf();
  s += "ply\nformat ";
  s += ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  s += "element vertex ";
  append_int(s, surface.num_vertices());
  s += "\nproperty double x\nproperty double y\nproperty double z\n"
       "property double nx\nproperty double ny\nproperty double nz\n";
  append_ply_face_header(s, surface);
  s += "end_header\n";
  for (int i = 0; i < surface.num_vertices(); ++i) {
    out.spill();
    const double row[6] = {surface.positions[i].x(), surface.positions[i].y(), surface.positions[i].z(),
                           finite_or_zero(normals[i].x()), finite_or_zero(normals[i].y()),
                           finite_or_zero(normals[i].z())};
    for (int k = 0; k < 6; ++k) {
      if (ascii) {
        append_number(s, row[k]);
        s += k < 5 ? ' ' : '\n';
      } else {
        append_binary(s, row[k]);
      }
    }
  }
  append_ply_faces(out, surface, ascii);
  out.commit();
}

void write_scalar_ply(const std::string& path, const Surface& surface,
                      const std::vector<double>& values, double lo, double hi) {
  if (values.size() != surface.positions.size())
    throw UsageError("write_scalar_ply: one value per vertex is required");
  ChunkedFile out(path);
  std::string& s = out.buf();
  s += "ply\nformat binary_little_endian 1.0\nelement vertex ";
  append_int(s, surface.num_vertices());
  s += "\nproperty double x\nproperty double y\nproperty double z\nproperty double quality\n"
       "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  append_ply_face_header(s, surface);
  s += "end_header\n";
  const double span = hi > lo ? hi - lo : 1.0;
  for (int i = 0; i < surface.num_vertices(); ++i) {
    out.spill();
    for (int k = 0; k < 3; ++k) append_binary(s, surface.positions[i][k]);
    const double v = values[i];
    unsigned char rgb[3] = {128, 128, 128};
    if (std::isfinite(v)) {
      // Dark blue -> teal -> yellow, linear in two halves.
      const double t = std::clamp((v - lo) / span, 0.0, 1.0);
      const double a[3] = {0.15, 0.10, 0.45}, b[3] = {0.10, 0.60, 0.55}, c[3] = {0.98, 0.90, 0.15};
      for (int k = 0; k < 3; ++k) {
        const double x = t < 0.5 ? a[k] + (b[k] - a[k]) * 2 * t : b[k] + (c[k] - b[k]) * (2 * t - 1);
        rgb[k] = static_cast<unsigned char>(std::lround(255.0 * x));
      }
    }
    append_binary(s, std::isfinite(v) ? v : 0.0);
    s.append(reinterpret_cast<const char*>(rgb), 3);
  }
  append_ply_faces(out, surface, false);
  out.commit();
}

namespace {

// The whole file (an ifstream read in one piece where it can seek, else streamed).
std::string slurp(std::ifstream& in) {
  std::string text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size >= 0) {
    in.seekg(0, std::ios::beg);
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), size);
    text.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    in.clear();
    std::ostringstream all;
    all << in.rdbuf();
    text = all.str();
  }
  return text;
}

// The cells of one line split at commas into `out`, every '\r' removed (the line is copied into
// `clean` when it holds one, else the cells are views of the line).
void split_csv_line(std::string_view line, std::string& clean, std::vector<std::string_view>& out) {
  out.clear();
  if (line.find('\r') != std::string_view::npos) {
    clean.clear();
    for (char c : line)
      if (c != '\r') clean += c;
    line = clean;
  }
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    if (comma == std::string_view::npos) break;
    out.push_back(line.substr(from, comma - from));
    from = comma + 1;
  }
  out.push_back(line.substr(from));
}

double parse_double(std::string_view tok, const std::string& path, int line) {
  double x = 0;
  const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), x);
  if (res.ec != std::errc() || res.ptr != tok.data() + tok.size() || !std::isfinite(x))
    throw InputError(path + ":" + std::to_string(line) + ": not a finite number: " + detail::quote(tok));
  return x;
}

// The rows after the header, split at commas, read from the file held in memory (no string per
// cell: a 1M-row file has 12M cells). read_csv checks every row's column count first (so that
// error comes before any bad number, wherever it is), then next_row hands the rows out in order
// with their 1-based line numbers (blank lines are skipped, so a row's line is not its index + 2).
class CsvRows {
 public:
  void open(const std::string& path, const std::string& header, std::vector<std::string>& columns) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open file");
    text_ = slurp(in);
    std::string_view line;
    if (!next_line(line)) throw InputError(path + ": empty file");
    split_csv_line(line, clean_, cells_);
    columns.assign(cells_.begin(), cells_.end());
    if (line.substr(0, header.size()) != header)
      throw InputError(path + ":1: unexpected header (expected it to start with '" + header + "')");
    const std::size_t body = pos_;
    const long first_line = line_;
    while (next_line(line)) {
      if (line.empty() || line == "\r") continue;
      // Removing '\r' removes no comma: the cells are the commas + 1.
      const std::size_t found =
          static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
      if (found != columns.size())
        throw InputError(path + ":" + std::to_string(line_) + ": expected " +
                         std::to_string(columns.size()) + " columns, found " +
                         std::to_string(found));
      ++rows_;
    }
    pos_ = body;
    line_ = first_line;
  }
  std::size_t size() const { return rows_; }
  //! The next row's cells (views valid until the next call) and its line; false after the last.
  bool next_row(std::vector<std::string_view>& cells, int& line_number) {
    std::string_view line;
    while (next_line(line)) {
      if (line.empty() || line == "\r") continue;
      split_csv_line(line, clean_, cells);
      line_number = static_cast<int>(line_);
      return true;
    }
    return false;
  }

 private:
  // As std::getline: the next line without its '\n'; false at the end of the text.
  bool next_line(std::string_view& line) {
    const std::string_view text = text_;
    if (pos_ >= text.size()) return false;
    const std::size_t nl = text.find('\n', pos_);
    const std::size_t stop = nl == std::string_view::npos ? text.size() : nl;
    line = text.substr(pos_, stop - pos_);
    pos_ = stop + 1;
    ++line_;
    return true;
  }
  std::string text_, clean_;
  std::vector<std::string_view> cells_;
  std::size_t pos_ = 0, rows_ = 0;
  long line_ = 0;
};

}  // namespace

CurvatureField read_curvature_csv(const std::string& path) {
  std::vector<std::string> cols;
  CsvRows rows;
  rows.open(path, "k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,nx,ny,nz", cols);
  CurvatureField field;
  // k1..nz, then optionally a,b,c,d, then optionally se_k1,se_k2, then status.
  std::string tail;
  for (size_t k = 11; k < cols.size(); ++k) tail += (k > 11 ? "," : "") + cols[k];
  const bool known_tail = tail == "status" || tail == "a,b,c,d,status" ||
                          tail == "se_k1,se_k2,status" || tail == "a,b,c,d,se_k1,se_k2,status";
  if (!known_tail) throw InputError(path + ":1: unexpected columns after nz: '" + tail + "'");
  field.has_derivatives = tail.rfind("a,", 0) == 0;
  const bool has_se = tail.find("se_k1") != std::string::npos;
  const size_t se_at = field.has_derivatives ? 15 : 11;
  field.vertices.resize(rows.size());
  if (has_se) field.standard_error.assign(rows.size(), {0.0f, 0.0f});
  std::vector<std::string_view> cells;
  double x[17];
  int line = 0;
  for (size_t i = 0; rows.next_row(cells, line); ++i) {
    for (size_t k = 0; k + 1 < cols.size(); ++k) x[k] = parse_double(cells[k], path, line);
    auto& v = field.vertices[i];
    v.k1 = x[0];
    v.k2 = x[1];
    v.d1 = Vec3(x[2], x[3], x[4]);
    v.d2 = Vec3(x[5], x[6], x[7]);
    v.normal = Vec3(x[8], x[9], x[10]);
    if (field.has_derivatives) v.dcurv = {x[11], x[12], x[13], x[14]};
    if (has_se)
      field.standard_error[i] = {static_cast<float>(x[se_at]), static_cast<float>(x[se_at + 1])};
    const std::string_view status = cells.back();
    bool known = false;
    for (int s = 0; s < kVertexStatusCount; ++s)
      if (status_name(static_cast<VertexStatus>(s)) == status) {
        v.status = static_cast<VertexStatus>(s);
        known = true;
      }
    if (!known) throw InputError(path + ":" + std::to_string(line) + ": unknown status " + detail::quote(status));
  }
  return field;
}

void write_truth_csv(const std::string& path, const std::vector<TruthVertex>& truth) {
  std::string s = "k1,k2,nx,ny,nz,d1x,d1y,d1z,d2x,d2y,d2z,interior,a,b,c,d,dcurv_valid\n";
  for (const auto& t : truth) {
    const double vals[11] = {t.k1,       t.k2,       t.normal.x(), t.normal.y(), t.normal.z(), t.d1.x(),
                             t.d1.y(),   t.d1.z(),   t.d2.x(),     t.d2.y(),     t.d2.z()};
    for (double x : vals) {
      append_number(s, finite_or_zero(x));
      s += ',';
    }
    s += t.interior ? "1," : "0,";
    for (double c : t.dcurv) {
      append_number(s, t.has_dcurv ? finite_or_zero(c) : 0.0);
      s += ',';
    }
    s += t.has_dcurv ? "1\n" : "0\n";
  }
  write_file_atomically(path, s);
}

std::vector<TruthVertex> read_truth_csv(const std::string& path) {
  std::vector<std::string> cols;
  CsvRows rows;
  rows.open(path, "k1,k2,nx,ny,nz,d1x,d1y,d1z,d2x,d2y,d2z,interior", cols);
  if (cols.size() != 17) throw InputError(path + ":1: unexpected column count");
  std::vector<TruthVertex> truth(rows.size());
  std::vector<std::string_view> cells;
  double x[17];
  int line = 0;
  for (size_t i = 0; rows.next_row(cells, line); ++i) {
    for (size_t k = 0; k < 17; ++k) x[k] = parse_double(cells[k], path, line);
    auto& t = truth[i];
    t.k1 = x[0];
    t.k2 = x[1];
    t.normal = Vec3(x[2], x[3], x[4]);
    t.d1 = Vec3(x[5], x[6], x[7]);
    t.d2 = Vec3(x[8], x[9], x[10]);
    t.interior = x[11] != 0.0;
    t.dcurv = {x[12], x[13], x[14], x[15]};
    t.has_dcurv = x[16] != 0.0;
  }
  return truth;
}

}  // namespace curv
