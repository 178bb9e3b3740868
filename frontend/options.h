#pragma once
//! \file
//! The options of the `curv` command and of the Python module, in one table per job (estimate,
//! segment, render, generate): each option's name, help, kind, default and the setter that checks
//! and stores its value. The command line registers a flag per row (apps/option_table.h) and the
//! Python module a keyword per row (python/), so both speak the same names, defaults and
//! messages; neither keeps a list of its own.
//!
//! Names are the long flags without the dashes ("region-scale"); the Python keyword is the name
//! with '-' -> '_' (region_scale). The default of a row is what `get` reads from a
//! default-constructed target, so it is the library's own default, not a copy of it.
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/render/camera.h"
#include "curv/render/render.h"
#include "curv/segment/segment.h"
#include "curv/surfaces/ground_truth.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace curv::frontend {

//! number_or_text: a number or a word (--region-scale 3 or auto), read as a text.
enum class Kind : std::uint8_t { flag, integer, number, text, number_or_text };

//! The Python type of a kind, as the stubs and docstrings write it ("bool", "int", "float",
//! "str", "Union[float, str]").
std::string_view python_type(Kind kind);

//! The Python keyword of a row named `name`: '-' written '_' (region-scale: region_scale).
std::string python_keyword(std::string_view name);

//! A value as given: a flag's bool, an integer, a number or a text, by the row's kind.
using Value = std::variant<bool, long long, double, std::string>;

template <class Target>
struct Option {
  std::string_view name;        //!< the long flag without "--"
  std::string_view short_name;  //!< one letter, or empty
  std::string_view group;       //!< --help group; empty: the command's main options
  Kind kind = Kind::text;
  std::string_view help;
  std::string_view excludes;  //!< the name of an option not to be given with this one, or empty
  Value (*get)(const Target&) = nullptr;
  //! Checks `value` (of the row's kind) and stores it. \throw UsageError naming the flag.
  void (*set)(Target&, const Value&) = nullptr;
};

//! A job's options, in the order they are applied (a row that resets others, like --paper,
//! comes before them).
template <class Target>
using Table = std::vector<Option<Target>>;

//! The text of a value, as --help shows defaults and as parse_value reads it back ("" for an
//! unset text; numbers in the shortest form that reads back to the same double).
std::string format_value(const Value& v);

//! Reads the text of a command-line value as `kind`. \throw UsageError naming `--name`.
Value parse_value(Kind kind, std::string_view text, std::string_view name);

//! The row named `name` of `table`, or null.
template <class Target>
const Option<Target>* find_option(const Table<Target>& table, std::string_view name) {
  for (const auto& o : table)
    if (o.name == name) return &o;
  return nullptr;
}

//! The values given for some rows of a table (by flags or keywords), applied in the table's order.
template <class Target>
struct Given {
  const Table<Target>* table = nullptr;
  std::vector<Value> values;  //!< one per row, meaningful where `given`
  std::vector<char> given;    //!< one per row (not std::optional<Value>: GCC 12 warns falsely)

  explicit Given(const Table<Target>& t) : table(&t), values(t.size()), given(t.size(), 0) {}

  //! Gives `name` the value `v` (replacing an earlier one). \throw std::logic_error for a name
  //! the table does not have.
  void give(std::string_view name, const Value& v) {
    const size_t i = index(name);
    values[i] = v;
    given[i] = 1;
  }
  //! The value given for `name`, or null.
  const Value* find(std::string_view name) const {
    const size_t i = index(name);
    return given[i] ? &values[i] : nullptr;
  }
  //! The text given for `name`, or its default.
  std::string text(std::string_view name) const {
    const size_t i = index(name);
    return format_value(given[i] ? values[i] : (*table)[i].get(Target{}));
  }
  //! Stores every given value into `target` through its row's checks, in the table's order.
  //! \throw UsageError for a bad value, or two rows that exclude each other both given.
  void apply(Target& target) const {
    for (size_t i = 0; i < values.size(); ++i) {
      if (!given[i]) continue;
      const auto& row = (*table)[i];
      if (!row.excludes.empty() && given[index(row.excludes)])
        throw UsageError("--" + std::string(row.name) + " and --" + std::string(row.excludes) +
                         " exclude each other");
      row.set(target, values[i]);
    }
  }

 private:
  size_t index(std::string_view name) const {
    for (size_t i = 0; i < table->size(); ++i)
      if ((*table)[i].name == name) return i;
    throw std::logic_error("no option --" + std::string(name));
  }
};

// --- estimate: the method options of every command that runs estimators -----------------------

//! What the method options set: the estimator's options and the run's thread count.
struct EstimateTarget {
  EstimateOptions options;
  RunOptions run;
};

//! --normals, -j/--threads, then the robust estimator's and the baselines' parameters.
const Table<EstimateTarget>& estimate_options();

//! Applies one --normals value ("max", "robust", "robust:3", ...): robust[:N] sets
//! robust.refine_normals (N, or the configured passes, at least one) and robust_input_normals.
//! \throw UsageError for anything else.
void apply_normals_spec(const std::string& spec, EstimateOptions& options);

// --- segment -------------------------------------------------------------------------------------

//! -k/--clusters, -r/--regions, -t/--merge-threshold, --sharp-angle, --curvature-scale,
//! --no-rectify, --seed, -j/--threads.
const Table<segment::SegmentOptions>& segment_options();

// --- render --------------------------------------------------------------------------------------

//! What the drawing options of `curv render` give, checked: the image, the camera, the lines and
//! the normals the lines are drawn with.
struct RenderRequest {
  int width = 820, height = 668;
  std::string view;      //!< "AZ,EL[,DIST]", or empty: the default orbit
  std::string lookat;    //!< "EX,EY,EZ,CX,CY,CZ", or empty
  std::string up = "z";  //!< the orbit's up axis: x, y or z
  std::string views;     //!< a sweep: "N", "ring:N" or "ring:N:ELEV" (N <= 10000); empty: one view
  double fov = render::kDefaultFovY;
  std::string lines = "contours,suggestive,boundaries";
  double sc_threshold = 0.01, ar_threshold = 0.1;
  bool fade = true;
  double feature_size = 0.0;  //!< world units; 0: auto
  std::string shade = "none";
  double line_width = 2.5;
  int supersample = 1;
  bool colors = false;
  std::string normals = "auto";  //!< the normals the lines are drawn with: auto, input, max, ...
  int threads = 0;
};

//! --size, --view, --lookat, --up, --views, --fov, --lines, --sc-threshold, --ar-threshold,
//! --no-fade, --feature-size, --shade, --line-width, --supersample, --colors, --normals,
//! -j/--threads.
const Table<RenderRequest>& render_options();

//! The line and drawing settings of a request (feature size left to the caller: 0 is auto).
render::RenderSettings render_settings(const RenderRequest& r);

//! Whether the lines asked need the curvature derivatives (suggestive contours, ridges, valleys).
bool needs_derivatives(const render::RenderSettings& settings);

//! The request's camera: --lookat, --view or the default orbit of `sphere` (about --up).
//! \throw UsageError for a --view distance inside the sphere.
render::Camera make_camera(const RenderRequest& r, const render::BoundingSphere& sphere);

//! A --views value: "N" (1 <= N <= 10000 views on the view sphere), "ring:N" or "ring:N:ELEV" (N
//! azimuths at ELEV degrees, default render::kDefaultRingElevation). \throw UsageError naming
//! --views.
render::ViewSweep parse_views(std::string_view text);

//! The request's cameras: each view of --views (render::sweep_cameras about --up), or the one
//! camera of make_camera.
std::vector<render::Camera> make_cameras(const RenderRequest& r,
                                         const render::BoundingSphere& sphere);

//! What every drawing of one mesh shares: the normals the lines are drawn with, the bounding
//! sphere and the cameras.
struct RenderScene {
  NormalOptions normal_options;
  std::vector<Vec3> normals;
  render::BoundingSphere sphere;
  render::Camera camera;                //!< the first of `cameras`
  std::vector<render::Camera> cameras;  //!< make_cameras: one, or each view of --views
};

//! The scene of `surface` (a mesh with faces) for the request.
RenderScene make_scene(const Surface& surface, const MeshTopology& topology,
                       const RenderRequest& r);

//! Throws UsageError unless `method` draws on meshes and, where `derivatives`, estimates them.
void check_render_method(std::string_view method, bool derivatives);

//! The curvature a drawing of the scene uses: `method` on the scene's normals, with the
//! derivatives where the lines need them and the request's threads.
CurvatureField drawing_curvature(const Surface& surface, const MeshTopology& topology,
                                 const RenderScene& scene, const RenderRequest& r,
                                 std::string_view method, bool derivatives,
                                 const ProgressFn& progress);

// --- generate ------------------------------------------------------------------------------------

//! -s/--surface, -t/--tessellation, -n/--vertices, --noise, --seed, --slivers.
const Table<GenerateOptions>& generate_options();

}  // namespace curv::frontend
