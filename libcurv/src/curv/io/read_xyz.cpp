// XYZ reader: one point per line, "x y z" or "x y z nx ny nz", the same column count on every
// line; `#` comments and blank lines allowed. Always a point cloud.
#include "curv/io/parse.h"

#include <climits>
#include <cmath>
#include <string>

namespace curv::detail {

void parse_xyz(const Context& ctx, Parsed& out) {
  out.format = "xyz";
  Surface& s = out.surface;
  s.kind = SurfaceKind::point_cloud;

  // Upper bound on the points: lines that do not start with '#' (for reservation and budget).
  std::size_t lines_upper = 0;
  for (std::size_t pos = 0; pos < ctx.data.size();) {
    std::size_t i = pos;
    while (i < ctx.data.size() && is_blank(ctx.data[i])) ++i;
    if (i < ctx.data.size() && ctx.data[i] != '#' && ctx.data[i] != '\n') ++lines_upper;
    const std::size_t nl = ctx.data.find('\n', i);
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  ctx.require_memory(0, static_cast<long double>(lines_upper) * (kBytesPerVertex + kBytesPerNormal),
                     "the file's " + counted(static_cast<long long>(lines_upper), "line", "lines"));
  s.positions.reserve(lines_upper);

  LineReader lines(ctx.data, bom_length(ctx.data));
  std::string_view line;
  std::string_view tok[7];
  std::size_t columns = 0;
  long first_line = 0;
  while (lines.next_content(line)) {
    const long ln = lines.line();
    const std::size_t n = split_tokens(line, tok, 6);
    if (columns == 0) {
      if (n != 3 && n != 6)
        ctx.fail_line(ln, "expected 3 (x y z) or 6 (x y z nx ny nz) values, found " +
                              (n > 6 ? std::string("more than 6") : std::to_string(n)));
      columns = n;
      first_line = ln;
      if (columns == 6) s.normals.reserve(lines_upper);
    } else if (n != columns) {
      ctx.fail_line(ln, "found " + (n > 6 ? std::string("more than 6") : std::to_string(n)) +
                            " values, expected " + std::to_string(columns) + " as on line " +
                            std::to_string(first_line));
    }
    double v[6];
    for (std::size_t k = 0; k < n; ++k) {
      if (!parse_double(tok[k], v[k]))
        ctx.fail_line(ln, "expected a number, found " + quote(tok[k]));
      if (!std::isfinite(v[k]))
        ctx.fail_line(ln, std::string(k < 3 ? "non-finite coordinate " : "non-finite normal ") +
                              quote(tok[k]));
    }
    if (s.positions.size() == static_cast<std::size_t>(INT_MAX))
      ctx.fail_line(ln, "too many points");
    s.positions.emplace_back(v[0], v[1], v[2]);
    if (columns == 6) s.normals.emplace_back(v[3], v[4], v[5]);
  }
  if (s.positions.empty()) ctx.fail("no points");
}

}  // namespace curv::detail
