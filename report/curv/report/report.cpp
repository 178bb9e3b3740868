//! \file The report of report.h: one function per section of the page under a short driver
//! (write_report_files), and write_report, which removes a partial report when a step fails.
#include "curv/report/report.h"

#include "curv/report/html.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/io/atomic_file.h"
#include "curv/io/colormap.h"
#include "curv/normals/normals.h"
#include "curv/render/colormap.h"
#include "curv/render/render.h"
#include "curv/render/sheet.h"
#include "curv/segment/palette.h"
#include "curv/segment/segment.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

namespace curv::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSupersample = 2;        // every panel is drawn at 2x and filtered down
constexpr double kMapLineWidth = 1.5;  // silhouettes over the colour maps
constexpr double kDrawingLineWidth = 2.0;
constexpr double kBorderLineWidth = 1.5;  // region borders of the segmentations
constexpr const char* kNotMesh =
    "Skipped: the input is a point cloud and the pictures need a triangle mesh.";

// --- Formatting ----------------------------------------------------------------------------------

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

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

json rect_json(int x, int y, int w, int h) {
  return {{"x", x}, {"y", y}, {"width", w}, {"height", h}};
}

// --- Per-vertex values and their scales ----------------------------------------------------------

enum class Quantity { mean, k1, k2 };
constexpr Quantity kQuantities[3] = {Quantity::mean, Quantity::k1, Quantity::k2};
const char* name_of(Quantity q) {
  return q == Quantity::mean ? "H" : (q == Quantity::k1 ? "k1" : "k2");
}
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
std::vector<double> errors(const CurvatureField& f, const std::vector<TruthVertex>& truth,
                           Quantity q) {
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
  return static_cast<int>(
      std::count_if(x.begin(), x.end(), [](double v) { return std::isnan(v); }));
}

// --- What every picture shares -------------------------------------------------------------------

//! The orbit camera of the report: at the given distance, or (distance 0) moved in or out along
//! its axis until the mesh's projection fills kFill of the panel's half-width or half-height
//! (measured from the panel's centre, where the bounding sphere's centre projects), never closer
//! than 1.2 bounding-sphere radii. Deterministic: a fixed number of steps from the sphere framing.
constexpr double kFill = 0.92;
render::Camera fitted_camera(const Surface& s, const render::BoundingSphere& sphere,
                             const ReportOptions& o) {
  if (o.distance > 0.0)
    return render::orbit_camera(sphere, o.azimuth, o.elevation, o.distance * sphere.radius, o.width,
                                o.height);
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
    no.method = o.normals.rfind("robust", 0) == 0 ? NormalMethod::automatic
                                                  : parse_normal_method(o.normals);
    normals = vertex_normals(s, &topology, no);
    sphere = render::bounding_sphere(s.positions, s.faces);
    camera = fitted_camera(s, sphere, o);
    CurvatureField flat;  // contours of n.v only: no curvature test, so every map has the same
    flat.vertices.resize(s.positions.size());
    const render::ViewFields vf =
        render::view_fields(s.positions, normals, flat, camera.eye, o.threads);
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

//! The report while it is written: its inputs, report.json, the page and the files so far.
struct Report {
  Report(const ReportInput& input, const ReportOptions& options, const std::string& staging)
      : in(input),
        o(options),
        surface(*input.surface),
        fields(*input.fields),
        c(*input.comparison),
        methods(input.methods),
        ref(input.methods[input.reference]),
        mesh(surface.is_mesh() && surface.num_faces() > 0),
        has_truth(input.truth != nullptr),
        dir(staging) {}

  const ReportInput& in;
  const ReportOptions& o;
  const Surface& surface;
  const std::vector<CurvatureField>& fields;
  const Comparison& c;
  const std::vector<std::string>& methods;
  const std::string& ref;
  const bool mesh;             // pictures can be drawn
  const bool has_truth;        // error maps and RMS errors
  const fs::path dir;          // the staging directory, swapped in at the end
  json j;                      // report.json
  json files = json::array();  // written so far, in order
  HtmlPage page;
  std::unique_ptr<Scene> scene;  // when there is a picture to draw

  bool wants(const char* kind) const {
    return std::find(o.kinds.begin(), o.kinds.end(), kind) != o.kinds.end();
  }
  void log(const std::string& line) const {
    if (o.log) o.log(line);
  }
  //! Writes a contact sheet into the report directory and lists it.
  SheetOut write_sheet(const std::string& name, const render::Sheet& sheet) {
    render::write_png((dir / name).string(), sheet.image);
    files.push_back(name);
    return {name, sheet.image.width, sheet.image.height};
  }
  //! Same camera, normals and shading in every panel: the end of the map captions.
  std::string same_view() const {
    return " Same camera, same rendering normals (" + o.normals +
           ") and Lambert shading (light at the eye) in every panel.";
  }
};

//! A picture section of a point cloud: the reason for no picture, on the page and in report.json.
void skip(HtmlSection& sec, json& section_json) {
  sec.caption = kNotMesh;
  section_json["skipped"] = kNotMesh;
}

//! Each panel's rectangle in the sheet, into its entry of `panels`.
void add_panel_rects(const render::Sheet& sheet, json& panels) {
  for (size_t i = 0; i < sheet.panels.size(); ++i) {
    const auto& p = sheet.panels[i];
    panels[i]["panel"] = rect_json(p.x, p.y, p.width, p.height);
  }
}

// --- The sections, in page order -----------------------------------------------------------------

//! The destination may be new, empty or an earlier report (it is replaced whole); a directory
//! holding anything else is refused rather than deleted.
void check_report_destination(const ReportOptions& o) {
  const fs::path dir = o.dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec) || fs::exists(dir / "report.json", ec)) return;
  if (fs::directory_iterator(dir, ec) != fs::directory_iterator() || ec)
    throw OutputError(o.dir +
                      ": exists and is not a curv report (no report.json); the report replaces "
                      "its directory whole, so give a new or empty one");
}

//! The head of report.json and of the page: input, methods, options.
void add_facts(Report& r) {
  const Surface& s = r.surface;
  r.j["input"] = r.in.input;
  r.j["vertices"] = s.num_vertices();
  r.j["faces"] = s.num_faces();
  r.j["methods"] = r.methods;
  r.j["reference"] = r.ref;
  r.j["normals"] = r.o.normals;
  r.j["what"] = r.o.kinds;
  r.j["panel_size"] = {r.o.width, r.o.height};
  r.j["supersample"] = kSupersample;

  HtmlPage& page = r.page;
  page.title = "curv compare: " + fs::path(r.in.input).filename().string();
  page.facts.emplace_back("Input", r.in.input);
  page.facts.emplace_back(
      "Surface",
      std::to_string(s.num_vertices()) + " vertices" +
          (s.is_mesh() ? ", " + std::to_string(s.num_faces()) + " triangles" : " (point cloud)"));
  page.facts.emplace_back("Methods", join(r.methods));
  page.facts.emplace_back("Reference", r.ref + " (the 'differs' column and the colour scale)");
  page.facts.emplace_back("Input normals", r.o.normals);
  if (r.has_truth) page.facts.emplace_back("Ground truth", r.in.truth_path);
}

//! The statistics table (with the accuracy against the truth when given).
void add_summary(Report& r) {
  const Comparison& c = r.c;
  HtmlSection sec;
  sec.id = "summary";
  sec.title = "Summary";
  sec.paragraphs.push_back(
      "Each method ran on the same input with the same input normals. 'differs' is the share of "
      "vertices whose k1, k2 or H differs from the reference's (" +
      r.ref + ") by more than " + fmt(c.threshold_value) + " (" + fmt(r.in.threshold) +
      " x the 95th percentile of the "
      "reference's |k|). Timings are not part of the report (so that it is reproducible byte for "
      "byte); `curv compare` prints them.");
  HtmlTable t;
  t.header = {"method", "estimated", "no estimate", "mean k1", "mean k2", "differs %"};
  // push_back, not insert(end, {...}): g++ 12 reports a false -Wuse-after-free on the latter.
  if (r.has_truth)
    for (const char* h : {"RMS k1", "RMS k2", "RMS H", "gross %", "failed", "normal error (deg)"})
      t.header.emplace_back(h);
  for (size_t i = 0; i < c.methods.size(); ++i) {
    const auto& m = c.methods[i];
    std::vector<std::string> row{m.method,
                                 std::to_string(m.estimated),
                                 std::to_string(r.surface.num_vertices() - m.estimated),
                                 fmt(m.k1.mean),
                                 fmt(m.k2.mean),
                                 percent(m.differs_fraction)};
    if (r.has_truth) {
      const AccuracyStats& a = r.in.accuracy[i];
      for (std::string cell :
           {fmt(a.rms_k1), fmt(a.rms_k2), fmt(a.rms_mean), percent(a.gross_fraction),
            std::to_string(a.failed), fmt(a.normal_error_mean_deg, "%.3f")})
        row.push_back(std::move(cell));
    }
    t.rows.push_back(row);
  }
  sec.tables.push_back(t);
  if (r.has_truth)
    sec.paragraphs.push_back("Against the ground truth (" + r.in.truth_path +
                             "): RMS errors over interior vertices; gross = |k - k*| > 0.5 max|k*| "
                             "for k1 or k2, failed vertices included.");
  r.page.sections.push_back(sec);
}

//! stats.csv: the summary and distributions as `curv compare --csv` writes them, without timings.
void write_stats_csv(Report& r) {
  const std::vector<AccuracyStats>* accuracy = r.has_truth ? &r.in.accuracy : nullptr;
  write_file_atomically((r.dir / "stats.csv").string(),
                        comparison_csv(r.c, /*seconds=*/false, accuracy));
  r.files.push_back("stats.csv");
}

//! The scene every picture shares; its camera into report.json and the page's facts.
void set_up_scene(Report& r) {
  const ReportOptions& o = r.o;
  r.scene = std::make_unique<Scene>(r.surface, o);
  const auto& cam = r.scene->camera;
  const double radii = (cam.eye - cam.target).norm() / r.scene->sphere.radius;
  r.j["camera"] = {{"eye", {cam.eye.x(), cam.eye.y(), cam.eye.z()}},
                   {"target", {cam.target.x(), cam.target.y(), cam.target.z()}},
                   {"up", {cam.up.x(), cam.up.y(), cam.up.z()}},
                   {"fov_y_degrees", cam.fov_y_degrees},
                   {"azimuth", o.azimuth},
                   {"elevation", o.elevation},
                   {"distance_radii", radii},
                   {"framing", o.distance > 0.0 ? "given" : "fitted"}};
  char view[128];
  std::snprintf(view, sizeof view,
                "azimuth %g, elevation %g degrees, distance %s bounding-sphere radii (%s)",
                o.azimuth, o.elevation, fmt(radii, "%.3g").c_str(),
                o.distance > 0 ? "given" : "fitted to the panel");
  r.page.facts.emplace_back("View", std::string(view) + "; panels " + std::to_string(o.width) +
                                        " x " + std::to_string(o.height) + " pixels");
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
      const render::DrawResult r =
          sc.renderer.draw(sc.surface, sc.normals, sc.silhouettes, sc.camera, d);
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
      info.push_back({{"method", methods[m]},
                      {"quantity", name_of(q)},
                      {"limit", limit},
                      {"missing_vertices", missing}});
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

//! curvature.png: H, k1, k2 of every method on one scale.
void add_curvature_maps(Report& r) {
  HtmlSection sec;
  sec.id = "curvature";
  sec.title = "Curvature maps";
  json cj;
  if (!r.mesh) {
    skip(sec, cj);
  } else {
    const bool given = r.o.clamp > 0.0;
    const double limit = given ? r.o.clamp : robust_curvature_limit(r.fields[r.in.reference]);
    const std::string source =
        given ? "given (--clamp)" : "95th percentile of |H| over the reference method " + r.ref;
    r.log("report: curvature maps, one scale +-" + fmt(limit) + " (" + source + ")");
    json panels = json::array();
    const render::Sheet sheet = map_sheet(
        *r.scene, r.methods, limit, "",
        [&](size_t m, Quantity q) { return values(r.fields[m], q); }, panels);
    const SheetOut so = r.write_sheet("curvature.png", sheet);
    cj = {{"file", so.file}, {"limit", limit}, {"limit_source", source}, {"panels", panels}};
    sec.figures.push_back(
        {so.file, "Curvature maps: H, k1, k2 of each method", so.width, so.height});
    sec.caption =
        "Rows: mean curvature H = (k1 + k2) / 2, then the principal curvatures k1 >= k2; "
        "one column per method. Colours: blue (negative, concave) - white (0) - red "
        "(positive, convex), on ONE symmetric scale shared by all " +
        std::to_string(panels.size()) + " panels: +-" + fmt(limit) + ", " + source +
        ". Values beyond it are saturated; grey vertices have no estimate. Dark lines: "
        "occluding contours and boundaries (the same in every panel)." +
        r.same_view();
  }
  r.j["curvature"] = cj;
  r.page.sections.push_back(sec);
}

//! The RMS errors against the truth, as a table and into `acc` (report.json).
HtmlTable accuracy_table(const Report& r, json& acc) {
  HtmlTable t;
  t.title = "RMS errors over interior vertices";
  t.header = {"method",
              "RMS k1",
              "RMS k2",
              "RMS H",
              "max |k1 error|",
              "max |k2 error|",
              "gross %",
              "failed",
              "normal error (deg)",
              "normal error p99 (deg)"};
  for (size_t i = 0; i < r.methods.size(); ++i) {
    const AccuracyStats& a = r.in.accuracy[i];
    t.rows.push_back({r.methods[i], fmt(a.rms_k1), fmt(a.rms_k2), fmt(a.rms_mean),
                      fmt(a.max_abs_k1), fmt(a.max_abs_k2), percent(a.gross_fraction),
                      std::to_string(a.failed), fmt(a.normal_error_mean_deg, "%.3f"),
                      fmt(a.normal_error_p99_deg, "%.3f")});
    acc.push_back({{"method", r.methods[i]},
                   {"rms_k1", a.rms_k1},
                   {"rms_k2", a.rms_k2},
                   {"rms_mean", a.rms_mean},
                   {"gross_fraction", a.gross_fraction},
                   {"failed", a.failed},
                   {"interior_vertices", a.vertices}});
  }
  return t;
}

//! errors.png (ground truth): the signed errors on one scale, and the RMS errors.
void add_error_maps(Report& r) {
  const std::vector<TruthVertex>& truth = *r.in.truth;
  HtmlSection sec;
  sec.id = "errors";
  sec.title = "Errors against the ground truth";
  json ej;
  if (!r.mesh) {
    skip(sec, ej);
  } else {
    std::vector<double> pooled;
    for (size_t m = 0; m < r.methods.size(); ++m)
      for (Quantity q : kQuantities) {
        const auto e = errors(r.fields[m], truth, q);
        pooled.insert(pooled.end(), e.begin(), e.end());
      }
    double limit = p95_abs(pooled);
    std::string source =
        "95th percentile of |error| over all methods, quantities and interior vertices";
    if (!(limit > 0.0)) {
      limit = 1.0;
      source = "1 (every error is 0)";
    }
    r.log("report: error maps, one scale +-" + fmt(limit));
    json panels = json::array();
    const render::Sheet sheet = map_sheet(
        *r.scene, r.methods, limit, " ERROR",
        [&](size_t m, Quantity q) { return errors(r.fields[m], truth, q); }, panels);
    const SheetOut so = r.write_sheet("errors.png", sheet);
    ej = {{"file", so.file}, {"limit", limit}, {"limit_source", source}, {"panels", panels}};
    sec.figures.push_back(
        {so.file, "Signed errors of H, k1, k2 of each method", so.width, so.height});
    sec.caption =
        "Signed error (estimate - truth) of H, k1 and k2 of each method, on ONE "
        "symmetric scale shared by every panel: +-" +
        fmt(limit) + ", the " + source +
        ". Red: overestimated, blue: underestimated. Grey: vertices that are not "
        "interior (boundaries, creases, seams) or have no estimate." +
        r.same_view();
  }
  json acc = json::array();
  sec.tables.push_back(accuracy_table(r, acc));
  ej["accuracy"] = acc;
  ej["truth"] = r.in.truth_path;
  r.j["errors"] = ej;
  r.page.sections.push_back(sec);
}

std::vector<std::string> line_names(const render::LineOptions& lo) {
  std::vector<std::string> out;
  for (int t = 0; t < render::kLineTypeCount; ++t)
    if (lo.enabled[t]) out.emplace_back(render::name_of(static_cast<render::LineType>(t)));
  return out;
}

//! The line drawing of one method: contours, boundaries, and suggestive contours when the
//! method estimates the derivatives they need; one feature size for all.
render::RenderSettings drawing_settings(bool derivatives, double feature_size, int threads) {
  render::RenderSettings st;
  st.lines.enabled.fill(false);
  st.lines.enabled[static_cast<int>(render::LineType::contour)] = true;
  st.lines.enabled[static_cast<int>(render::LineType::suggestive)] = derivatives;
  st.lines.enabled[static_cast<int>(render::LineType::boundary)] = true;
  st.lines.feature_size = feature_size;
  st.lines.threads = threads;
  st.draw.shading = render::Shading::none;
  st.draw.supersample = kSupersample;
  st.draw.line_width = kDrawingLineWidth;
  return st;
}

//! contours.png: the line drawings of every method with one feature size.
void add_line_drawings(Report& r) {
  HtmlSection sec;
  sec.id = "contours";
  sec.title = "Line drawings";
  json lj;
  if (!r.mesh) {
    skip(sec, lj);
  } else {
    Scene& sc = *r.scene;
    const double fsize = render::feature_size(r.fields[r.in.reference], sc.sphere);
    r.log("report: line drawings, one feature size " + fmt(fsize));
    std::vector<render::Image> images;
    std::vector<std::string> labels, without;
    json panels = json::array();
    for (size_t m = 0; m < r.methods.size(); ++m) {
      const bool derivs = r.fields[m].has_derivatives;
      const render::RenderSettings st = drawing_settings(derivs, fsize, r.o.threads);
      render::RenderOutput out = render::render_lines(sc.renderer, r.surface, sc.normals,
                                                      r.fields[m], sc.camera, st, &sc.topology);
      labels.push_back(upper(r.methods[m]) + (derivs ? "" : " (CONTOURS ONLY)"));
      if (!derivs) without.push_back(r.methods[m]);
      json types = json::object();
      for (int t = 0; t < render::kLineTypeCount; ++t) {
        if (!st.lines.enabled[t]) continue;
        types[std::string(render::name_of(static_cast<render::LineType>(t)))] = {
            {"segments", out.stats.types[t].segments}, {"pixels", out.stats.types[t].pixels}};
      }
      panels.push_back({{"method", r.methods[m]},
                        {"feature_size", out.stats.feature_size},
                        {"lines", line_names(st.lines)},
                        {"types", types},
                        {"label", labels.back()}});
      images.push_back(std::move(out.draw.image));
    }
    render::SheetOptions sho;
    sho.columns = static_cast<int>(r.methods.size());
    const render::Sheet sheet = render::contact_sheet(images, labels, sho);
    add_panel_rects(sheet, panels);
    const SheetOut so = r.write_sheet("contours.png", sheet);
    const double sc_threshold = render::LineOptions{}.sc_threshold;  // every panel's
    lj = {{"file", so.file},
          {"feature_size", fsize},
          {"feature_size_source",
           "rtsc's rule (0.01 / 10th percentile of |k|) on the reference method " + r.ref},
          {"sc_threshold", sc_threshold},
          {"panels", panels}};
    sec.figures.push_back({so.file, "Line drawings of each method", so.width, so.height});
    sec.caption =
        "Occluding contours (n.v = 0 where the radial curvature is >= 0), suggestive "
        "contours (DeCarlo et al. 2003, as rtsc draws them: threshold t = " +
        fmt(sc_threshold) +
        ", faded) and boundaries, with ONE feature size for every "
        "method: fs = " +
        fmt(fsize) +
        " (rtsc's rule, 0.01 / the 10th percentile of "
        "|k|, on the reference method " +
        r.ref +
        "). Same camera and rendering normals "
        "in every panel.";
    if (!without.empty())
      sec.caption += " " + join(without) + ": contours and boundaries only: " +
                     (without.size() == 1 ? "this method does" : "these methods do") +
                     " not estimate the curvature derivatives that suggestive contours need.";
  }
  r.j["contours"] = lj;
  r.page.sections.push_back(sec);
}

//! The region borders of a segmentation and the mesh boundaries, as one line type.
render::LineSet region_borders(const Scene& sc, const segment::Segmentation& seg) {
  render::LineSet borders;
  const auto boundary = static_cast<int>(render::LineType::boundary);
  for (const Edge& e : sc.topology.edges()) {
    const bool border = e.face_count == 1 ||
                        (e.f0 >= 0 && e.f1 >= 0 && seg.face_label[e.f0] != seg.face_label[e.f1]);
    if (!border) continue;
    render::Segment s;
    s.p = {sc.surface.positions[e.v0], sc.surface.positions[e.v1]};
    s.type = render::LineType::boundary;
    s.face = e.f0;
    borders.segments.push_back(s);
    ++borders.count[boundary];
    borders.length[boundary] += (s.p[1] - s.p[0]).norm();
  }
  return borders;
}

//! One segmentation drawn: a colour per region, flat shading, its borders.
render::Image segmentation_image(Scene& sc, const segment::Segmentation& seg,
                                 const render::LineSet& borders) {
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
  return sc.renderer.draw(sc.surface, sc.normals, borders, sc.camera, d).image;
}

//! segments.png: the segmentation of every method's curvature with the same options.
void add_segmentations(Report& r) {
  HtmlSection sec;
  sec.id = "segments";
  sec.title = "Segmentations";
  json sj;
  if (!r.mesh) {
    skip(sec, sj);
  } else {
    segment::SegmentOptions so;
    so.clusters = r.o.clusters;
    so.regions = r.o.regions;
    so.threads = r.o.threads;
    const std::string merging =
        so.regions > 0 ? std::to_string(so.regions) : "by threshold " + fmt(so.merge_threshold);
    r.log("report: segmentations, K = " + std::to_string(so.clusters) + ", R = " + merging);
    std::vector<render::Image> images;
    std::vector<std::string> labels, counts;
    json panels = json::array();
    for (size_t m = 0; m < r.methods.size(); ++m) {
      const segment::Segmentation seg =
          segment::segment_mesh(r.surface, r.fields[m], so, &r.scene->topology);
      const render::LineSet borders = region_borders(*r.scene, seg);
      images.push_back(segmentation_image(*r.scene, seg, borders));
      const std::string regions = std::to_string(seg.num_regions());
      labels.push_back(upper(r.methods[m]) + ": " + regions + " REGIONS");
      counts.push_back(r.methods[m] + " " + regions);
      panels.push_back({{"method", r.methods[m]},
                        {"regions", seg.num_regions()},
                        {"clusters", static_cast<int>(seg.cluster_centers.size())},
                        {"initial_regions", seg.initial_regions},
                        {"border_edges", borders.segments.size()},
                        {"label", labels.back()}});
    }
    render::SheetOptions sho;
    sho.columns = static_cast<int>(r.methods.size());
    const render::Sheet sheet = render::contact_sheet(images, labels, sho);
    add_panel_rects(sheet, panels);
    const SheetOut out = r.write_sheet("segments.png", sheet);
    sj = {{"file", out.file},      {"clusters", so.clusters},
          {"regions", so.regions}, {"merge_threshold", so.merge_threshold},
          {"seed", so.seed},       {"panels", panels}};
    sec.figures.push_back(
        {out.file, "Segmentations from each method's curvature", out.width, out.height});
    sec.caption =
        "Curvature-clustering segmentation (Lavoue, Dupont & Baskurt 2005 style; `curv "
        "segment`) of the same mesh from each method's curvature, with the SAME options "
        "for all: K = " +
        std::to_string(so.clusters) + " clusters, " +
        (so.regions > 0 ? "R = " + std::to_string(so.regions) + " regions"
                        : "merging while the cost is below " + fmt(so.merge_threshold) +
                              " (no fixed R; give --regions R)") +
        ", sharp angle " + fmt(so.sharp_angle) + " degrees, seed " + std::to_string(so.seed) +
        ". Regions obtained: " + join(counts) +
        ". One colour per region (colours by label number, so equal colours in two "
        "panels need not be the same region); black lines are region borders and mesh "
        "boundaries; flat shading.";
  }
  r.j["segments"] = sj;
  r.page.sections.push_back(sec);
}

HtmlTable percentile_table(const std::string& title, const Comparison& c,
                           Distribution MethodSummary::*field) {
  HtmlTable t;
  t.title = title;
  t.header.push_back("method");
  for (double p : kComparePercentiles)
    t.header.push_back("p" + std::to_string(static_cast<int>(p)));
  t.header.push_back("mean");
  for (const auto& m : c.methods) {
    std::vector<std::string> row{m.method};
    for (double v : (m.*field).percentile) row.push_back(fmt(v));
    row.push_back(fmt((m.*field).mean));
    t.rows.push_back(row);
  }
  return t;
}

//! The percentiles and the rank correlations (at the end of the page, after the pictures).
void add_distributions(Report& r) {
  const Comparison& c = r.c;
  HtmlSection sec;
  sec.id = "distributions";
  sec.title = "Distributions";
  sec.paragraphs.push_back(
      "Percentiles over the vertices each method estimated, and the rank "
      "agreement of the methods' mean curvature over the vertices both "
      "estimated. stats.csv has all of it.");
  sec.tables.push_back(percentile_table("k1 percentiles", c, &MethodSummary::k1));
  sec.tables.push_back(percentile_table("k2 percentiles", c, &MethodSummary::k2));
  sec.tables.push_back(percentile_table("Mean curvature H percentiles", c, &MethodSummary::mean));
  HtmlTable t;
  t.title = "Spearman rank correlation of H";
  t.header.push_back("");
  for (const auto& m : r.methods) t.header.push_back(m);
  for (size_t i = 0; i < r.methods.size(); ++i) {
    std::vector<std::string> row{r.methods[i]};
    for (double x : c.rank_correlation[i]) row.push_back(fmt(x, "%.4f"));
    t.rows.push_back(row);
  }
  sec.tables.push_back(t);
  r.page.sections.push_back(sec);
}

//! report.json, then the page with its list of files: when the page exists, everything it links
//! to does.
void write_page(Report& r) {
  r.files.push_back("report.json");
  r.files.push_back("index.html");
  r.j["files"] = r.files;
  write_file_atomically((r.dir / "report.json").string(), r.j.dump(2) + "\n");

  HtmlPage& page = r.page;
  page.files.emplace_back("stats.csv", "the statistics table, one row per method");
  for (const auto& f : r.files) {
    const std::string name = f.get<std::string>();
    if (name == "curvature.png") page.files.emplace_back(name, "curvature maps (H, k1, k2)");
    if (name == "errors.png") page.files.emplace_back(name, "error maps against the ground truth");
    if (name == "contours.png") page.files.emplace_back(name, "line drawings");
    if (name == "segments.png") page.files.emplace_back(name, "segmentations");
  }
  page.files.emplace_back("report.json",
                          "scales, camera, panel rectangles and counts behind the pictures");
  page.footer = "Written by curv compare -o. Same input and options give byte-identical files.";
  write_file_atomically((r.dir / "index.html").string(), render_html(page));
  r.log("report: " + (fs::path(r.o.dir) / "index.html").string());
}

//! The driver: the sections in page order.
void write_report_files(Report& r) {
  add_facts(r);
  add_summary(r);
  write_stats_csv(r);
  if (r.mesh && (!r.o.kinds.empty() || r.has_truth)) set_up_scene(r);
  if (r.wants("curvature")) add_curvature_maps(r);
  if (r.has_truth) add_error_maps(r);
  if (r.wants("contours")) add_line_drawings(r);
  if (r.wants("segments")) add_segmentations(r);
  add_distributions(r);
  write_page(r);
}

}  // namespace

void write_report(const ReportInput& in, const ReportOptions& o) {
  check_report_destination(o);
  // Built beside the destination and swapped in whole: a failure part-way leaves the directory
  // as it was (an earlier report intact, a new one never created).
  AtomicDirectory staging(o.dir);
  Report r(in, o, staging.path());
  write_report_files(r);
  staging.commit();
}

}  // namespace curv::report
