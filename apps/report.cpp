// The `curv compare -o REPORT_DIR` report: pictures, tables, report.json and index.html.
#include "report.h"

#include "report_html.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/io/atomic_file.h"
#include "curv/io/write.h"
#include "curv/normals/normals.h"
#include "curv/render/colormap.h"
#include "curv/render/render.h"
#include "curv/render/sheet.h"

#if __has_include("curv/segment/segment.h")
#include "curv/segment/palette.h"
#include "curv/segment/segment.h"
#define CURV_REPORT_SEGMENTS 1
#else
#define CURV_REPORT_SEGMENTS 0
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>

namespace curv::app {

namespace fs = std::filesystem;
using nlohmann::json;

bool report_has_segments() { return CURV_REPORT_SEGMENTS != 0; }

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSupersample = 2;          // every panel is drawn at 2x and filtered down
constexpr double kMapLineWidth = 1.5;    // silhouettes over the colour maps
constexpr double kDrawingLineWidth = 2.0;
constexpr double kBorderLineWidth = 1.5;  // region borders of the segmentations

std::string fmt(double x, const char* f = "%.4g") {
  if (!std::isfinite(x)) return "-";
  if (x == 0.0) x = 0.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string percent(double fraction) { return fmt(100.0 * fraction, "%.2f"); }

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::vector<double> parse_numbers(const std::string& s, const char* what) {
  std::vector<double> out;
  for (const std::string& part : split_list(s)) {
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || !std::isfinite(v))
      throw UsageError(std::string(what) + ": '" + part + "' is not a finite number");
    out.push_back(v);
  }
  return out;
}

enum class Quantity { mean, k1, k2 };
constexpr Quantity kQuantities[3] = {Quantity::mean, Quantity::k1, Quantity::k2};
const char* name_of(Quantity q) { return q == Quantity::mean ? "H" : (q == Quantity::k1 ? "k1" : "k2"); }
double value_of(double k1, double k2, Quantity q) {
  return q == Quantity::mean ? 0.5 * (k1 + k2) : (q == Quantity::k1 ? k1 : k2);
}

//! Per vertex: the quantity, NaN without an estimate.
std::vector<double> values(const CurvatureField& f, Quantity q) {
  std::vector<double> out(f.vertices.size(), kNaN);
  for (size_t i = 0; i < f.vertices.size(); ++i) {
    const auto& v = f.vertices[i];
    if (status_has_estimate(v.status)) out[i] = value_of(v.k1, v.k2, q);
  }
  return out;
}

//! Per vertex: estimate - truth, NaN where the vertex is not interior or has no estimate.
std::vector<double> errors(const CurvatureField& f, const std::vector<TruthVertex>& truth, Quantity q) {
  std::vector<double> out(f.vertices.size(), kNaN);
  for (size_t i = 0; i < f.vertices.size(); ++i) {
    const auto& v = f.vertices[i];
    if (truth[i].interior && status_has_estimate(v.status))
      out[i] = value_of(v.k1, v.k2, q) - value_of(truth[i].k1, truth[i].k2, q);
  }
  return out;
}

//! The value at rank floor(0.95 (n - 1)) of |x| over the finite entries (robust_curvature_limit's
//! rule); 0 when there are none.
double p95_abs(const std::vector<double>& x) {
  std::vector<double> a;
  a.reserve(x.size());
  for (double v : x)
    if (std::isfinite(v)) a.push_back(std::abs(v));
  if (a.empty()) return 0.0;
  auto it = a.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(a.size() - 1));
  std::nth_element(a.begin(), it, a.end());
  return *it;
}

int count_nan(const std::vector<double>& x) {
  return static_cast<int>(std::count_if(x.begin(), x.end(), [](double v) { return std::isnan(v); }));
}

json rect_json(int x, int y, int w, int h) { return {{"x", x}, {"y", y}, {"width", w}, {"height", h}}; }

//! The orbit camera of the report: at the given distance, or (distance 0) moved in or out along
//! its axis until the mesh's projection fills kFill of the panel's half-width or half-height
//! (measured from the panel's centre, where the bounding sphere's centre projects), never closer
//! than 1.2 bounding-sphere radii. Deterministic: a fixed number of steps from the sphere framing.
constexpr double kFill = 0.92;
render::Camera fitted_camera(const Surface& s, const render::BoundingSphere& sphere, const ReportOptions& o) {
  if (o.distance > 0.0)
    return render::orbit_camera(sphere, o.azimuth, o.elevation, o.distance * sphere.radius, o.width, o.height);
  render::Camera cam = render::orbit_camera(sphere, o.azimuth, o.elevation, 0.0, o.width, o.height);
  double dist = (cam.eye - sphere.center).norm();
  std::vector<char> used(s.positions.size(), 0);
  for (const Face& f : s.faces)
    for (int v : f) used[v] = 1;
  for (int step = 0; step < 8; ++step) {
    double extent = 0.0;  // the largest |offset| from the centre over the half size, over vertices
    for (size_t i = 0; i < s.positions.size(); ++i) {
      if (!used[i]) continue;
      const Vec3 p = cam.project(s.positions[i]);
      extent = std::max({extent, std::abs(p.x() - 0.5 * o.width) / (0.5 * o.width),
                         std::abs(p.y() - 0.5 * o.height) / (0.5 * o.height)});
    }
    if (!(extent > 0.0) || std::abs(extent / kFill - 1.0) < 0.01) break;
    // The apparent size goes as 1 / (distance to the surface): scale the part of the distance in
    // front of the sphere's centre.
    const double next = std::max(1.2 * sphere.radius, dist * extent / kFill);
    if (next == dist) break;
    dist = next;
    cam = render::orbit_camera(sphere, o.azimuth, o.elevation, dist, o.width, o.height);
  }
  return cam;
}

//! What every picture shares: the mesh, its topology, the rendering normals, the camera.
struct Scene {
  const Surface& surface;
  MeshTopology topology;
  std::vector<Vec3> normals;
  render::BoundingSphere sphere;
  render::Camera camera;
  render::Renderer renderer;
  render::LineSet silhouettes;  // contours (untrimmed) and boundaries: the same on every map

  Scene(const Surface& s, const ReportOptions& o) : surface(s), topology(s) {
    NormalOptions no;
    // The rendering normals: the --normals method, or automatic when the estimators re-estimate
    // them (robust[:N]); the same for every method, as `curv render --compare` does.
    no.method = o.normals.rfind("robust", 0) == 0 ? NormalMethod::automatic : parse_normal_method(o.normals);
    normals = vertex_normals(s, &topology, no);
    sphere = render::bounding_sphere(s.positions, s.faces);
    camera = fitted_camera(s, sphere, o);
    CurvatureField flat;  // contours of n.v only: no curvature test, so every map has the same
    flat.vertices.resize(s.positions.size());
    const render::ViewFields vf = render::view_fields(s.positions, normals, flat, camera.eye, o.threads);
    render::LineOptions lo;
    lo.enabled.fill(false);
    lo.enabled[static_cast<int>(render::LineType::contour)] = true;
    lo.enabled[static_cast<int>(render::LineType::boundary)] = true;
    lo.trim_contours = false;
    lo.threads = o.threads;
    silhouettes = render::extract_lines(s, topology, vf, flat, lo);
  }
};

struct SheetOut {
  std::string file;
  int width = 0, height = 0;
};

SheetOut write_sheet(const fs::path& dir, const std::string& name, const render::Sheet& sheet) {
  render::write_png((dir / name).string(), sheet.image);
  return {name, sheet.image.width, sheet.image.height};
}

//! A sheet of colour maps (rows H, k1, k2; a column per method) on one scale `limit`.
//! `value_fn(method, quantity)` gives the per-vertex values (NaN: grey).
template <class ValueFn>
render::Sheet map_sheet(Scene& sc, const std::vector<std::string>& methods, double limit,
                        const std::string& title_suffix, ValueFn value_fn, json& panels) {
  std::vector<render::Image> images;
  std::vector<std::string> labels;
  std::vector<render::BarRect> bars;
  std::vector<json> info;
  for (Quantity q : kQuantities)
    for (size_t m = 0; m < methods.size(); ++m) {
      const std::vector<double> v = value_fn(m, q);
      render::DrawOptions d;
      d.shading = render::Shading::lambert;
      d.supersample = kSupersample;
      d.line_width = kMapLineWidth;
      d.ink = {0.1, 0.1, 0.1};
      d.vertex_colors = render::diverging_colors(v, limit);
      const render::DrawResult r = sc.renderer.draw(sc.surface, sc.normals, sc.silhouettes, sc.camera, d);
      render::ColorBar bar;
      bar.limit = limit;
      bar.text_scale = sc.camera.height >= 300 ? 2 : 1;
      bar.bar_width = 8 + 6 * bar.text_scale;
      bar.title = upper(name_of(q)) + title_suffix;
      const int missing = count_nan(v);
      bar.show_missing = missing > 0;
      render::BarRect br;
      images.push_back(render::with_color_bar(r.image, bar, &br));
      bars.push_back(br);
      labels.push_back(upper(methods[m]) + ": " + upper(name_of(q)) + title_suffix);
      info.push_back({{"method", methods[m]}, {"quantity", name_of(q)}, {"limit", limit}, {"missing_vertices", missing}});
    }
  render::SheetOptions so;
  so.columns = static_cast<int>(methods.size());
  render::Sheet sheet = render::contact_sheet(images, labels, so);
  for (size_t i = 0; i < info.size(); ++i) {
    const auto& p = sheet.panels[i];
    info[i]["panel"] = rect_json(p.x, p.y, p.width, p.height);
    info[i]["map"] = rect_json(p.x, p.y, sc.camera.width, sc.camera.height);
    info[i]["bar"] = rect_json(p.x + bars[i].x, p.y + bars[i].y, bars[i].width, bars[i].height);
    info[i]["label"] = labels[i];
    panels.push_back(info[i]);
  }
  return sheet;
}

std::vector<std::string> line_names(const render::LineOptions& lo) {
  std::vector<std::string> out;
  for (int t = 0; t < render::kLineTypeCount; ++t)
    if (lo.enabled[t]) out.emplace_back(render::name_of(static_cast<render::LineType>(t)));
  return out;
}

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

HtmlTable percentile_table(const std::string& title, const Comparison& c, Distribution MethodSummary::*field) {
  HtmlTable t;
  t.title = title;
  t.header.push_back("method");
  for (double p : kComparePercentiles) t.header.push_back("p" + std::to_string(static_cast<int>(p)));
  t.header.push_back("mean");
  for (const auto& m : c.methods) {
    std::vector<std::string> row{m.method};
    for (double v : (m.*field).percentile) row.push_back(fmt(v));
    row.push_back(fmt((m.*field).mean));
    t.rows.push_back(row);
  }
  return t;
}

std::string stats_csv(const ReportInput& in) {
  return comparison_csv(*in.comparison, /*seconds=*/false, in.truth ? &in.accuracy : nullptr);
}

}  // namespace

std::vector<std::string> parse_report_kinds(const std::string& what) {
  std::vector<std::string> out;
  for (const std::string& k : split_list(what)) {
    if (std::find(report_kinds().begin(), report_kinds().end(), k) == report_kinds().end())
      throw UsageError("--what: unknown picture kind '" + k + "' (known: curvature, contours, segments)");
    if (k == "segments" && !report_has_segments())
      throw UsageError("--what segments: this build has no segmentation library");
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  }
  return out;
}

void parse_report_view(const std::string& view, ReportOptions& o) {
  o.azimuth = render::kDefaultAzimuth;
  o.elevation = render::kDefaultElevation;
  o.distance = 0.0;
  if (view.empty()) return;
  const auto v = parse_numbers(view, "--view");
  if (v.size() < 2 || v.size() > 3) throw UsageError("--view: expected AZ,EL[,DIST]");
  o.azimuth = v[0];
  o.elevation = v[1];
  if (v.size() == 3) {
    if (!(v[2] > 1.0)) throw UsageError("--view: DIST (in bounding-sphere radii) must exceed 1");
    o.distance = v[2];
  }
}

void parse_report_size(const std::string& s, ReportOptions& o) {
  const size_t x = s.find_first_of("xX");
  const auto num = [&](const std::string& t) {
    size_t used = 0;
    long v = -1;
    try {
      v = std::stol(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || t.empty() || v < 64 || v > 4096)
      throw UsageError("--size: expected WxH with 64 <= W, H <= 4096, got '" + s + "'");
    return static_cast<int>(v);
  };
  if (x == std::string::npos) throw UsageError("--size: expected WxH (e.g. 400x340), got '" + s + "'");
  o.width = num(s.substr(0, x));
  o.height = num(s.substr(x + 1));
}

namespace {
void write_report_files(const ReportInput& in, const ReportOptions& o, const Globals& g);
}  // namespace

// A failure part-way (e.g. a surface the segmenter refuses) must not leave a partial report: the
// files written so far are removed, and the directory too when this run created it.
void write_report(const ReportInput& in, const ReportOptions& o, const Globals& g) {
  const fs::path dir = o.dir;
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  std::set<fs::path> before;
  if (existed && fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir, ec)) before.insert(e.path());
  try {
    write_report_files(in, o, g);
  } catch (...) {
    if (!existed) {
      fs::remove_all(dir, ec);
    } else if (fs::is_directory(dir, ec)) {
      std::vector<fs::path> added;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (!before.count(e.path())) added.push_back(e.path());
      for (const auto& p : added) fs::remove_all(p, ec);
    }
    throw;
  }
}

namespace {
void write_report_files(const ReportInput& in, const ReportOptions& o, const Globals& g) {
  const Surface& surface = *in.surface;
  const std::vector<CurvatureField>& fields = *in.fields;
  const Comparison& c = *in.comparison;
  const std::vector<std::string>& methods = in.methods;
  const std::string& ref = methods[in.reference];
  const bool mesh = surface.is_mesh() && surface.num_faces() > 0;
  const bool has_truth = in.truth != nullptr;
  const fs::path dir = o.dir;
  {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw OutputError(o.dir + ": cannot create the report directory" + (ec ? ": " + ec.message() : ""));
  }
  const auto wants = [&](const char* k) { return std::find(o.kinds.begin(), o.kinds.end(), k) != o.kinds.end(); };

  json j;
  j["input"] = in.input;
  j["vertices"] = surface.num_vertices();
  j["faces"] = surface.num_faces();
  j["methods"] = methods;
  j["reference"] = ref;
  j["normals"] = o.normals;
  j["what"] = o.kinds;
  j["panel_size"] = {o.width, o.height};
  j["supersample"] = kSupersample;
  json files = json::array();

  HtmlPage page;
  page.title = "curv compare: " + fs::path(in.input).filename().string();
  page.facts.emplace_back("Input", in.input);
  page.facts.emplace_back("Surface", std::to_string(surface.num_vertices()) + " vertices" +
                                         (surface.is_mesh() ? ", " + std::to_string(surface.num_faces()) + " triangles"
                                                            : " (point cloud)"));
  page.facts.emplace_back("Methods", join(methods));
  page.facts.emplace_back("Reference", ref + " (the 'differs' column and the colour scale)");
  page.facts.emplace_back("Input normals", o.normals);
  if (has_truth) page.facts.emplace_back("Ground truth", in.truth_path);

  // Statistics.
  {
    HtmlSection sec;
    sec.id = "summary";
    sec.title = "Summary";
    sec.paragraphs.push_back(
        "Each method ran on the same input with the same input normals. 'differs' is the share of vertices whose k1, k2 "
        "or H differs from the reference's (" + ref + ") by more than " + fmt(c.threshold_value) + " (" +
        fmt(in.threshold) + " x the 95th percentile of the reference's |k|). Timings are not part of the report "
        "(so that it is reproducible byte for byte); `curv compare` prints them.");
    HtmlTable t;
    t.header = {"method", "estimated", "no estimate", "mean k1", "mean k2", "differs %"};
    // push_back, not insert(end, {...}): g++ 12 reports a false -Wuse-after-free on the latter.
    if (has_truth)
      for (const char* h : {"RMS k1", "RMS k2", "RMS H", "gross %", "failed", "normal error (deg)"})
        t.header.emplace_back(h);
    for (size_t i = 0; i < c.methods.size(); ++i) {
      const auto& m = c.methods[i];
      std::vector<std::string> row{m.method, std::to_string(m.estimated),
                                   std::to_string(surface.num_vertices() - m.estimated), fmt(m.k1.mean),
                                   fmt(m.k2.mean), percent(m.differs_fraction)};
      if (has_truth) {
        const AccuracyStats& a = in.accuracy[i];
        for (std::string cell : {fmt(a.rms_k1), fmt(a.rms_k2), fmt(a.rms_mean), percent(a.gross_fraction),
                                 std::to_string(a.failed), fmt(a.normal_error_mean_deg, "%.3f")})
          row.push_back(std::move(cell));
      }
      t.rows.push_back(row);
    }
    sec.tables.push_back(t);
    if (has_truth)
      sec.paragraphs.push_back("Against the ground truth (" + in.truth_path +
                               "): RMS errors over interior vertices; gross = |k - k*| > 0.5 max|k*| for k1 or "
                               "k2, failed vertices included.");
    page.sections.push_back(sec);
  }
  // The distributions go to the end of the page, after the pictures.
  HtmlSection dist;
  {
    HtmlSection& sec = dist;
    sec.id = "distributions";
    sec.title = "Distributions";
    sec.paragraphs.push_back("Percentiles over the vertices each method estimated, and the rank agreement of the "
                             "methods' mean curvature over the vertices both estimated. stats.csv has all of it.");
    sec.tables.push_back(percentile_table("k1 percentiles", c, &MethodSummary::k1));
    sec.tables.push_back(percentile_table("k2 percentiles", c, &MethodSummary::k2));
    sec.tables.push_back(percentile_table("Mean curvature H percentiles", c, &MethodSummary::mean));
    HtmlTable r;
    r.title = "Spearman rank correlation of H";
    r.header.push_back("");
    for (const auto& m : methods) r.header.push_back(m);
    for (size_t i = 0; i < methods.size(); ++i) {
      std::vector<std::string> row{methods[i]};
      for (double x : c.rank_correlation[i]) row.push_back(fmt(x, "%.4f"));
      r.rows.push_back(row);
    }
    sec.tables.push_back(r);
  }
  write_file_atomically((dir / "stats.csv").string(), stats_csv(in));
  files.push_back("stats.csv");

  const bool any_picture = mesh && (!o.kinds.empty() || has_truth);
  std::unique_ptr<Scene> scene;
  if (any_picture) {
    scene = std::make_unique<Scene>(surface, o);
    const auto& cam = scene->camera;
    j["camera"] = {{"eye", {cam.eye.x(), cam.eye.y(), cam.eye.z()}},
                   {"target", {cam.target.x(), cam.target.y(), cam.target.z()}},
                   {"up", {cam.up.x(), cam.up.y(), cam.up.z()}},
                   {"fov_y_degrees", cam.fov_y_degrees},
                   {"azimuth", o.azimuth},
                   {"elevation", o.elevation},
                   {"distance_radii", (cam.eye - cam.target).norm() / scene->sphere.radius},
                   {"framing", o.distance > 0.0 ? "given" : "fitted"}};
    char view[128];
    std::snprintf(view, sizeof view, "azimuth %g, elevation %g degrees, distance %s bounding-sphere radii (%s)",
                  o.azimuth, o.elevation, fmt((cam.eye - cam.target).norm() / scene->sphere.radius, "%.3g").c_str(),
                  o.distance > 0 ? "given" : "fitted to the panel");
    page.facts.emplace_back("View", std::string(view) + "; panels " + std::to_string(o.width) + " x " +
                                        std::to_string(o.height) + " pixels");
  }
  const std::string not_mesh = "Skipped: the input is a point cloud and the pictures need a triangle mesh.";
  const std::string same_view =
      " Same camera, same rendering normals (" + o.normals + ") and Lambert shading (light at the eye) in every panel.";

  // Curvature maps.
  if (wants("curvature")) {
    HtmlSection sec;
    sec.id = "curvature";
    sec.title = "Curvature maps";
    json cj;
    if (!mesh) {
      sec.caption = not_mesh;
      cj["skipped"] = not_mesh;
    } else {
      const double auto_limit = robust_curvature_limit(fields[in.reference]);
      const double limit = o.clamp > 0.0 ? o.clamp : auto_limit;
      const std::string source = o.clamp > 0.0 ? "given (--clamp)"
                                               : "95th percentile of |H| over the reference method " + ref;
      info(g, "report: curvature maps, one scale +-" + fmt(limit) + " (" + source + ")");
      json panels = json::array();
      const render::Sheet sheet = map_sheet(
          *scene, methods, limit, "",
          [&](size_t m, Quantity q) { return values(fields[m], q); }, panels);
      const SheetOut so = write_sheet(dir, "curvature.png", sheet);
      files.push_back(so.file);
      cj = {{"file", so.file}, {"limit", limit}, {"limit_source", source}, {"panels", panels}};
      sec.figures.push_back({so.file, "Curvature maps: H, k1, k2 of each method", so.width, so.height});
      sec.caption = "Rows: mean curvature H = (k1 + k2) / 2, then the principal curvatures k1 >= k2; one column per "
                    "method. Colours: blue (negative, concave) - white (0) - red (positive, convex), on ONE symmetric "
                    "scale shared by all " + std::to_string(panels.size()) + " panels: +-" + fmt(limit) + ", " +
                    source + ". Values beyond it are saturated; grey vertices have no estimate. Dark lines: "
                    "occluding contours and boundaries (the same in every panel)." + same_view;
    }
    j["curvature"] = cj;
    page.sections.push_back(sec);
  }

  // Error maps (ground truth).
  if (has_truth) {
    HtmlSection sec;
    sec.id = "errors";
    sec.title = "Errors against the ground truth";
    json ej;
    if (!mesh) {
      sec.caption = not_mesh;
      ej["skipped"] = not_mesh;
    } else {
      std::vector<double> pooled;
      for (size_t m = 0; m < methods.size(); ++m)
        for (Quantity q : kQuantities) {
          const auto e = errors(fields[m], *in.truth, q);
          pooled.insert(pooled.end(), e.begin(), e.end());
        }
      double limit = p95_abs(pooled);
      std::string source = "95th percentile of |error| over all methods, quantities and interior vertices";
      if (!(limit > 0.0)) {
        limit = 1.0;
        source = "1 (every error is 0)";
      }
      info(g, "report: error maps, one scale +-" + fmt(limit));
      json panels = json::array();
      const render::Sheet sheet = map_sheet(
          *scene, methods, limit, " ERROR",
          [&](size_t m, Quantity q) { return errors(fields[m], *in.truth, q); }, panels);
      const SheetOut so = write_sheet(dir, "errors.png", sheet);
      files.push_back(so.file);
      ej = {{"file", so.file}, {"limit", limit}, {"limit_source", source}, {"panels", panels}};
      sec.figures.push_back({so.file, "Signed errors of H, k1, k2 of each method", so.width, so.height});
      sec.caption = "Signed error (estimate - truth) of H, k1 and k2 of each method, on ONE symmetric scale shared by "
                    "every panel: +-" + fmt(limit) + ", the " + source + ". Red: overestimated, blue: "
                    "underestimated. Grey: vertices that are not interior (boundaries, creases, seams) or have no "
                    "estimate." + same_view;
    }
    HtmlTable t;
    t.header = {"method", "RMS k1", "RMS k2", "RMS H", "max |k1 error|", "max |k2 error|", "gross %", "failed",
                "normal error (deg)", "normal error p99 (deg)"};
    json acc = json::array();
    for (size_t i = 0; i < methods.size(); ++i) {
      const AccuracyStats& a = in.accuracy[i];
      t.rows.push_back({methods[i], fmt(a.rms_k1), fmt(a.rms_k2), fmt(a.rms_mean), fmt(a.max_abs_k1),
                        fmt(a.max_abs_k2), percent(a.gross_fraction), std::to_string(a.failed),
                        fmt(a.normal_error_mean_deg, "%.3f"), fmt(a.normal_error_p99_deg, "%.3f")});
      acc.push_back({{"method", methods[i]}, {"rms_k1", a.rms_k1}, {"rms_k2", a.rms_k2}, {"rms_mean", a.rms_mean},
                     {"gross_fraction", a.gross_fraction}, {"failed", a.failed}, {"interior_vertices", a.vertices}});
    }
    t.title = "RMS errors over interior vertices";
    sec.tables.push_back(t);
    ej["accuracy"] = acc;
    ej["truth"] = in.truth_path;
    j["errors"] = ej;
    page.sections.push_back(sec);
  }

  // Line drawings.
  if (wants("contours")) {
    HtmlSection sec;
    sec.id = "contours";
    sec.title = "Line drawings";
    json lj;
    if (!mesh) {
      sec.caption = not_mesh;
      lj["skipped"] = not_mesh;
    } else {
      const double fsize = render::feature_size(fields[in.reference], scene->sphere);
      info(g, "report: line drawings, one feature size " + fmt(fsize));
      std::vector<render::Image> images;
      std::vector<std::string> labels, without;
      json panels = json::array();
      render::RenderSettings st;
      for (size_t m = 0; m < methods.size(); ++m) {
        const bool derivs = fields[m].has_derivatives;
        st = {};
        st.lines.enabled.fill(false);
        st.lines.enabled[static_cast<int>(render::LineType::contour)] = true;
        st.lines.enabled[static_cast<int>(render::LineType::suggestive)] = derivs;
        st.lines.enabled[static_cast<int>(render::LineType::boundary)] = true;
        st.lines.feature_size = fsize;
        st.lines.threads = o.threads;
        st.draw.shading = render::Shading::none;
        st.draw.supersample = kSupersample;
        st.draw.line_width = kDrawingLineWidth;
        render::RenderOutput out = render::render_lines(scene->renderer, surface, scene->topology, scene->normals,
                                                        fields[m], scene->camera, st);
        labels.push_back(upper(methods[m]) + (derivs ? "" : " (CONTOURS ONLY)"));
        if (!derivs) without.push_back(methods[m]);
        json types = json::object();
        for (int t = 0; t < render::kLineTypeCount; ++t) {
          if (!st.lines.enabled[t]) continue;
          types[std::string(render::name_of(static_cast<render::LineType>(t)))] = {
              {"segments", out.stats.types[t].segments}, {"pixels", out.stats.types[t].pixels}};
        }
        panels.push_back({{"method", methods[m]}, {"feature_size", out.stats.feature_size},
                          {"lines", line_names(st.lines)}, {"types", types}, {"label", labels.back()}});
        images.push_back(std::move(out.draw.image));
      }
      render::SheetOptions so;
      so.columns = static_cast<int>(methods.size());
      const render::Sheet sheet = render::contact_sheet(images, labels, so);
      for (size_t i = 0; i < sheet.panels.size(); ++i) {
        const auto& p = sheet.panels[i];
        panels[i]["panel"] = rect_json(p.x, p.y, p.width, p.height);
      }
      const SheetOut out = write_sheet(dir, "contours.png", sheet);
      files.push_back(out.file);
      lj = {{"file", out.file}, {"feature_size", fsize},
            {"feature_size_source", "rtsc's rule (0.01 / 10th percentile of |k|) on the reference method " + ref},
            {"sc_threshold", st.lines.sc_threshold}, {"panels", panels}};
      sec.figures.push_back({out.file, "Line drawings of each method", out.width, out.height});
      sec.caption = "Occluding contours (n.v = 0 where the radial curvature is >= 0), suggestive contours (DeCarlo et "
                    "al. 2003, as rtsc draws them: threshold t = " + fmt(st.lines.sc_threshold) + ", faded) and "
                    "boundaries, with ONE feature size for every method: fs = " + fmt(fsize) + " (rtsc's rule, 0.01 / "
                    "the 10th percentile of |k|, on the reference method " + ref + "). Same camera and rendering "
                    "normals in every panel.";
      if (!without.empty())
        sec.caption += " " + join(without) + ": contours and boundaries only: " +
                       (without.size() == 1 ? "this method does" : "these methods do") +
                       " not estimate the curvature derivatives that suggestive contours need.";
    }
    j["contours"] = lj;
    page.sections.push_back(sec);
  }

  // Segmentations.
  if (wants("segments")) {
    HtmlSection sec;
    sec.id = "segments";
    sec.title = "Segmentations";
    json sj;
    if (!mesh) {
      sec.caption = not_mesh;
      sj["skipped"] = not_mesh;
    } else {
#if CURV_REPORT_SEGMENTS
      segment::SegmentOptions so;
      so.clusters = o.clusters;
      so.regions = o.regions;
      so.threads = o.threads;
      info(g, "report: segmentations, K = " + std::to_string(so.clusters) + ", R = " +
                  (so.regions > 0 ? std::to_string(so.regions) : "by threshold " + fmt(so.merge_threshold)));
      std::vector<render::Image> images;
      std::vector<std::string> labels;
      json panels = json::array();
      std::vector<std::string> counts;
      for (size_t m = 0; m < methods.size(); ++m) {
        const segment::Segmentation seg = segment::segment_mesh(surface, fields[m], so);
        render::DrawOptions d;
        d.shading = render::Shading::lambert;
        d.flat_shading = true;
        d.supersample = kSupersample;
        d.line_width = kBorderLineWidth;
        d.face_colors.reserve(seg.face_label.size());
        for (int l : seg.face_label) {
          const auto col = segment::region_color(l);
          d.face_colors.push_back({col[0] / 255.0, col[1] / 255.0, col[2] / 255.0});
        }
        render::LineSet borders;  // region borders and mesh boundaries, one line type
        for (const Edge& e : scene->topology.edges()) {
          const bool border = e.face_count == 1 ||
                              (e.f0 >= 0 && e.f1 >= 0 && seg.face_label[e.f0] != seg.face_label[e.f1]);
          if (!border) continue;
          render::Segment s;
          s.p = {surface.positions[e.v0], surface.positions[e.v1]};
          s.type = render::LineType::boundary;
          s.face = e.f0;
          borders.segments.push_back(s);
          ++borders.count[static_cast<int>(render::LineType::boundary)];
          borders.length[static_cast<int>(render::LineType::boundary)] += (s.p[1] - s.p[0]).norm();
        }
        const render::DrawResult r = scene->renderer.draw(surface, scene->normals, borders, scene->camera, d);
        images.push_back(r.image);
        labels.push_back(upper(methods[m]) + ": " + std::to_string(seg.num_regions()) + " REGIONS");
        counts.push_back(methods[m] + " " + std::to_string(seg.num_regions()));
        panels.push_back({{"method", methods[m]},
                          {"regions", seg.num_regions()},
                          {"clusters", static_cast<int>(seg.cluster_centers.size())},
                          {"initial_regions", seg.initial_regions},
                          {"border_edges", borders.segments.size()},
                          {"label", labels.back()}});
      }
      render::SheetOptions sho;
      sho.columns = static_cast<int>(methods.size());
      const render::Sheet sheet = render::contact_sheet(images, labels, sho);
      for (size_t i = 0; i < sheet.panels.size(); ++i) {
        const auto& p = sheet.panels[i];
        panels[i]["panel"] = rect_json(p.x, p.y, p.width, p.height);
      }
      const SheetOut out = write_sheet(dir, "segments.png", sheet);
      files.push_back(out.file);
      sj = {{"file", out.file}, {"clusters", so.clusters}, {"regions", so.regions},
            {"merge_threshold", so.merge_threshold}, {"seed", so.seed}, {"panels", panels}};
      sec.figures.push_back({out.file, "Segmentations from each method's curvature", out.width, out.height});
      sec.caption = "Curvature-clustering segmentation (Lavoue, Dupont & Baskurt 2005 style; `curv segment`) of the "
                    "same mesh from each method's curvature, with the SAME options for all: K = " +
                    std::to_string(so.clusters) + " clusters, " +
                    (so.regions > 0 ? "R = " + std::to_string(so.regions) + " regions"
                                    : "merging while the cost is below " + fmt(so.merge_threshold) +
                                          " (no fixed R; give --regions R)") +
                    ", sharp angle " + fmt(so.sharp_angle) + " degrees, seed " + std::to_string(so.seed) +
                    ". Regions obtained: " + join(counts) +
                    ". One colour per region (colours by label number, so equal colours in two panels need not "
                    "be the same region); black lines are region borders and mesh boundaries; flat shading.";
#endif
    }
    j["segments"] = sj;
    page.sections.push_back(sec);
  }

  page.sections.push_back(dist);
  files.push_back("report.json");
  files.push_back("index.html");
  j["files"] = files;
  write_file_atomically((dir / "report.json").string(), j.dump(2) + "\n");

  page.files.emplace_back("stats.csv", "the statistics table, one row per method");
  for (const auto& f : files) {
    const std::string name = f.get<std::string>();
    if (name == "curvature.png") page.files.emplace_back(name, "curvature maps (H, k1, k2)");
    if (name == "errors.png") page.files.emplace_back(name, "error maps against the ground truth");
    if (name == "contours.png") page.files.emplace_back(name, "line drawings");
    if (name == "segments.png") page.files.emplace_back(name, "segmentations");
  }
  page.files.emplace_back("report.json", "scales, camera, panel rectangles and counts behind the pictures");
  page.footer = "Written by curv compare -o. Same input and options give byte-identical files.";
  // The page goes last: when it exists, everything it links to does.
  write_file_atomically((dir / "index.html").string(), render_html(page));
  info(g, "report: " + (dir / "index.html").string());
}
}  // namespace

}  // namespace curv::app
