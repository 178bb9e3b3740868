#include "options.h"

#include "curv/core/error.h"
#include "curv/normals/normals.h"
#include "curv/render/lines.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace curv::frontend {

namespace {

std::string flag(std::string_view name) { return "--" + std::string(name); }

bool as_flag(const Value& v) { return std::get<bool>(v); }
long long as_integer(const Value& v) { return std::get<long long>(v); }
double as_number(const Value& v) { return std::get<double>(v); }
const std::string& as_text(const Value& v) { return std::get<std::string>(v); }

//! An integer in [lo, hi]. \throw UsageError naming the flag.
int integer_in(const Value& v, std::string_view name, long long lo, long long hi) {
  const long long x = as_integer(v);
  if (x < lo || x > hi)
    throw UsageError(flag(name) + " " + std::to_string(x) + ": expected an integer in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(x);
}

//! A finite number that is > 0 (`strict`) or >= 0. \throw UsageError naming the flag.
double non_negative(const Value& v, std::string_view name, bool strict) {
  const double x = as_number(v);
  if (!std::isfinite(x) || x < 0.0 || (strict && x == 0.0))
    throw UsageError(flag(name) + " " + format_value(v) + ": expected a number " +
                     (strict ? "> 0" : ">= 0"));
  return x;
}
double positive(const Value& v, std::string_view name) { return non_negative(v, name, true); }

//! A finite number in [lo, hi] (or the open interval when `open`).
double number_in(const Value& v, std::string_view name, double lo, double hi, bool open) {
  const double x = as_number(v);
  const bool inside = open ? (x > lo && x < hi) : (x >= lo && x <= hi);
  if (!std::isfinite(x) || !inside)
    throw UsageError(flag(name) + " " + format_value(v) + ": expected a number in " +
                     (open ? "(" : "[") + format_value(lo) + ", " + format_value(hi) +
                     (open ? ")" : "]"));
  return x;
}

//! "a,b,c" as finite numbers. \throw UsageError naming the flag.
std::vector<double> numbers(const std::string& text, std::string_view name) {
  std::vector<double> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, comma - start);
    const Value v = parse_value(Kind::number, part, name);
    if (!std::isfinite(as_number(v)))
      throw UsageError(flag(name) + " " + text + ": '" + part + "' is not a finite number");
    out.push_back(as_number(v));
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::string format_value(const Value& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const long long* i = std::get_if<long long>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, *d);
    return std::string(buf, r.ptr);
  }
  return std::get<std::string>(v);
}

Value parse_value(Kind kind, std::string_view text, std::string_view name) {
  switch (kind) {
    case Kind::flag:
      if (text == "true" || text == "1") return true;
      if (text == "false" || text == "0") return false;
      throw UsageError(flag(name) + ": expected true or false, not '" + std::string(text) + "'");
    case Kind::integer: {
      long long x = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
      if (r.ec != std::errc() || r.ptr != text.data() + text.size() || text.empty())
        throw UsageError(flag(name) + " " + std::string(text) + ": expected an integer");
      return x;
    }
    case Kind::number: {
      double x = 0.0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
      if (r.ec != std::errc() || r.ptr != text.data() + text.size() || text.empty())
        throw UsageError(flag(name) + " " + std::string(text) + ": expected a number");
      return x;
    }
    case Kind::text:
    case Kind::number_or_text: return std::string(text);
  }
  return std::string(text);
}

std::string_view python_type(Kind kind) {
  switch (kind) {
    case Kind::flag: return "bool";
    case Kind::integer: return "int";
    case Kind::number: return "float";
    case Kind::text: return "str";
    case Kind::number_or_text: return "Union[float, str]";
  }
  return "str";
}

std::string python_keyword(std::string_view name) {
  std::string k(name);
  std::replace(k.begin(), k.end(), '-', '_');
  return k;
}

void apply_normals_spec(const std::string& spec, EstimateOptions& o) {
  if (spec.rfind("robust", 0) == 0) {
    o.normals.method = NormalMethod::automatic;
    if (spec == "robust") {
      o.robust.refine_normals = std::max(1, o.robust.refine_normals);
    } else if (spec.size() > 7 && spec[6] == ':') {
      int n = -1;
      const auto r = std::from_chars(spec.data() + 7, spec.data() + spec.size(), n);
      if (r.ec != std::errc() || r.ptr != spec.data() + spec.size() || n < 0 || n > 100)
        throw UsageError("--normals " + spec + ": expected robust or robust:N with 0 <= N <= 100");
      o.robust.refine_normals = n;
    } else {
      throw UsageError("--normals " + spec + ": expected robust or robust:N");
    }
    o.robust_input_normals = true;
    return;
  }
  o.normals.method = parse_normal_method(spec);
  o.robust_input_normals = false;
}

// Rows as captureless lambdas: each reads its field for the default and checks what it stores.
#define CURV_GET(...) []([[maybe_unused]] const T& t) -> Value { return __VA_ARGS__; }
#define CURV_SET(...) []([[maybe_unused]] T& t, [[maybe_unused]] const Value& v) { __VA_ARGS__; }

const Table<EstimateTarget>& estimate_options() {
  using T = EstimateTarget;
  static const std::string_view R = "Robust estimator", B = "Baselines";
  static const Table<T> table = {
      {"paper", "", R, Kind::flag,
       "robust: the paper's exact settings (region 3x, pure 1/d^2 prior, no normal refinement) "
       "instead of the project's defaults",
       "", CURV_GET(false), CURV_SET(if (as_flag(v)) t.options.robust = RobustOptions::paper())},
      {"region-scale", "", R, Kind::number_or_text,
       "robust: operating radius / mean 6-NN distance, or auto: the re-estimation passes choose "
       "each vertex's radius from the data (see robust.h)",
       "", CURV_GET(format_value(t.options.robust.region_scale)), CURV_SET({
         const std::string& s = as_text(v);
         if (s == "auto") {
           t.options.robust.adapt_refinement_region();
           return;
         }
         double x = 0.0;
         const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
         if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !(x > 0.0) || !std::isfinite(x))
           throw UsageError("--region-scale " + s + ": expected a number > 0 or auto");
         t.options.robust.region_scale = x;
       })},
      {"refine-region-scale", "", R, Kind::number,
       "robust: operating radius / mean 6-NN distance of the normal re-estimation passes (0: "
       "that of the final fit)",
       "", CURV_GET(t.options.robust.refine_region_scale), CURV_SET({
         const double x = non_negative(v, "refine-region-scale", false);
         if (x > 0.0) t.options.robust.refine_region_scale = x;
       })},
      {"refine-sampling", "", R, Kind::text,
       "robust: all-pairs or edges, the samples of the normal re-estimation passes", "",
       CURV_GET(std::string(t.options.robust.refine_edges ? "edges" : "all-pairs")),
       CURV_SET(t.options.robust.refine_edges =
                    parse_robust_sampling(as_text(v)) == RobustSampling::edges)},
      {"refine-curvature-radius", "", R, Kind::number,
       "robust: bound of the re-estimation radius in radii of curvature (0: none)", "",
       CURV_GET(t.options.robust.refine_curvature_radius),
       CURV_SET(t.options.robust.refine_curvature_radius =
                    non_negative(v, "refine-curvature-radius", false))},
      {"refine-noise-radius", "", R, Kind::number,
       "robust: bound of the re-estimation radius in sigma / |k| (0: none)", "",
       CURV_GET(t.options.robust.refine_noise_radius),
       CURV_SET(t.options.robust.refine_noise_radius =
                    non_negative(v, "refine-noise-radius", false))},
      {"wide-region-scale", "", R, Kind::number,
       "robust: largest radius / mean 6-NN distance of the wide normal step after each "
       "re-estimation pass (0: no wide step)",
       "", CURV_GET(t.options.robust.wide_region_scale),
       CURV_SET(t.options.robust.wide_region_scale = non_negative(v, "wide-region-scale", false))},
      {"wide-curvature-radius", "", R, Kind::number,
       "robust: bound of the wide step's radius in radii of curvature (0: none)", "",
       CURV_GET(t.options.robust.wide_curvature_radius),
       CURV_SET(t.options.robust.wide_curvature_radius =
                    non_negative(v, "wide-curvature-radius", false))},
      {"wide-noise-radius", "", R, Kind::number,
       "robust: bound of the wide step's radius in sigma / |k| (0: none)", "",
       CURV_GET(t.options.robust.wide_noise_radius),
       CURV_SET(t.options.robust.wide_noise_radius = non_negative(v, "wide-noise-radius", false))},
      {"max-iterations", "", R, Kind::integer, "robust: IRLS iteration cap", "",
       CURV_GET(static_cast<long long>(t.options.robust.max_iterations)),
       CURV_SET(t.options.robust.max_iterations = integer_in(v, "max-iterations", 1, 100000))},
      {"leverage-cutoff", "", R, Kind::number,
       "robust: zero weight beyond this many sigmas (0: off)", "",
       CURV_GET(t.options.robust.leverage_cutoff),
       CURV_SET(t.options.robust.leverage_cutoff = non_negative(v, "leverage-cutoff", false))},
      {"prior-offset", "", R, Kind::number,
       "robust: constant term of the distance prior (paper: 0)", "",
       CURV_GET(t.options.robust.prior_offset),
       CURV_SET(t.options.robust.prior_offset = non_negative(v, "prior-offset", false))},
      {"residual-scaling", "", R, Kind::text, "robust: none (paper) or length", "",
       CURV_GET(std::string(name_of(t.options.robust.residual_scaling))),
       CURV_SET(t.options.robust.residual_scaling = parse_residual_scaling(as_text(v)))},
      {"normal-weight", "", R, Kind::text, "robust: neighbour weights of the normal re-estimation",
       "", CURV_GET(std::string(name_of(t.options.robust.normal_weight))),
       CURV_SET(t.options.robust.normal_weight = parse_robust_normal_weight(as_text(v)))},
      {"normal-model", "", R, Kind::text, "robust: normal-field model of the re-estimation", "",
       CURV_GET(std::string(name_of(t.options.robust.normal_model))),
       CURV_SET(t.options.robust.normal_model = parse_robust_normal_model(as_text(v)))},
      {"radius", "", B, Kind::number,
       "normal-cycle-ball: radius as a multiple of the mean edge length", "",
       CURV_GET(t.options.normal_cycle_ball.radius),
       CURV_SET(t.options.normal_cycle_ball.radius = positive(v, "radius"))},
      {"radius-abs", "", B, Kind::number,
       "normal-cycle-ball: absolute radius (overrides --radius; 0: unset)", "",
       CURV_GET(t.options.normal_cycle_ball.radius_abs),
       CURV_SET(t.options.normal_cycle_ball.radius_abs = non_negative(v, "radius-abs", false))},
      {"ball-bound", "", B, Kind::number,
       "normal-cycle-ball: a ball holding more than this many times the edges of a regular "
       "mesh's ball of its radius is cut (status truncated; 0: never)",
       "", CURV_GET(t.options.normal_cycle_ball.ball_bound),
       CURV_SET(t.options.normal_cycle_ball.ball_bound = non_negative(v, "ball-bound", false))},
      {"k", "", B, Kind::integer, "cubic on point clouds: neighbours", "",
       CURV_GET(static_cast<long long>(t.options.cubic.k)),
       CURV_SET(t.options.cubic.k = integer_in(v, "k", 3, 10000))},
      {"rings", "", B, Kind::integer, "cubic on meshes: neighbourhood rings", "",
       CURV_GET(static_cast<long long>(t.options.cubic.rings)),
       CURV_SET(t.options.cubic.rings = integer_in(v, "rings", 1, 10))},
      {"threads", "j", "", Kind::integer, "Threads (0: all cores); results do not depend on it", "",
       CURV_GET(static_cast<long long>(t.run.threads)),
       CURV_SET(t.run.threads = integer_in(v, "threads", 0, 4096))},
      // Last: robust[:N] reads the refinement passes the rows above configured.
      {"normals", "", "", Kind::text,
       "Input normals: auto (file's, else max / pca), input, max (Max 1999), area, angle, pca, "
       "or robust[:N] (N passes of the paper's section 3 re-estimation; robust: its refinement "
       "passes)",
       "", CURV_GET(std::string("auto")), CURV_SET(apply_normals_spec(as_text(v), t.options))},
  };
  return table;
}

const Table<segment::SegmentOptions>& segment_options() {
  using T = segment::SegmentOptions;
  static const Table<T> table = {
      {"clusters", "k", "", Kind::integer, "K-means clusters K", "",
       CURV_GET(static_cast<long long>(t.clusters)),
       CURV_SET(t.clusters = integer_in(v, "clusters", 1, 1000000))},
      {"regions", "r", "", Kind::integer, "Merge down to R regions (0: by the threshold)",
       "merge-threshold", CURV_GET(static_cast<long long>(t.regions)),
       CURV_SET(t.regions = integer_in(v, "regions", 0, std::numeric_limits<int>::max()))},
      {"merge-threshold", "t", "", Kind::number, "Merge while the cheapest pair costs less", "",
       CURV_GET(t.merge_threshold),
       CURV_SET(t.merge_threshold = non_negative(v, "merge-threshold", false))},
      {"sharp-angle", "", "", Kind::number, "Dihedral angle (degrees) above which an edge is sharp",
       "", CURV_GET(t.sharp_angle),
       CURV_SET(t.sharp_angle = number_in(v, "sharp-angle", 0.0, 180.0, false))},
      {"curvature-scale", "", "", Kind::number, "s of the descriptor tanh(k L / s)", "",
       CURV_GET(t.curvature_scale), CURV_SET(t.curvature_scale = positive(v, "curvature-scale"))},
      {"no-rectify", "", "", Kind::flag, "Skip boundary rectification", "", CURV_GET(!t.rectify),
       CURV_SET(t.rectify = !as_flag(v))},
      {"seed", "", "", Kind::integer, "Seed of the k-means++ draws", "",
       CURV_GET(static_cast<long long>(t.seed)), CURV_SET({
         if (as_integer(v) < 0) throw UsageError("--seed: expected an integer >= 0");
         t.seed = static_cast<std::uint64_t>(as_integer(v));
       })},
      {"threads", "j", "", Kind::integer, "Threads (0: all cores); results do not depend on it", "",
       CURV_GET(static_cast<long long>(t.threads)),
       CURV_SET(t.threads = integer_in(v, "threads", 0, 4096))},
  };
  return table;
}

const Table<RenderRequest>& render_options() {
  using T = RenderRequest;
  static const Table<T> table = {
      {"size", "", "", Kind::text, "Image size WxH", "",
       CURV_GET(std::to_string(t.width) + "x" + std::to_string(t.height)), CURV_SET({
         const std::string& s = as_text(v);
         const size_t x = s.find_first_of("xX");
         int w = 0, h = 0;
         const char* end = s.data() + s.size();
         const bool ok = x != std::string::npos &&
                         std::from_chars(s.data(), s.data() + x, w).ptr == s.data() + x &&
                         std::from_chars(s.data() + x + 1, end, h).ptr == end && x > 0 &&
                         x + 1 < s.size();
         if (!ok) throw UsageError("--size " + s + ": expected WxH, e.g. 820x668");
         if (w < 1 || h < 1 || w > 16384 || h > 16384)
           throw UsageError("--size " + s + ": width and height must be in 1..16384");
         t.width = w;
         t.height = h;
       })},
      {"view", "", "", Kind::text, "Orbit view AZ,EL[,DIST] (degrees, bounding-sphere radii)",
       "lookat", CURV_GET(t.view), CURV_SET({
         const auto n = numbers(as_text(v), "view");
         if (n.size() < 2 || n.size() > 3) throw UsageError("--view: expected AZ,EL[,DIST]");
         if (n.size() == 3 && !(n[2] > 1.0))
           throw UsageError("--view: DIST (in bounding-sphere radii) must exceed 1");
         t.view = as_text(v);
       })},
      {"lookat", "", "", Kind::text, "Look-at view EX,EY,EZ,CX,CY,CZ (world units)", "",
       CURV_GET(t.lookat), CURV_SET({
         if (numbers(as_text(v), "lookat").size() != 6)
           throw UsageError("--lookat: expected EX,EY,EZ,CX,CY,CZ");
         t.lookat = as_text(v);
       })},
      {"up", "", "", Kind::text,
       "Up axis x, y or z: orbits (--view, --views) turn about it and it is the screen's up "
       "(the default view of y or x: from the front, +z or +y)",
       "", CURV_GET(t.up), CURV_SET({
         if (as_text(v) != "x" && as_text(v) != "y" && as_text(v) != "z")
           throw UsageError("--up " + as_text(v) + ": expected x, y or z");
         t.up = as_text(v);
       })},
      // After --view and --lookat: the sweep is refused with either.
      {"views", "", "", Kind::text,
       "View sweep: N views evenly spread on the view sphere, or ring:N[:ELEV] around the up "
       "axis (ELEV degrees, default 20); -o out.png writes out_000.png ... and a camera JSON "
       "per view (out_000.json)",
       "", CURV_GET(t.views), CURV_SET({
         parse_views(as_text(v));  // throws for a bad sweep
         if (!t.view.empty()) throw UsageError("--views and --view exclude each other");
         if (!t.lookat.empty()) throw UsageError("--views and --lookat exclude each other");
         t.views = as_text(v);
       })},
      {"fov", "", "", Kind::number, "Vertical field of view (degrees)", "", CURV_GET(t.fov),
       CURV_SET(t.fov = number_in(v, "fov", 1.0, 170.0, true))},
      {"lines", "", "", Kind::text, "contours,suggestive,ridges,valleys,apparent,boundaries", "",
       CURV_GET(t.lines), CURV_SET({
         const std::string& s = as_text(v);
         size_t start = 0;
         while (start <= s.size()) {
           const size_t comma = std::min(s.find(',', start), s.size());
           render::parse_line_type(s.substr(start, comma - start));  // throws for a bad name
           start = comma + 1;
         }
         t.lines = s;
       })},
      {"sc-threshold", "", "", Kind::number,
       "Suggestive-contour threshold t (test D/(n.v) > t/fs^2)", "", CURV_GET(t.sc_threshold),
       CURV_SET(t.sc_threshold = non_negative(v, "sc-threshold", false))},
      {"ar-threshold", "", "", Kind::number, "Apparent-ridge threshold AR (keep q1 > AR/fs)", "",
       CURV_GET(t.ar_threshold), CURV_SET(t.ar_threshold = non_negative(v, "ar-threshold", false))},
      {"no-fade", "", "", Kind::flag,
       "Draw suggestive contours, ridges and apparent ridges without fading", "", CURV_GET(!t.fade),
       CURV_SET(t.fade = !as_flag(v))},
      {"feature-size", "", "", Kind::number_or_text,
       "auto (rtsc's 1%/k10 rule) or a length in world units", "",
       CURV_GET(t.feature_size > 0.0 ? format_value(t.feature_size) : std::string("auto")),
       CURV_SET({
         const std::string& s = as_text(v);
         if (s == "auto") {
           t.feature_size = 0.0;
           return;
         }
         double x = 0.0;
         const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
         if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !(x > 0.0) || !std::isfinite(x))
           throw UsageError("--feature-size: 'auto' or a positive number");
         t.feature_size = x;
       })},
      {"shade", "", "", Kind::text, "Surface shading: none, lambert, toon", "", CURV_GET(t.shade),
       CURV_SET({
         render::parse_shading(as_text(v));  // throws for a bad name
         t.shade = as_text(v);
       })},
      {"line-width", "", "", Kind::number, "Line width in pixels", "", CURV_GET(t.line_width),
       CURV_SET({
         const double x = as_number(v);
         if (!(x > 0.0) || x > 100.0) throw UsageError("--line-width must be in (0, 100]");
         t.line_width = x;
       })},
      {"supersample", "", "", Kind::integer, "Draw at N x the size and filter down", "",
       CURV_GET(static_cast<long long>(t.supersample)),
       CURV_SET(t.supersample = integer_in(v, "supersample", 1, 4))},
      {"colors", "", "", Kind::flag, "Each line type in its own colour", "", CURV_GET(t.colors),
       CURV_SET(t.colors = as_flag(v))},
      {"normals", "", "", Kind::text, "Normals: auto, input, max, area, angle", "",
       CURV_GET(t.normals), CURV_SET({
         parse_normal_method(as_text(v));  // throws for a bad name
         t.normals = as_text(v);
       })},
      {"threads", "j", "", Kind::integer, "Threads (0: all cores); results do not depend on it", "",
       CURV_GET(static_cast<long long>(t.threads)),
       CURV_SET(t.threads = integer_in(v, "threads", 0, 4096))},
  };
  return table;
}

render::RenderSettings render_settings(const RenderRequest& r) {
  render::RenderSettings settings;
  settings.lines.enabled.fill(false);
  size_t start = 0;
  while (start <= r.lines.size()) {
    const size_t comma = std::min(r.lines.find(',', start), r.lines.size());
    settings.lines
        .enabled[static_cast<int>(render::parse_line_type(r.lines.substr(start, comma - start)))] =
        true;
    start = comma + 1;
  }
  settings.lines.sc_threshold = r.sc_threshold;
  settings.lines.ar_threshold = r.ar_threshold;
  settings.lines.fade = r.fade;
  settings.lines.threads = r.threads;
  settings.lines.feature_size = r.feature_size;
  settings.draw.shading = render::parse_shading(r.shade);
  settings.draw.line_width = r.line_width;
  settings.draw.supersample = r.supersample;
  settings.draw.colored = r.colors;
  return settings;
}

bool needs_derivatives(const render::RenderSettings& settings) {
  const auto& on = settings.lines.enabled;
  return on[static_cast<int>(render::LineType::suggestive)] ||
         on[static_cast<int>(render::LineType::ridge)] ||
         on[static_cast<int>(render::LineType::valley)];
}

render::ViewSweep parse_views(std::string_view text) {
  const std::string t(text);
  const std::string expected = "--views " + t + ": expected N, ring:N or ring:N:ELEV (N >= 1)";
  render::ViewSweep sweep;
  std::string_view count = text;
  if (text.rfind("ring:", 0) == 0) {
    sweep.kind = render::ViewSweep::Kind::ring;
    count = text.substr(5);
    const size_t colon = count.find(':');
    if (colon != std::string_view::npos) {
      const std::string_view elev = count.substr(colon + 1);
      count = count.substr(0, colon);
      double e = 0.0;
      const auto r = std::from_chars(elev.data(), elev.data() + elev.size(), e);
      if (elev.empty() || r.ec != std::errc() || r.ptr != elev.data() + elev.size())
        throw UsageError(expected);
      if (!(e >= -90.0 && e <= 90.0))
        throw UsageError("--views " + t + ": ELEV must be in [-90, 90] degrees");
      sweep.elevation = e;
    }
  }
  int n = 0;
  const auto r = std::from_chars(count.data(), count.data() + count.size(), n);
  if (count.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size())
    throw UsageError(expected);
  if (n < 1 || n > 10000) throw UsageError("--views " + t + ": N must be in 1..10000");
  sweep.count = n;
  return sweep;
}

render::Camera make_camera(const RenderRequest& r, const render::BoundingSphere& sphere) {
  const render::UpAxis up = render::parse_up_axis(r.up);
  if (!r.lookat.empty()) {
    const auto v = numbers(r.lookat, "lookat");
    return render::lookat_camera(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]), sphere, r.width,
                                 r.height, r.fov, up);
  }
  const render::OrbitAngles def = render::default_view(up);
  double az = def.azimuth, el = def.elevation, dist = 0.0;
  if (!r.view.empty()) {
    const auto v = numbers(r.view, "view");
    az = v[0];
    el = v[1];
    if (v.size() == 3) dist = v[2] * sphere.radius;
  }
  return render::orbit_camera(sphere, az, el, dist, r.width, r.height, r.fov, up);
}

std::vector<render::Camera> make_cameras(const RenderRequest& r,
                                         const render::BoundingSphere& sphere) {
  if (r.views.empty()) return {make_camera(r, sphere)};
  return render::sweep_cameras(sphere, parse_views(r.views), 0.0, r.width, r.height, r.fov,
                               render::parse_up_axis(r.up));
}

RenderScene make_scene(const Surface& surface, const MeshTopology& topology,
                       const RenderRequest& r) {
  RenderScene s;
  s.normal_options.method = parse_normal_method(r.normals);
  s.normals = vertex_normals(surface, &topology, s.normal_options);
  s.sphere = render::bounding_sphere(surface.positions, surface.faces);
  s.cameras = make_cameras(r, s.sphere);
  s.camera = s.cameras.front();
  return s;
}

void check_render_method(std::string_view method, bool derivatives) {
  const MethodInfo& mi = method_info(parse_method(method));  // throws UsageError for unknown names
  const std::string m(method);
  if (!mi.meshes) throw UsageError("method '" + m + "' does not handle triangle meshes");
  if (derivatives && !mi.derivatives)
    throw UsageError("method '" + m + "' does not estimate curvature derivatives, which " +
                     "suggestive contours, ridges and valleys need (try --lines " +
                     "contours,boundaries)");
}

CurvatureField drawing_curvature(const Surface& surface, const MeshTopology& topology,
                                 const RenderScene& scene, const RenderRequest& r,
                                 std::string_view method, bool derivatives,
                                 const ProgressFn& progress) {
  EstimateOptions eo;
  eo.method = parse_method(method);
  eo.normals = scene.normal_options;
  RunOptions run;
  run.derivatives = derivatives;
  run.threads = r.threads;
  run.progress = progress;
  return estimate_curvature(surface, eo, run, &topology);
}

const Table<GenerateOptions>& generate_options() {
  using T = GenerateOptions;
  static const Table<T> table = {
      {"surface", "s", "", Kind::text, "Analytic surface", "",
       CURV_GET(std::string(name_of(t.surface))),
       CURV_SET(t.surface = parse_analytic_surface(as_text(v)))},
      {"tessellation", "t", "", Kind::text, "regular, irregular, mixed or slivers", "",
       CURV_GET(std::string(name_of(t.tessellation))),
       CURV_SET(t.tessellation = parse_tessellation(as_text(v)))},
      {"vertices", "n", "", Kind::integer, "Target vertex count", "",
       CURV_GET(static_cast<long long>(t.vertices)),
       CURV_SET(t.vertices = integer_in(v, "vertices", 16, 50000000))},
      {"noise", "", "", Kind::number, "Noise as a fraction of the median edge length", "",
       CURV_GET(t.noise), CURV_SET(t.noise = number_in(v, "noise", 0.0, 10.0, false))},
      {"seed", "", "", Kind::integer, "Random seed (tessellation and noise)", "",
       CURV_GET(static_cast<long long>(t.seed)), CURV_SET({
         if (as_integer(v) < 0) throw UsageError("--seed: expected an integer >= 0");
         t.seed = static_cast<std::uint64_t>(as_integer(v));
       })},
      {"slivers", "", "", Kind::number, "slivers: share of near-duplicate vertices, in [0, 0.5]",
       "", CURV_GET(t.sliver_fraction ? *t.sliver_fraction : kDefaultSliverFraction),
       CURV_SET(t.sliver_fraction = as_number(v))},
  };
  return table;
}

#undef CURV_GET
#undef CURV_SET

}  // namespace curv::frontend
