#include "curv/io/write.h"

#include "curv/io/colormap.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"
#include "curv/io/parse.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <type_traits>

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

// `x` with `digits` significant digits (%g style: no trailing zeros), or the shortest round-trip
// text for digits == 0.
template <class T>
void append_digits(std::string& out, T x, int digits) {
  if (digits == 0) {
    if constexpr (std::is_same_v<T, float>)
      append_float(out, x);
    else
      append_number(out, x);
    return;
  }
  char buf[48];
  if (x == T{0} || !std::isfinite(x)) x = T{0};
  const auto res = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, digits);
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

static_assert(std::endian::native == std::endian::little,
              "binary PLY writer assumes little-endian");

// Values written for a vertex without an estimate: finite zeros, never NaN.
double finite_or_zero(double x) { return std::isfinite(x) ? x : 0.0; }

// A finite double as the nearest float, clamped to the float range.
float to_float_clamped(double x) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return static_cast<float>(std::clamp(x, -kMax, kMax));
}

// Whether every coordinate is a float exactly (so writing it as float loses nothing).
bool positions_are_float(const std::vector<Vec3>& positions) {
  for (const Vec3& p : positions)
    for (int k = 0; k < 3; ++k)
      if (static_cast<double>(static_cast<float>(p[k])) != p[k]) return false;
  return true;
}

// One vertex property of a PLY: its name and whether it is written as float (else double).
struct Column {
  std::string name;
  bool single = false;
};

void append_ply_columns(std::string& s, const std::vector<Column>& columns) {
  for (const Column& c : columns)
    s += (c.single ? "property float " : "property double ") + c.name + "\n";
}

// A row of finite values, one per column, ascii (each followed by a blank) or binary.
void append_ply_row(std::string& s, const std::vector<Column>& columns,
                    const std::vector<double>& row, bool ascii) {
  for (std::size_t k = 0; k < row.size(); ++k) {
    if (columns[k].single) {
      const float x = to_float_clamped(row[k]);
      if (ascii) {
        append_float(s, x);
        s += ' ';
      } else {
        append_binary(s, x);
      }
    } else if (ascii) {
      append_number(s, row[k]);
      s += ' ';
    } else {
      append_binary(s, row[k]);
    }
  }
}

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
  static const char* kNames[] = {"x",  "y",   "z",   "nx",  "ny",  "nz",  "k1",
                                 "k2", "d1x", "d1y", "d1z", "d2x", "d2y", "d2z"};
  const bool float_positions = options.single_precision || positions_are_float(surface.positions);
  const bool se = field.standard_error.size() == field.vertices.size();
  std::vector<Column> columns;
  for (const char* n : kNames)
    columns.push_back({n, options.single_precision || (float_positions && columns.size() < 3)});
  if (deriv)
    for (const char* n : {"a", "b", "c", "d"}) columns.push_back({n, options.single_precision});
  if (se)
    for (const char* n : {"se_k1", "se_k2"}) columns.push_back({n, options.single_precision});
  columns.push_back({"quality", options.single_precision});
  ChunkedFile out(path);
  std::string& s = out.buf();
  s += "ply\nformat ";
  s += options.ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  s += "comment curv curvature: k1 >= k2 signed, outward normals, quality = mean curvature\n";
  s += "element vertex ";
  append_int(s, surface.num_vertices());
  s += '\n';
  append_ply_columns(s, columns);
  s += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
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
      row.insert(row.end(),
                 {v.k1, v.k2, v.d1.x(), v.d1.y(), v.d1.z(), v.d2.x(), v.d2.y(), v.d2.z()});
    } else {
      row.insert(row.end(), 8, 0.0);
    }
    if (deriv) row.insert(row.end(), v.dcurv.begin(), v.dcurv.end());
    if (se) {
      const auto& e = field.standard_error[i];
      row.insert(row.end(), {has ? double{e[0]} : 0.0, has ? double{e[1]} : 0.0});
    }
    row.push_back(has ? v.mean() : 0.0);
    std::array<unsigned char, 3> rgb =
        has ? diverging_color(v.mean(), limit) : std::array<unsigned char, 3>{128, 128, 128};
    for (auto& x : row) x = finite_or_zero(x);
    append_ply_row(s, columns, row, options.ascii);
    if (options.ascii) {
      append_int(s, rgb[0]);
      s += ' ';
      append_int(s, rgb[1]);
      s += ' ';
      append_int(s, rgb[2]);
      s += '\n';
    } else {
      s.append(reinterpret_cast<const char*>(rgb.data()), 3);
    }
  }
  append_ply_faces(out, surface, options.ascii);
  out.commit();
}

void write_curvature_csv(const std::string& path, const CurvatureField& field,
                         const CurvatureCsvOptions& options) {
  const int digits = options.precision;
  if (digits < 0 || digits > 17)
    throw UsageError("write_curvature_csv: precision " + std::to_string(digits) + " outside 0..17");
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
    const double vals[11] = {v.k1,     v.k2,     v.d1.x(),     v.d1.y(),     v.d1.z(),    v.d2.x(),
                             v.d2.y(), v.d2.z(), v.normal.x(), v.normal.y(), v.normal.z()};
    for (int k = 0; k < 11; ++k) {
      append_digits(s, (has || k >= 8) ? finite_or_zero(vals[k]) : 0.0, digits);
      s += ',';
    }
    if (deriv)
      for (double c : v.dcurv) {
        append_digits(s, has ? finite_or_zero(c) : 0.0, digits);
        s += ',';
      }
    if (se)
      for (float e : field.standard_error[i]) {
        append_digits(s, has ? e : 0.0f, digits);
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
  if (d.iterations.size() != n || d.sigma.size() != n || d.mean_weight.size() != n ||
      d.samples.size() != n)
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
                       const std::vector<Vec3>& normals, bool ascii, bool single_precision) {
  if (normals.size() != surface.positions.size())
    throw UsageError("write_normals_ply: one normal per vertex is required");
  const bool float_positions = single_precision || positions_are_float(surface.positions);
  std::vector<Column> columns;
  for (const char* n : {"x", "y", "z", "nx", "ny", "nz"})
    columns.push_back({n, single_precision || (float_positions && columns.size() < 3)});
  ChunkedFile out(path);
  std::string& s = out.buf();
  s += "ply\nformat ";
  s += ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  s += "element vertex ";
  append_int(s, surface.num_vertices());
  s += '\n';
  append_ply_columns(s, columns);
  append_ply_face_header(s, surface);
  s += "end_header\n";
  std::vector<double> row(6);
  for (int i = 0; i < surface.num_vertices(); ++i) {
    out.spill();
    row = {surface.positions[i].x(),       surface.positions[i].y(),
           surface.positions[i].z(),       finite_or_zero(normals[i].x()),
           finite_or_zero(normals[i].y()), finite_or_zero(normals[i].z())};
    append_ply_row(s, columns, row, ascii);
    if (ascii) s.back() = '\n';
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
        const double x =
            t < 0.5 ? a[k] + (b[k] - a[k]) * 2 * t : b[k] + (c[k] - b[k]) * (2 * t - 1);
        rgb[k] = static_cast<unsigned char>(std::lround(255.0 * x));
      }
    }
    append_binary(s, std::isfinite(v) ? v : 0.0);
    s.append(reinterpret_cast<const char*>(rgb), 3);
  }
  append_ply_faces(out, surface, false);
  out.commit();
}

void write_truth_csv(const std::string& path, const std::vector<TruthVertex>& truth) {
  std::string s = "k1,k2,nx,ny,nz,d1x,d1y,d1z,d2x,d2y,d2z,interior,a,b,c,d,dcurv_valid\n";
  for (const auto& t : truth) {
    const double vals[11] = {t.k1,     t.k2,     t.normal.x(), t.normal.y(), t.normal.z(), t.d1.x(),
                             t.d1.y(), t.d1.z(), t.d2.x(),     t.d2.y(),     t.d2.z()};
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

}  // namespace curv
