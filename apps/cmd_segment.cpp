// curv segment: curvature-clustering segmentation of a mesh (Lavoue, Dupont & Baskurt 2005 style),
// written as a Princeton Segmentation Benchmark .seg file, optionally a coloured PLY and a JSON
// summary.
#include "app.h"
#include "option_table.h"

#include "curv/core/error.h"
#include "curv/estimators/estimate.h"
#include "curv/io/atomic_file.h"
#include "curv/io/read.h"
#include "curv/io/read_csv.h"
#include "curv/segment/palette.h"
#include "curv/segment/seg_file.h"
#include "curv/segment/segment.h"

#include "curv/core/topology.h"
#include "curv/normals/normals.h"
#include "curv/render/image.h"
#include "curv/render/render.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace curv::app {

namespace {
struct SegmentArgs {
  std::string input, output, ply, json, curvature_csv, method, png, view = "-90,90",
                                                                    size = "800x800";
  std::shared_ptr<CliOptions<segment::SegmentOptions>> options;
  bool ascii = false, keep_orientation = false;
};

//! `robust` when the suite has it, else `rusinkiewicz`.
std::string default_method() {
  for (const auto& m : available_methods())
    if (m.name == "robust") return "robust";
  return "rusinkiewicz";
}

//! What the flags give before any input is read: every check that needs no mesh.
struct SegmentPlan {
  segment::SegmentOptions options;
  Method method = Method::robust;   // when not --curvature
  frontend::RenderRequest picture;  // --png: --view and --size
};

//! --view and --size, checked as `curv render` checks them.
frontend::RenderRequest picture_request(const SegmentArgs& a) {
  frontend::Given<frontend::RenderRequest> given(frontend::render_options());
  given.give("size", a.size);
  given.give("view", a.view);
  frontend::RenderRequest r;
  given.apply(r);
  return r;
}

SegmentPlan plan_segment(const SegmentArgs& a) {
  if (a.output.empty() && a.ply.empty() && a.json.empty() && a.png.empty())
    throw UsageError("nothing to write: give -o LABELS.seg, --ply, --png and/or --json");
  check_distinct_outputs(
      {{"-o", a.output}, {"--ply", a.ply}, {"--png", a.png}, {"--json", a.json}});
  // --png writes PNG only (`curv render -o` chooses among formats by extension): another name
  // would give PNG bytes under it.
  if (!a.png.empty() && a.png != "-" && render::image_format_of(a.png) != render::ImageFormat::png)
    throw UsageError("--png " + a.png + ": the name must end in .png");
  SegmentPlan p;
  a.options->given().apply(p.options);
  if (!a.curvature_csv.empty()) {
    if (!a.method.empty()) throw UsageError("--curvature and --method exclude each other");
  } else {
    p.method = parse_method(a.method.empty() ? default_method() : a.method);
  }
  p.picture = picture_request(a);  // checked with or without --png: a bad value is a mistake
  return p;
}

//! The segmentation as a picture: each region flat-shaded in its palette colour (the render
//! library is given per-face colours), with contours and boundaries drawn over it.
void render_segmentation(const std::string& png, const frontend::RenderRequest& picture,
                         const Surface& surface, const MeshTopology& topology,
                         const std::vector<int>& labels) {
  NormalOptions no;
  no.method = NormalMethod::max1999;
  const std::vector<Vec3> normals = vertex_normals(surface, &topology, no);
  render::RenderSettings settings;
  settings.lines.enabled = {};
  settings.lines.enabled[static_cast<int>(render::LineType::contour)] = true;
  settings.lines.enabled[static_cast<int>(render::LineType::boundary)] = true;
  settings.draw.shading = render::Shading::lambert;
  settings.draw.flat_shading = true;
  for (const auto& c : segment::face_colors(labels))
    settings.draw.face_colors.push_back(render::Rgb{c[0] / 255.0, c[1] / 255.0, c[2] / 255.0});
  CurvatureField flat;  // contours need only n.v: zero curvature keeps every contour segment
  flat.vertices.resize(surface.positions.size());
  const render::BoundingSphere sphere = render::bounding_sphere(surface.positions, surface.faces);
  const render::Camera camera = frontend::make_camera(picture, sphere);
  render::Renderer renderer;
  const auto out =
      render::render_lines(renderer, surface, normals, flat, camera, settings, &topology);
  render::write_png(png, out.draw.image);
}

nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

int run_segment(SegmentArgs& a, const Globals& g) {
  const SegmentPlan plan = plan_segment(a);
  const auto t0 = std::chrono::steady_clock::now();
  ReadOptions ro;
  ro.orient = !a.keep_orientation;
  ro.require_mesh = true;
  ro.keep_topology = true;  // one for the estimate, the segmentation and the picture
  ReadReport report;
  segment::SegmentOptions opt = plan.options;
  const Surface surface = read_surface(a.input, ro, &report);
  if (!surface.is_mesh())
    throw InputError(a.input + ": segmentation needs a triangle mesh; this is a point cloud");
  const MeshTopology& topology = *report.topology;
  const double t_read = seconds_since(t0);
  {
    std::ostringstream s;
    s << a.input << ": " << surface.num_vertices() << " vertices, " << surface.num_faces()
      << " triangles";
    if (surface.input_face_count != surface.num_faces())
      s << " from " << surface.input_face_count << " polygons";
    s << " (read in " << t_read << " s)";
    info(g, s.str());
  }

  const auto t1 = std::chrono::steady_clock::now();
  CurvatureField field;
  std::string method = a.method;
  if (!a.curvature_csv.empty()) {
    field = read_curvature_csv(a.curvature_csv);
    if (field.size() != surface.num_vertices())
      throw InputError(a.curvature_csv + ": " + std::to_string(field.size()) +
                       " rows, the mesh has " + std::to_string(surface.num_vertices()) +
                       " vertices");
    method = "file:" + a.curvature_csv;
  } else {
    if (method.empty()) method = default_method();
    EstimateOptions eo;
    eo.method = plan.method;
    RunOptions run;
    run.threads = opt.threads;
    Progress progress(g, "curvature " + method);
    run.progress = progress.fn();
    field = estimate_curvature(surface, eo, run, &topology);
  }
  const double t_curv = seconds_since(t1);
  info(g, "curvature (" + method + "): " + std::to_string(t_curv) + " s");

  segment::Segmentation seg;
  {
    Progress progress(g, "segment");
    opt.progress = progress.fn();
    seg = segment::segment_mesh(surface, field, opt, &topology);
  }
  {
    std::ostringstream s;
    s << "segment: " << seg.num_regions() << " regions (" << seg.initial_regions
      << " before merging, " << seg.cluster_centers.size() << " clusters) in " << seg.timings.total
      << " s";
    if (opt.regions > 0 && seg.num_regions() != opt.regions)
      s << "; note: " << opt.regions
        << " regions were asked for (the mesh's connected pieces allow no fewer)";
    info(g, s.str());
  }

  const auto t2 = std::chrono::steady_clock::now();
  if (!a.output.empty()) segment::write_seg(a.output, seg.input_face_label);
  if (!a.ply.empty()) segment::write_segmentation_ply(a.ply, surface, seg.face_label, {a.ascii});
  if (!a.png.empty()) render_segmentation(a.png, plan.picture, surface, topology, seg.face_label);
  const double t_write = seconds_since(t2);
  if (!a.json.empty()) {
    nlohmann::json j;
    j["input"] = a.input;
    j["vertices"] = surface.num_vertices();
    j["triangles"] = surface.num_faces();
    j["input_faces"] = surface.input_face_count;
    j["curvature"] = method;
    j["options"] = {{"clusters", opt.clusters},
                    {"regions", opt.regions},
                    {"merge_threshold", opt.merge_threshold},
                    {"sharp_angle", opt.sharp_angle},
                    {"curvature_scale", opt.curvature_scale},
                    {"rectify", opt.rectify},
                    {"seed", opt.seed}};
    j["length_scale"] = seg.length_scale;
    j["num_regions"] = seg.num_regions();
    j["initial_regions"] = seg.initial_regions;
    j["sharp_exclusion_rings"] = seg.sharp_exclusion_rings;
    j["merges"] = seg.merges;
    j["sharp_merges"] = seg.sharp_merges;
    j["relaxed_faces"] = seg.relaxed_faces;
    j["rectified_faces"] = seg.rectified_faces;
    int sharp = 0;
    for (unsigned char s : seg.sharp_edge) sharp += s;
    j["sharp_edges"] = sharp;
    nlohmann::json centers = nlohmann::json::array();
    for (const auto& c : seg.cluster_centers) centers.push_back({c.x(), c.y()});
    j["cluster_centers"] = centers;
    nlohmann::json regions = nlohmann::json::array();
    for (int l = 0; l < seg.num_regions(); ++l) {
      const auto& r = seg.regions[l];
      regions.push_back({{"label", l},
                         {"faces", r.input_faces},
                         {"triangles", r.triangles},
                         {"area", r.area},
                         {"mean_k1", finite_or_null(r.mean_k1)},
                         {"mean_k2", finite_or_null(r.mean_k2)},
                         {"cluster", r.cluster}});
    }
    j["regions"] = regions;
    const auto& t = seg.timings;
    j["timings"] = {{"read", t_read},
                    {"curvature", t_curv},
                    {"sharp_edges", t.sharp_edges},
                    {"clustering", t.clustering},
                    {"regions", t.regions},
                    {"merging", t.merging},
                    {"relaxation", t.relaxation},
                    {"rectification", t.rectification},
                    {"segmentation", t.total},
                    {"write", t_write}};
    write_file_atomically(a.json, j.dump(2) + "\n");
  }
  return kOk;
}
}  // namespace

Job register_segment(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<SegmentArgs>();
  sub.footer(
      "Pipeline: sharp edges -> K-means of per-vertex (tanh(k1 L/s), tanh(k2 L/s)), L = sqrt(area) "
      "->\n"
      "triangle labels and connected regions -> greedy merging (to R regions, or while the cost "
      "is\n"
      "below the threshold) -> border relaxation -> rectification along principal directions.\n"
      "LABELS.seg: one label per input face (Princeton Segmentation Benchmark format), 0..n-1.\n"
      "Same input, options and seed give byte-identical outputs for any thread count.");
  sub.add_option("input", a->input, "Mesh (OFF, OBJ, PLY, STL)")->required();
  sub.add_option("-o,--output", a->output, "Output labels, one per input face (.seg)");
  sub.add_option("-m,--method", a->method,
                 "Curvature estimator (default: robust when available, else rusinkiewicz)");
  sub.add_option("--curvature", a->curvature_csv,
                 "Use this curvature CSV (from `curv estimate --csv`) instead of estimating");
  a->options =
      std::make_shared<CliOptions<segment::SegmentOptions>>(sub, frontend::segment_options());
  sub.add_option("--ply", a->ply, "Also write a PLY with one colour per region (face colours)");
  sub.add_option("--png", a->png,
                 "Also write a picture of the regions (flat-shaded, one colour each)");
  sub.add_option("--view", a->view,
                 "--png camera: AZ,EL[,DIST] (degrees; DIST in bounding-sphere radii)")
      ->capture_default_str();
  sub.add_option("--size", a->size, "--png size WxH")->capture_default_str();
  sub.add_flag("--ascii", a->ascii, "Ascii PLY instead of binary");
  add_keep_orientation(sub, a->keep_orientation);
  sub.add_option("--json", a->json,
                 "Also write a JSON summary (regions: faces, area, mean k1/k2; timings)");
  return {[a, &g] { return run_segment(*a, g); }, [a] { plan_segment(*a); }};
}

}  // namespace curv::app
