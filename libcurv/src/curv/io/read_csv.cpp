#include "curv/io/read_csv.h"

#include "curv/core/error.h"
#include "curv/io/parse.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

namespace curv {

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
    throw InputError(path + ":" + std::to_string(line) +
                     ": not a finite number: " + detail::quote(tok));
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
  if (!known_tail)
    throw InputError(path + ":1: unexpected columns after nz: " + detail::quote(tail));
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
    if (!known)
      throw InputError(path + ":" + std::to_string(line) + ": unknown status " +
                       detail::quote(status));
  }
  return field;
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
