// curv render: a line drawing of a mesh (contours, suggestive contours, ridges, valleys,
// apparent ridges, boundaries) from estimated curvature, rendered headless on OSMesa; or a
// comparison sheet of several estimators drawn with the same camera, normals, thresholds and
// feature size.
#include "app.h"
#include "option_table.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/io/atomic_file.h"
#include "curv/io/read.h"
#include "curv/io/read_csv.h"
#include "curv/normals/normals.h"
#include "curv/render/render.h"
#include "curv/render/svg.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace curv::app {

namespace {

//! The default estimator of `curv render` (one constant: the lead switches it to robust).
constexpr const char* kDefaultRenderMethod = "robust";

struct RenderArgs {
  std::string input, output, method = kDefaultRenderMethod, compare, svg, stats, curvature_csv;
  bool keep_orientation = false;
  std::shared_ptr<CliOptions<frontend::RenderRequest>> options;  // the drawing's
  const CLI::Option* method_option = nullptr;  // to tell a given -m from its default
};

nlohmann::json stats_json(const render::RenderStats& st) {
  nlohmann::json j;
  j["feature_size"] = st.feature_size;
  j["feature_size_auto"] = st.feature_size_auto;
  j["sc_threshold"] = st.sc_threshold;
  j["sc_test_threshold"] = st.sc_test_threshold;
  j["sc_fade"] = st.sc_fade;
  j["rv_threshold"] = st.rv_threshold;
  j["ar_threshold"] = st.ar_threshold;
  j["ar_fade"] = st.ar_fade;
  nlohmann::json lines = nlohmann::json::object();
  for (int t = 0; t < render::kLineTypeCount; ++t) {
    const auto& s = st.types[t];
    lines[std::string(render::name_of(static_cast<render::LineType>(t)))] = {
        {"segments", s.segments}, {"length", s.length}, {"ink", s.ink}, {"pixels", s.pixels}};
  }
  j["lines"] = lines;
  j["seconds"] = {{"fields", st.fields_seconds},
                  {"lines", st.lines_seconds},
                  {"draw", st.draw_seconds},
                  {"compose", st.compose_seconds}};
  return j;
}

std::string summary(const std::string& label, const render::RenderStats& st) {
  std::ostringstream s;
  s << label << ": fs=" << st.feature_size;
  for (int t = 0; t < render::kLineTypeCount; ++t) {
    const auto& ty = st.types[t];
    if (!ty.segments) continue;
    s << "  " << render::name_of(static_cast<render::LineType>(t)) << " " << ty.segments << " seg/"
      << ty.pixels << " px";
  }
  return s.str();
}

//! What the flags give before any input is read: every check that needs no mesh, in the order
//! the command has always made them (the first failing one is reported).
struct RenderPlan {
  frontend::RenderRequest request;
  int width = 0, height = 0;
  render::RenderSettings settings;
  double fixed_fs = 0.0;   // --feature-size, or 0 for auto
  bool from_file = false;  // --curvature: the field is read, not estimated
  bool derivs = false;     // a line type needs curvature derivatives
  std::vector<std::string> methods;
  bool output_svg = false;  // -o names an SVG: the visible lines, no raster
  render::ImageFormat format = render::ImageFormat::png;  // else the raster format of -o
  int view_count = 0;  // --views: the sweep's views; 0: one view, written as -o names it
};

//! View i of n's file: `path` with _III (zero-padded to the width of n - 1, at least 3 digits)
//! before its extension, which `ext` replaces when not empty: out.png -> out_007.png, out_007.json.
std::string view_path(const std::string& path, int i, int n, const std::string& ext) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  const size_t cut =
      dot != std::string::npos && (slash == std::string::npos || dot > slash) ? dot : path.size();
  const int width = std::max<int>(3, static_cast<int>(std::to_string(std::max(0, n - 1)).size()));
  std::string index = std::to_string(i);
  index.insert(0, static_cast<size_t>(std::max<int>(0, width - static_cast<int>(index.size()))),
               '0');
  return path.substr(0, cut) + "_" + index + (ext.empty() ? path.substr(cut) : ext);
}

nlohmann::json matrix_json(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

//! A camera as JSON: what a pipeline needs to project points into its image.
nlohmann::json camera_json(const render::Camera& camera) {
  return {{"eye", {camera.eye.x(), camera.eye.y(), camera.eye.z()}},
          {"target", {camera.target.x(), camera.target.y(), camera.target.z()}},
          {"up", {camera.up.x(), camera.up.y(), camera.up.z()}},
          {"fov_y_degrees", camera.fov_y_degrees},
          {"width", camera.width},
          {"height", camera.height},
          {"near", camera.near_plane},
          {"far", camera.far_plane},
          {"model_view", matrix_json(camera.view_matrix())},
          {"projection", matrix_json(camera.projection_matrix())}};
}

bool ends_with_svg(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".svg";
}

//! The format -o asks for by its extension (`-`, the standard output, is PNG).
void output_format(const RenderArgs& a, RenderPlan& p) {
  if (a.output == "-") return;
  if (ends_with_svg(a.output)) {
    if (!a.compare.empty())
      throw UsageError("-o " + a.output +
                       ": an SVG holds the lines of a single render; --compare writes a raster "
                       "sheet (" +
                       std::string(render::image_extensions()) + ")");
    p.output_svg = true;
    return;
  }
  const auto f = render::image_format_of(a.output);
  if (!f)
    throw UsageError("-o " + a.output + ": unknown output format (the name must end in " +
                     std::string(render::image_extensions()) + " or .svg)");
  p.format = *f;
}

//! The fields drawn: the curvature file's, the one method's, or the --compare list's.
std::vector<std::string> render_methods(const RenderArgs& a, bool from_file) {
  if (from_file && !a.compare.empty())
    throw UsageError("--curvature and --compare exclude each other");
  if (from_file && a.method_option->count() > 0)
    throw UsageError("--curvature and --method exclude each other");
  std::vector<std::string> methods = from_file ? std::vector<std::string>{"file:" + a.curvature_csv}
                                     : a.compare.empty() ? std::vector<std::string>{a.method}
                                                         : split_list(a.compare);
  if (!a.compare.empty() && !a.svg.empty())
    throw UsageError("--svg is for single renders, not --compare");
  return methods;
}

RenderPlan plan_render(const RenderArgs& a) {
  check_distinct_outputs({{"-o", a.output}, {"--svg", a.svg}, {"--stats", a.stats}});
  RenderPlan p;
  a.options->given().apply(p.request);
  p.width = p.request.width;
  p.height = p.request.height;
  p.settings = frontend::render_settings(p.request);
  p.fixed_fs = p.request.feature_size;
  p.from_file = !a.curvature_csv.empty();
  p.methods = render_methods(a, p.from_file);
  p.derivs = frontend::needs_derivatives(p.settings);
  if (!p.from_file)
    for (const auto& m : p.methods) frontend::check_render_method(m, p.derivs);
  output_format(a, p);
  if (!p.request.views.empty()) {
    p.view_count = frontend::parse_views(p.request.views).count;
    if (!a.compare.empty()) throw UsageError("--views and --compare exclude each other");
    if (a.output == "-")
      throw UsageError("--views writes one file per view: -o must name a file, not -");
    std::vector<std::pair<std::string, std::string>> outs;
    for (int i = 0; i < p.view_count; ++i) {
      outs.emplace_back("-o", view_path(a.output, i, p.view_count, ""));
      outs.emplace_back("-o", view_path(a.output, i, p.view_count, ".json"));
      if (!a.svg.empty()) outs.emplace_back("--svg", view_path(a.svg, i, p.view_count, ""));
    }
    if (!a.stats.empty()) outs.emplace_back("--stats", a.stats);
    check_distinct_outputs(outs);
  }
  return p;
}

Surface read_mesh(const std::string& input, bool keep_orientation, const Globals& g) {
  const auto t0 = std::chrono::steady_clock::now();
  ReadOptions ro;
  ro.orient = !keep_orientation;
  ro.require_mesh = true;
  Surface surface = read_surface(input, ro);
  const double t_read = seconds_since(t0);
  if (surface.num_faces() == 0) throw InputError(input + ": no faces to draw");
  info(g, input + ": " + std::to_string(surface.num_vertices()) + " vertices, " +
              std::to_string(surface.num_faces()) + " triangles (read in " +
              std::to_string(t_read) + " s)");
  return surface;
}

//! The mesh and what every method's drawing shares.
struct Scene {
  const Surface& surface;
  const MeshTopology& topology;
  const frontend::RenderScene& scene;
};

//! Method `m`'s curvature: estimated, or read from --curvature and checked against the mesh.
CurvatureField method_field(const RenderArgs& a, const Globals& g, const RenderPlan& p,
                            const Scene& sc, const std::string& m) {
  if (p.from_file) {
    CurvatureField field = read_curvature_csv(a.curvature_csv);
    if (field.size() != sc.surface.num_vertices())
      throw InputError(a.curvature_csv + ": " + std::to_string(field.size()) +
                       " rows, the mesh has " + std::to_string(sc.surface.num_vertices()) +
                       " vertices");
    if (p.derivs && !field.has_derivatives)
      throw InputError(a.curvature_csv +
                       ": no derivative columns (a,b,c,d), which suggestive contours, "
                       "ridges and valleys need (write it with curv estimate --derivatives --csv)");
    return field;
  }
  Progress progress(g, "estimate " + m);
  return frontend::drawing_curvature(sc.surface, sc.topology, sc.scene, p.request, m, p.derivs,
                                     progress.fn());
}

//! The drawings' statistics: one method's (`single`), or each method's and the shared feature size.
struct Drawn {
  nlohmann::json single, per_method = nlohmann::json::array(), per_view = nlohmann::json::array();
  double fs_used = 0.0;
  std::string fs_source;
};

//! --views: one estimate, then each view's drawing, written with its camera JSON (and SVG).
Drawn draw_views(const RenderArgs& a, const Globals& g, const RenderPlan& p, const Scene& sc,
                 render::Renderer& renderer) {
  using clock = std::chrono::steady_clock;
  Drawn d;
  const std::string& m = p.methods.front();
  const auto te = clock::now();
  const CurvatureField field = method_field(a, g, p, sc, m);
  const double t_est = seconds_since(te);
  render::RenderSettings settings = p.settings;
  // The feature size depends on the field and the sphere only: computed once for every view.
  d.fs_used = p.fixed_fs > 0.0 ? p.fixed_fs : render::feature_size(field, sc.scene.sphere);
  d.fs_source = p.fixed_fs > 0.0 ? "given" : "auto";
  settings.lines.feature_size = d.fs_used;
  const int n = static_cast<int>(sc.scene.cameras.size());
  double t_views = 0.0;
  for (int i = 0; i < n; ++i) {
    const render::Camera& camera = sc.scene.cameras[static_cast<size_t>(i)];
    const auto tr = clock::now();
    render::RenderOutput out = render::render_lines(renderer, sc.surface, sc.scene.normals, field,
                                                    camera, settings, &sc.topology);
    nlohmann::json j = stats_json(out.stats);
    j["feature_size_auto"] = !(p.fixed_fs > 0.0);
    j["view"] = i;
    j["image"] = view_path(a.output, i, n, "");
    j["camera"] = camera_json(camera);
    if (p.output_svg) {
      const auto polys = render::visible_polylines(out.lines, camera, out.draw);
      render::write_svg(j["image"].get<std::string>(), polys, p.width, p.height, settings.draw);
      j["svg_polylines"] = polys.size();
    } else {
      render::write_image(j["image"].get<std::string>(), out.draw.image, p.format);
    }
    if (!a.svg.empty()) {
      const auto polys = render::visible_polylines(out.lines, camera, out.draw);
      j["svg"] = view_path(a.svg, i, n, "");
      render::write_svg(j["svg"].get<std::string>(), polys, p.width, p.height, settings.draw);
      j["svg_polylines"] = polys.size();
    }
    nlohmann::json sidecar = {
        {"view", i},
        {"views", n},
        {"image", std::filesystem::path(j["image"].get<std::string>()).filename().string()},
        {"input", a.input},
        {"method", m},
        {"up", p.request.up},
        {"camera", camera_json(camera)}};
    write_file_atomically(view_path(a.output, i, n, ".json"), sidecar.dump(2) + "\n");
    j["seconds"]["render"] = seconds_since(tr);
    t_views += j["seconds"]["render"].get<double>();
    info(g, summary(m + " view " + std::to_string(i), out.stats));
    d.per_view.push_back(j);
  }
  info(g, std::to_string(n) + " views: estimate " + std::to_string(t_est) + " s once, views " +
              std::to_string(t_views) + " s");
  d.single = {{"method", m},
              {"feature_size", d.fs_used},
              {"feature_size_source", d.fs_source},
              {"seconds", {{"estimate", t_est}, {"views", t_views}}}};
  return d;
}

//! Draws each method's lines and writes the PNG (and SVG), or the --compare sheet.
Drawn draw_methods(const RenderArgs& a, const Globals& g, const RenderPlan& p, const Scene& sc,
                   render::Renderer& renderer) {
  using clock = std::chrono::steady_clock;
  render::RenderSettings settings = p.settings;
  std::vector<render::Image> images;
  Drawn d;
  d.fs_used = p.fixed_fs;
  d.fs_source = p.fixed_fs > 0.0 ? "given" : "auto";
  const size_t n = p.methods.size();
  for (const std::string& m : p.methods) {
    const auto te = clock::now();
    const CurvatureField field = method_field(a, g, p, sc, m);
    const double t_est = seconds_since(te);
    // One fixed feature size for every method of a comparison: from the first method, or given.
    if (!(d.fs_used > 0.0) && n > 1) {
      d.fs_used = render::feature_size(field, sc.scene.sphere);
      d.fs_source = "auto (" + p.methods[0] + ")";
    }
    settings.lines.feature_size = d.fs_used;
    const auto tr = clock::now();
    render::RenderOutput out = render::render_lines(renderer, sc.surface, sc.scene.normals, field,
                                                    sc.scene.camera, settings, &sc.topology);
    const double t_render = seconds_since(tr);
    if (n == 1) d.fs_source = out.stats.feature_size_auto ? "auto" : d.fs_source;
    info(g, summary(m, out.stats) + "  (estimate " + std::to_string(t_est) + " s, render " +
                std::to_string(t_render) + " s)");
    nlohmann::json j = stats_json(out.stats);
    j["method"] = m;
    j["feature_size_source"] = d.fs_source;
    j["seconds"]["estimate"] = t_est;
    j["seconds"]["render"] = t_render;
    if (n == 1) {
      const auto tw = clock::now();
      if (p.output_svg) {
        const auto polys = render::visible_polylines(out.lines, sc.scene.camera, out.draw);
        render::write_svg(a.output, polys, p.width, p.height, settings.draw);
        j["svg_polylines"] = polys.size();
      } else {
        render::write_image(a.output, out.draw.image, p.format);
      }
      j["seconds"]["png"] = seconds_since(tw);
      if (!a.svg.empty()) {
        const auto polys = render::visible_polylines(out.lines, sc.scene.camera, out.draw);
        render::write_svg(a.svg, polys, p.width, p.height, settings.draw);
        j["svg_polylines"] = polys.size();
      }
      info(g, "render total (fields + lines + draw + compose + png): " +
                  std::to_string(t_render + j["seconds"]["png"].get<double>()) + " s");
      d.single = j;
    } else {
      images.push_back(std::move(out.draw.image));
      d.per_method.push_back(j);
    }
  }
  if (n > 1) render::write_image(a.output, render::side_by_side(images, p.methods), p.format);
  return d;
}

//! --stats: the input, camera, settings and each drawing's statistics as JSON.
void write_stats(const RenderArgs& a, const RenderPlan& p, const Scene& sc,
                 render::Renderer& renderer, const Drawn& d) {
  const Surface& surface = sc.surface;
  const render::Camera& camera = sc.scene.camera;
  const render::BoundingSphere& sphere = sc.scene.sphere;
  nlohmann::json s;
  s["input"] = a.input;
  s["vertices"] = surface.num_vertices();
  s["faces"] = surface.num_faces();
  s["size"] = {p.width, p.height};
  s["camera"] = {{"eye", {camera.eye.x(), camera.eye.y(), camera.eye.z()}},
                 {"target", {camera.target.x(), camera.target.y(), camera.target.z()}},
                 {"up", {camera.up.x(), camera.up.y(), camera.up.z()}},
                 {"fov_y_degrees", camera.fov_y_degrees}};
  s["bounding_sphere"] = {{"center", {sphere.center.x(), sphere.center.y(), sphere.center.z()}},
                          {"radius", sphere.radius}};
  s["normals"] = p.request.normals;
  s["line_width"] = p.request.line_width;
  s["supersample"] = p.request.supersample;
  s["shade"] = p.request.shade;
  s["fade"] = p.request.fade;
  s["pixel_coverage_threshold"] = render::kPixelCoverageThreshold;
  s["renderer"] = renderer.context().renderer();
  if (p.view_count > 0) {
    s.update(d.single);
    s["views"] = d.per_view;
  } else if (p.methods.size() == 1) {
    s.update(d.single);
  } else {
    s["feature_size"] = d.fs_used;
    s["feature_size_source"] = d.fs_source;
    s["methods"] = d.per_method;
  }
  write_file_atomically(a.stats, s.dump(2) + "\n");
}

int run_render(const RenderArgs& a, const Globals& g) {
  const RenderPlan plan = plan_render(a);
  // A raster format this OpenImageIO cannot write is refused before any work (PNG it always can).
  if (!plan.output_svg && plan.format != render::ImageFormat::png &&
      !render::image_format_available(plan.format))
    throw UsageError("-o " + a.output + ": this OpenImageIO has no " +
                     std::string(render::name_of(plan.format)) + " writer");
  // Load the image codec (OpenImageIO, ~0.5 s) while the mesh is read and its curvature estimated.
  std::thread png_preload([svg = plan.output_svg] {
    if (!svg) render::preload_png_codec();
  });
  struct Joiner {
    std::thread& t;
    ~Joiner() {
      if (t.joinable()) t.join();
    }
  } joiner{png_preload};
  const Surface surface = read_mesh(a.input, a.keep_orientation, g);
  const MeshTopology topology(surface);  // one for the normals, every estimate and every drawing
  const frontend::RenderScene drawing = frontend::make_scene(surface, topology, plan.request);
  const Scene scene{surface, topology, drawing};

  render::Renderer renderer;
  const Drawn drawn = plan.view_count > 0 ? draw_views(a, g, plan, scene, renderer)
                                          : draw_methods(a, g, plan, scene, renderer);
  if (!a.stats.empty()) write_stats(a, plan, scene, renderer, drawn);
  return kOk;
}

}  // namespace

Job register_render(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<RenderArgs>();
  sub.footer(
      "Lines: contours (n.v = 0, kept where the radial curvature is >= 0), suggestive (DeCarlo et\n"
      "al. 2003, as rtsc draws them: kr = 0 where D/(n.v) > T/fs^2, faded), ridges, valleys\n"
      "(Ohtake 2004), apparent (Judd et al. 2007: maxima of the view-dependent curvature q1\n"
      "along its direction, kept where q1 > AR/fs, faded; needs no curvature derivatives),\n"
      "boundaries.\n"
      "Views: --view AZ,EL[,DIST] orbits the bounding sphere's centre about the --up axis (z by\n"
      "default; degrees; DIST in bounding-sphere radii, default: the sphere fills 90% of the\n"
      "smaller side). The default view is AZ,EL = -90,90 about z: from +z with +y up, as rtsc\n"
      "starts; about y or x it is 0,0: from +z (y up) or +y (x up).\n"
      "--views N | ring:N[:ELEV]: one estimate, N drawings at the default distance (a Fibonacci\n"
      "spiral on the view sphere, or a ring at ELEV degrees, 20 by default), written as\n"
      "OUT_000.EXT ... with OUT_000.json holding each camera (eye, target, up, fov, size, near,\n"
      "far, row-major model_view and projection: pixel x = (ndc_x + 1) W / 2, y = (1 - ndc_y) H / "
      "2).\n"
      "--compare m1,m2,...: one sheet, same camera, normals, thresholds and ONE feature size\n"
      "(from the first method unless --feature-size is given); --stats lists each method.\n"
      "Stats JSON: feature size, thresholds, per line type: segments, length (world units),\n"
      "ink (sum of coverage x alpha), pixels (coverage > 0.5/255); timings.");
  sub.add_option("input", a->input, "Triangle mesh (OFF, OBJ, PLY, STL)")->required();
  sub.add_option("-o,--output", a->output,
                 "Output image, its format by extension: .png, .jpg/.jpeg, .tif/.tiff, .exr, or "
                 ".svg for the visible lines (the sheet with --compare: raster only)")
      ->required();
  a->method_option =
      sub.add_option("-m,--method", a->method, "Curvature estimator")->capture_default_str();
  sub.add_option("--compare", a->compare, "Comma-separated estimators drawn side by side");
  sub.add_option(
      "--curvature", a->curvature_csv,
      "Use this curvature CSV (from `curv estimate --derivatives --csv`) instead of estimating");
  a->options =
      std::make_shared<CliOptions<frontend::RenderRequest>>(sub, frontend::render_options());
  add_keep_orientation(sub, a->keep_orientation);
  sub.add_option("--svg", a->svg, "Also write the visible lines as SVG polylines");
  sub.add_option("--stats", a->stats, "Write statistics as JSON");
  return {[a, &g] { return run_render(*a, g); }, [a] { plan_render(*a); }};
}

}  // namespace curv::app
