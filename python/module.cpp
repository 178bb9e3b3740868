// The Python module curv._curv: surfaces, curvature, segmentation, line drawings and ground
// truth as numpy arrays. Options come from the frontend tables the `curv` command registers its
// flags from, so keywords, defaults and messages are the command's. The GIL is released while
// the library works; results are numpy views of the library's own buffers (no copy), kept alive
// by the Python object that owns them.
#include "options.h"

#include "curv/core/error.h"
#include "curv/core/make_surface.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/eval/accuracy.h"
#include "curv/io/read.h"
#include "curv/render/image.h"
#include "curv/render/render.h"
#include "curv/segment/segment.h"
#include "curv/surfaces/ground_truth.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace py = pybind11;

namespace curv::python {

namespace {

// --- exceptions ----------------------------------------------------------------------------------

PyObject* g_curv_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_usage_error = nullptr;
PyObject* g_output_error = nullptr;
PyObject* g_internal_error = nullptr;

//! A Python exception class `curv.<name>` deriving from CurvError and `base`.
PyObject* new_error(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("curv.") + name;
  PyObject* bases = base ? PyTuple_Pack(2, g_curv_error, base) : nullptr;
  PyObject* cls =
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base ? bases : PyExc_Exception, nullptr);
  Py_XDECREF(bases);
  if (!cls) throw py::error_already_set();
  m.attr(name) = py::handle(cls);
  return cls;
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const py::builtin_exception&) {
    throw;  // pybind11's own (TypeError, ValueError, ...)
  } catch (const py::error_already_set&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;  // MemoryError
  } catch (const InputError& e) {
    PyErr_SetString(g_input_error, e.what());
  } catch (const UsageError& e) {
    PyErr_SetString(g_usage_error, e.what());
  } catch (const OutputError& e) {
    PyErr_SetString(g_output_error, e.what());
  } catch (const std::exception& e) {
    PyErr_SetString(g_internal_error, e.what());
  }
}

// --- arrays --------------------------------------------------------------------------------------

//! A read-only numpy view of `rows` x `cols` elements of `T` at `data`, rows `row_stride` bytes
//! apart, kept alive by `owner`. cols == 0: a vector of `rows`.
template <class T>
py::array view(const void* data, py::ssize_t rows, py::ssize_t cols, py::ssize_t row_stride,
               py::handle owner) {
  std::vector<py::ssize_t> shape{rows}, strides{row_stride};
  if (cols > 0) {
    shape.push_back(cols);
    strides.push_back(static_cast<py::ssize_t>(sizeof(T)));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

//! A numpy array that owns `v` (moved into a capsule): no copy.
template <class T>
py::array owning(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array(py::dtype::of<T>(), shape, heap->data(), owner);
}

// --- surfaces ------------------------------------------------------------------------------------

//! A surface and, for meshes, its topology (built once, on first use, and shared by every
//! estimate, segmentation and drawing of it).
class PySurface {
 public:
  explicit PySurface(Surface s, std::shared_ptr<const MeshTopology> topology = nullptr)
      : surface_(std::move(s)), topology_(std::move(topology)) {}
  const Surface& surface() const { return surface_; }
  const MeshTopology& topology() const {
    std::call_once(built_, [this] {
      if (!topology_) topology_ = std::make_shared<const MeshTopology>(surface_);
    });
    return *topology_;
  }

 private:
  Surface surface_;
  mutable std::shared_ptr<const MeshTopology> topology_;
  mutable std::once_flag built_;
};

//! Rows of an (n, 3) numeric array as points. \throw InputError naming `what`.
std::vector<Vec3> points_of(const py::handle& obj, const char* what) {
  py::array a = py::array::ensure(obj);
  if (!a) throw InputError(std::string(what) + ": expected an array of shape (n, 3)");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError(std::string(what) + ": expected a numeric array, not dtype " +
                     std::string(py::str(a.dtype())));
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InputError(std::string(what) + ": expected shape (n, 3), not " +
                     std::string(py::str(py::getattr(a, "shape"))));
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  const py::ssize_t n = d.shape(0);
  std::vector<Vec3> out(static_cast<size_t>(n));
  const double* p = d.data();
  for (py::ssize_t i = 0; i < n; ++i) out[i] = Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  return out;
}

//! Rows of an (m, 3) integer array as triangles. \throw InputError.
std::vector<Face> faces_of(const py::handle& obj) {
  py::array a = py::array::ensure(obj);
  if (!a) throw InputError("F: expected an integer array of shape (m, 3)");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InputError("F: expected an integer array, not dtype " + std::string(py::str(a.dtype())));
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InputError("F: expected shape (m, 3), not " +
                     std::string(py::str(py::getattr(a, "shape"))));
  auto d = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  const py::ssize_t m = d.shape(0);
  std::vector<Face> out(static_cast<size_t>(m));
  const long long* p = d.data();
  for (py::ssize_t t = 0; t < m; ++t)
    for (int c = 0; c < 3; ++c) {
      const long long x = p[3 * t + c];
      if (x < 0 || x > std::numeric_limits<int>::max())
        throw InputError("F[" + std::to_string(t) + "]: vertex index " + std::to_string(x) +
                         " is out of range");
      out[t][c] = static_cast<int>(x);
    }
  return out;
}

std::shared_ptr<PySurface> from_arrays(const py::handle& V, const py::handle& F,
                                       const py::handle& N) {
  std::vector<Vec3> positions = points_of(V, "V");
  if (positions.empty()) throw InputError("V: no points");
  std::vector<Vec3> normals;
  if (!N.is_none()) {
    normals = points_of(N, "N");
    if (normals.size() != positions.size())
      throw InputError("N: " + std::to_string(normals.size()) + " rows for " +
                       std::to_string(positions.size()) + " points");
  }
  Surface s;
  if (F.is_none()) {
    s = make_point_cloud(std::move(positions), std::move(normals));
  } else {
    std::vector<Face> faces = faces_of(F);
    if (faces.empty()) throw InputError("F: no faces (pass F=None for a point cloud)");
    s = make_mesh(std::move(positions), std::move(faces));
    if (!normals.empty()) {
      s.normals = std::move(normals);
      validate_surface(s);
    }
  }
  return std::make_shared<PySurface>(std::move(s));
}

//! A Surface, or (V, F) arrays made into one.
std::shared_ptr<PySurface> surface_of(const py::handle& surface_or_V, const py::handle& F) {
  if (py::isinstance<PySurface>(surface_or_V)) {
    if (!F.is_none()) throw UsageError("F is given with a Surface: pass one or the other");
    return surface_or_V.cast<std::shared_ptr<PySurface>>();
  }
  return from_arrays(surface_or_V, F, py::none());
}

std::shared_ptr<PySurface> read(const std::string& path, bool keep_orientation) {
  ReadOptions ro;
  ro.keep_topology = true;
  ro.orient = !keep_orientation;
  ReadReport report;
  Surface s;
  {
    py::gil_scoped_release release;
    s = read_surface(path, ro, &report);
  }
  return std::make_shared<PySurface>(std::move(s), std::move(report.topology));
}

// --- options -------------------------------------------------------------------------------------

//! The Python value of a keyword as the row's kind. \throw TypeError for another type.
frontend::Value value_of(frontend::Kind kind, const py::handle& v, const std::string& key) {
  const bool is_bool = py::isinstance<py::bool_>(v) ||
                       std::string(py::str(py::type::of(v).attr("__name__"))) == "bool_";
  const bool is_int = !is_bool && PyIndex_Check(v.ptr());
  const bool is_float = py::isinstance<py::float_>(v) || PyFloat_Check(v.ptr());
  switch (kind) {
    case frontend::Kind::flag:
      if (is_bool) return static_cast<bool>(py::bool_(py::reinterpret_borrow<py::object>(v)));
      break;
    case frontend::Kind::integer:
      if (is_int) return py::int_(py::reinterpret_borrow<py::object>(v)).cast<long long>();
      break;
    case frontend::Kind::number:
      if (is_int || is_float)
        return py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
      break;
    case frontend::Kind::text:
      if (py::isinstance<py::str>(v)) return v.cast<std::string>();
      break;
    case frontend::Kind::number_or_text:
      if (py::isinstance<py::str>(v)) return v.cast<std::string>();
      // region_scale=3.5: Python's repr of a float reads back to the same double.
      if (is_int || is_float) return std::string(py::repr(v));
      break;
  }
  static const char* kNames[] = {"a bool", "an int", "a number", "a str", "a number or a str"};
  throw py::type_error(key + ": expected " + kNames[static_cast<int>(kind)] + ", not " +
                       std::string(py::str(py::type::of(v).attr("__name__"))));
}

//! The keywords `kwargs` against `table` (None: the default). \throw TypeError for a keyword the
//! table does not have.
template <class Target>
frontend::Given<Target> given_of(const frontend::Table<Target>& table, const py::dict& kwargs,
                                 const char* function) {
  frontend::Given<Target> g(table);
  for (const auto& [k, v] : kwargs) {
    const std::string key = py::str(k);
    const frontend::Option<Target>* row = nullptr;
    for (const auto& r : table)
      if (frontend::python_keyword(r.name) == key) row = &r;
    if (!row) {
      std::string known;
      for (const auto& r : table)
        known += (known.empty() ? "" : ", ") + frontend::python_keyword(r.name);
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + key +
                           "' (its options: " + known + ")");
    }
    if (v.is_none()) continue;
    g.give(row->name, value_of(row->kind, v, key));
  }
  return g;
}

//! One line per row for docstrings: "name: help (default X)".
template <class Target>
std::string describe(const frontend::Table<Target>& table) {
  std::string s;
  const Target defaults{};
  for (const auto& r : table) {
    s += "    " + frontend::python_keyword(r.name) + " (" +
         std::string(frontend::python_type(r.kind));
    const std::string def = frontend::format_value(r.get(defaults));
    s += def.empty() ? ", default None" : ", default " + def;
    s += "): " + std::string(r.help) + "\n";
  }
  return s;
}

//! (keyword, kind, default, help, group) for each row: the stubs and tests read it.
template <class Target>
py::list table_rows(const frontend::Table<Target>& table) {
  py::list out;
  const Target defaults{};
  for (const auto& r : table)
    out.append(py::make_tuple(
        frontend::python_keyword(r.name), std::string(frontend::python_type(r.kind)),
        frontend::format_value(r.get(defaults)), std::string(r.help), std::string(r.group)));
  return out;
}

// --- progress ------------------------------------------------------------------------------------

//! A Python callable as a ProgressFn: called with the GIL taken, from whichever thread reports;
//! its first exception is kept and raised when the call returns.
//! The ProgressFn holds only a shared_ptr to the state, so the library may copy it on any
//! thread without touching a Python reference count.
class Progress {
 public:
  explicit Progress(py::object callback) : state_(std::make_shared<State>()) {
    state_->callback = std::move(callback);
  }
  ProgressFn fn() const {
    if (state_->callback.is_none()) return {};
    return [state = state_](double f) {
      py::gil_scoped_acquire gil;
      if (state->error) return;
      try {
        state->callback(f);
      } catch (py::error_already_set& e) {
        state->error = std::make_unique<py::error_already_set>(std::move(e));
      }
    };
  }
  //! Call with the GIL held.
  void raise_if_failed() const {
    if (state_->error) throw std::move(*state_->error);
  }

 private:
  struct State {
    py::object callback;
    std::unique_ptr<py::error_already_set> error;
  };
  std::shared_ptr<State> state_;
};

// --- curvature -----------------------------------------------------------------------------------

struct PyCurvature {
  std::shared_ptr<const CurvatureField> field;
  std::string method;
};

std::shared_ptr<PyCurvature> estimate(const py::handle& surface_or_V, const py::handle& F,
                                      const std::string& method, bool derivatives,
                                      const py::object& progress, const py::dict& options) {
  const auto ps = surface_of(surface_or_V, F);
  frontend::EstimateTarget t;
  given_of(frontend::estimate_options(), options, "estimate").apply(t);
  t.options.method = parse_method(method);
  t.run.derivatives = derivatives;
  Progress pr(progress);
  t.run.progress = pr.fn();
  auto field = std::make_shared<CurvatureField>();
  {
    py::gil_scoped_release release;
    const Surface& s = ps->surface();
    *field = estimate_curvature(s, t.options, t.run, s.is_mesh() ? &ps->topology() : nullptr);
  }
  pr.raise_if_failed();
  return std::make_shared<PyCurvature>(PyCurvature{std::move(field), method});
}

// --- segmentation --------------------------------------------------------------------------------

py::array segment_surface(const py::handle& surface_or_V, const py::handle& F,
                          const py::object& method, const py::object& curvature,
                          const py::object& progress, const py::dict& options) {
  const auto ps = surface_of(surface_or_V, F);
  const Surface& s = ps->surface();
  if (!s.is_mesh() || s.num_faces() == 0)
    throw InputError("segmentation needs a triangle mesh; this is a point cloud");
  segment::SegmentOptions opt;
  given_of(frontend::segment_options(), options, "segment").apply(opt);
  std::shared_ptr<const CurvatureField> field;
  if (!curvature.is_none()) {
    if (!method.is_none()) throw UsageError("curvature and method exclude each other");
    if (!py::isinstance<PyCurvature>(curvature))
      throw py::type_error("segment: curvature must be a curv.Curvature, not " +
                           std::string(py::str(py::type::of(curvature).attr("__name__"))));
    field = curvature.cast<std::shared_ptr<PyCurvature>>()->field;
    if (field->size() != s.num_vertices())
      throw InputError("curvature: " + std::to_string(field->size()) + " vertices, the mesh has " +
                       std::to_string(s.num_vertices()));
  }
  EstimateOptions eo;
  eo.method = parse_method(method.is_none() ? "robust" : method.cast<std::string>());
  Progress pr(progress);
  segment::Segmentation seg;
  {
    py::gil_scoped_release release;
    const MeshTopology& topology = ps->topology();
    if (!field) {
      RunOptions run;
      run.threads = opt.threads;
      field = std::make_shared<CurvatureField>(estimate_curvature(s, eo, run, &topology));
    }
    opt.progress = pr.fn();
    seg = segment::segment_mesh(s, *field, opt, &topology);
  }
  pr.raise_if_failed();
  const auto n = static_cast<py::ssize_t>(seg.input_face_label.size());
  std::vector<std::int32_t> labels(seg.input_face_label.begin(), seg.input_face_label.end());
  return owning(std::move(labels), {n});
}

// --- drawings ------------------------------------------------------------------------------------

//! A camera as the dict each image of a sweep carries: eye, target, up, fov_y_degrees, width,
//! height, near, far, and the 4x4 model_view and projection matrices (as the CLI's sidecar).
py::dict camera_dict(const render::Camera& c) {
  auto vec = [](const Vec3& v) {
    std::vector<double> x{v.x(), v.y(), v.z()};
    return owning(std::move(x), {3});
  };
  auto mat = [](const Eigen::Matrix4d& m) {
    std::vector<double> x(16);
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) x[static_cast<size_t>(4 * r + k)] = m(r, k);
    return owning(std::move(x), {4, 4});
  };
  py::dict d;
  d["eye"] = vec(c.eye);
  d["target"] = vec(c.target);
  d["up"] = vec(c.up);
  d["fov_y_degrees"] = c.fov_y_degrees;
  d["width"] = c.width;
  d["height"] = c.height;
  d["near"] = c.near_plane;
  d["far"] = c.far_plane;
  d["model_view"] = mat(c.view_matrix());
  d["projection"] = mat(c.projection_matrix());
  return d;
}

// One image, or with views= a list of (image, camera dict): one estimate for every view.
py::object render_surface(const py::handle& surface_or_V, const py::handle& F,
                          const std::string& method, const py::object& progress,
                          const py::dict& options) {
  const auto ps = surface_of(surface_or_V, F);
  const Surface& s = ps->surface();
  if (!s.is_mesh() || s.num_faces() == 0) throw InputError("a drawing needs a mesh with faces");
  frontend::RenderRequest req;
  given_of(frontend::render_options(), options, "render").apply(req);
  render::RenderSettings settings = frontend::render_settings(req);
  const bool derivs = frontend::needs_derivatives(settings);
  frontend::check_render_method(method, derivs);
  Progress pr(progress);
  std::vector<render::Image> images;
  std::vector<render::Camera> cameras;
  {
    py::gil_scoped_release release;
    const MeshTopology& topology = ps->topology();
    const frontend::RenderScene scene = frontend::make_scene(s, topology, req);
    const CurvatureField field =
        frontend::drawing_curvature(s, topology, scene, req, method, derivs, pr.fn());
    if (!req.views.empty() && !(settings.lines.feature_size > 0.0))  // once for every view
      settings.lines.feature_size = render::feature_size(field, scene.sphere);
    render::Renderer renderer;
    cameras = scene.cameras;
    for (const render::Camera& camera : cameras)
      images.push_back(
          render::render_lines(renderer, s, scene.normals, field, camera, settings, &topology)
              .draw.image);
  }
  pr.raise_if_failed();
  auto pixels = [](render::Image& image) {
    const py::ssize_t h = image.height, w = image.width;
    return owning(std::move(image.rgba), {h, w, 4});
  };
  if (req.views.empty()) return pixels(images.front());
  py::list out;
  for (size_t i = 0; i < images.size(); ++i)
    out.append(py::make_tuple(pixels(images[i]), camera_dict(cameras[i])));
  return out;
}

// Image.save: the format by the name's extension, as `curv render -o` chooses it (no SVG: the
// image holds pixels, not lines).
void write_image(const std::string& path, const py::array& rgba) {
  const auto format = render::image_format_of(path);
  if (!format)
    throw UsageError("save: " + path + ": unknown image format (the name must end in " +
                     std::string(render::image_extensions()) + ")");
  auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(rgba);
  if (!a || a.ndim() != 3 || a.shape(2) != 4 || a.dtype().kind() != 'u')
    throw UsageError("save: expected an (H, W, 4) uint8 image");
  render::Image image;
  image.height = static_cast<int>(a.shape(0));
  image.width = static_cast<int>(a.shape(1));
  image.rgba.assign(a.data(), a.data() + a.size());
  py::gil_scoped_release release;
  render::write_image(path, image, *format);
}

// --- ground truth --------------------------------------------------------------------------------

struct PyTruth {
  std::shared_ptr<const std::vector<TruthVertex>> truth;
};

struct PyGenerated {
  std::shared_ptr<PySurface> surface;
  std::shared_ptr<PyTruth> truth;
  py::array regions;
};

std::shared_ptr<PyGenerated> generate(const py::dict& options) {
  GenerateOptions opt;
  given_of(frontend::generate_options(), options, "generate").apply(opt);
  GeneratedSurface gen;
  {
    py::gil_scoped_release release;
    gen = generate_surface(opt);
  }
  auto out = std::make_shared<PyGenerated>();
  out->surface = std::make_shared<PySurface>(std::move(gen.mesh));
  out->truth = std::make_shared<PyTruth>(
      PyTruth{std::make_shared<const std::vector<TruthVertex>>(std::move(gen.truth))});
  const auto m = static_cast<py::ssize_t>(gen.face_region.size());
  std::vector<std::int32_t> regions(gen.face_region.begin(), gen.face_region.end());
  out->regions = owning(std::move(regions), {m});
  return out;
}

py::dict evaluate(const py::handle& curvature, const py::handle& truth) {
  if (!py::isinstance<PyCurvature>(curvature))
    throw py::type_error("evaluate: curvature must be a curv.Curvature, not " +
                         std::string(py::str(py::type::of(curvature).attr("__name__"))));
  const PyCurvature& c = curvature.cast<const PyCurvature&>();
  std::shared_ptr<PyTruth> t;
  if (py::isinstance<PyGenerated>(truth))
    t = truth.cast<std::shared_ptr<PyGenerated>>()->truth;
  else if (py::isinstance<PyTruth>(truth))
    t = truth.cast<std::shared_ptr<PyTruth>>();
  else
    throw py::type_error("evaluate: truth must be a curv.Truth or curv.Generated, not " +
                         std::string(py::str(py::type::of(truth).attr("__name__"))));
  const AccuracyStats st = measure_accuracy(*c.field, *t->truth);
  py::dict d;
  d["vertices"] = st.vertices;
  d["failed"] = st.failed;
  d["rms_k1"] = st.rms_k1;
  d["rms_k2"] = st.rms_k2;
  d["rms_mean"] = st.rms_mean;
  d["max_abs_k1"] = st.max_abs_k1;
  d["max_abs_k2"] = st.max_abs_k2;
  d["gross_fraction"] = st.gross_fraction;
  d["normal_error_mean_deg"] = st.normal_error_mean_deg;
  d["normal_error_p99_deg"] = st.normal_error_p99_deg;
  d["direction_error_mean_deg"] = st.direction_error_mean_deg;
  return d;
}

// --- the module ----------------------------------------------------------------------------------

constexpr py::ssize_t kCurvStride = sizeof(VertexCurvature);
constexpr py::ssize_t kTruthStride = sizeof(TruthVertex);

template <class M>
py::array curvature_view(const py::object& self, M VertexCurvature::*member, py::ssize_t cols) {
  const auto& c = self.cast<const PyCurvature&>();
  const auto& v = c.field->vertices;
  const auto n = static_cast<py::ssize_t>(v.size());
  static const VertexCurvature probe{};
  const void* data = v.empty() ? static_cast<const void*>(&(probe.*member))
                               : static_cast<const void*>(&(v.data()->*member));
  if constexpr (std::is_same_v<M, VertexStatus>)
    return view<std::uint8_t>(data, n, cols, kCurvStride, self);
  else  // double, Vec3 or std::array<double, 4>: doubles from the member's address
    return view<double>(data, n, cols, kCurvStride, self);
}

template <class M>
py::array truth_view(const py::object& self, M TruthVertex::*member, py::ssize_t cols) {
  const auto& t = *self.cast<const PyTruth&>().truth;
  const auto n = static_cast<py::ssize_t>(t.size());
  static const TruthVertex probe{};
  const void* data = t.empty() ? static_cast<const void*>(&(probe.*member))
                               : static_cast<const void*>(&(t.data()->*member));
  if constexpr (std::is_same_v<M, bool>) {
    return view<bool>(data, n, cols, kTruthStride, self);
  } else {
    return view<double>(data, n, cols, kTruthStride, self);
  }
}

//! Column `col` of the standard errors (k1: 0, k2: 1), or None.
py::object standard_error(const py::object& self, int col) {
  const auto& f = *self.cast<const PyCurvature&>().field;
  if (f.standard_error.size() != f.vertices.size() || f.vertices.empty()) return py::none();
  return view<float>(f.standard_error.data()->data() + col, f.size(), 0, sizeof(float) * 2, self);
}

void bind(py::module_& m) {
  m.doc() = "curv: robust statistical curvature estimation on discretized surfaces";
  m.attr("__version__") = CURV_VERSION;

  g_curv_error = PyErr_NewExceptionWithDoc("curv.CurvError", "Base of curv's errors.",
                                           PyExc_Exception, nullptr);
  m.attr("CurvError") = py::handle(g_curv_error);
  g_input_error = new_error(m, "InputError", PyExc_ValueError,
                            "A file or array that cannot be used (malformed, NaN, bad indices).");
  g_usage_error = new_error(m, "UsageError", PyExc_ValueError,
                            "An option or combination of options that does not exist.");
  g_output_error = new_error(m, "OutputError", PyExc_OSError, "An output that cannot be written.");
  g_internal_error = new_error(m, "InternalError", PyExc_RuntimeError,
                               "A failure inside curv (please report it).");
  py::register_exception_translator(&translate);

  py::class_<PySurface, std::shared_ptr<PySurface>>(
      m, "Surface", "A triangle mesh or point cloud; its arrays are read-only views.")
      .def_static("from_arrays", &from_arrays, py::arg("V"), py::arg("F") = py::none(),
                  py::arg("N") = py::none(),
                  "A surface from arrays: V (n, 3) numbers; F (m, 3) integers (None: a point "
                  "cloud); N (n, 3) normals or None. Raises InputError for other shapes or "
                  "dtypes, non-finite values or vertex indices out of range.")
      .def_property_readonly(
          "V",
          [](py::object self) {
            const auto& s = self.cast<const PySurface&>().surface();
            return view<double>(s.positions.data(), s.num_vertices(), 3, sizeof(Vec3), self);
          },
          "(n, 3) float64 positions")
      .def_property_readonly(
          "F",
          [](py::object self) {
            const auto& s = self.cast<const PySurface&>().surface();
            static const Face none{};
            return view<int>(s.faces.empty() ? none.data() : s.faces.data()->data(), s.num_faces(),
                             3, sizeof(Face), self);
          },
          "(m, 3) int32 triangles ((0, 3) for a point cloud)")
      .def_property_readonly(
          "N",
          [](py::object self) -> py::object {
            const auto& s = self.cast<const PySurface&>().surface();
            if (!s.has_normals()) return py::none();
            return view<double>(s.normals.data(), s.num_vertices(), 3, sizeof(Vec3), self);
          },
          "(n, 3) float64 normals given by the input, or None")
      .def_property_readonly(
          "face_source",
          [](py::object self) {
            const auto& s = self.cast<const PySurface&>().surface();
            static const int none = 0;
            return view<int>(s.face_source.empty() ? &none : s.face_source.data(), s.num_faces(), 0,
                             sizeof(int), self);
          },
          "(m,) int32: the input polygon of each triangle")
      .def_property_readonly(
          "kind", [](const PySurface& p) { return p.surface().is_mesh() ? "mesh" : "point_cloud"; })
      .def_property_readonly("num_vertices",
                             [](const PySurface& p) { return p.surface().num_vertices(); })
      .def_property_readonly("num_faces",
                             [](const PySurface& p) { return p.surface().num_faces(); })
      .def_property_readonly("input_face_count",
                             [](const PySurface& p) { return p.surface().input_face_count; })
      .def_property_readonly("source", [](const PySurface& p) { return p.surface().source; })
      .def(
          "arrays",
          [](py::object self) {
            const auto& s = self.cast<const PySurface&>().surface();
            return py::make_tuple(self.attr("V"),
                                  s.is_mesh() ? self.attr("F") : py::object(py::none()));
          },
          "(V, F): F is None for a point cloud")
      .def("__repr__", [](const PySurface& p) {
        const auto& s = p.surface();
        std::ostringstream o;
        o << "<curv.Surface " << (s.is_mesh() ? "mesh" : "point cloud") << ", " << s.num_vertices()
          << " vertices";
        if (s.is_mesh()) o << ", " << s.num_faces() << " triangles";
        o << ">";
        return o.str();
      });

  py::class_<PyCurvature, std::shared_ptr<PyCurvature>>(
      m, "Curvature",
      "Per-vertex curvature, as read-only numpy views (no copy). Rows of vertices without an "
      "estimate (ok False) are zero, as the CLI's CSV writes them.")
      .def_property_readonly(
          "k1", [](py::object self) { return curvature_view(self, &VertexCurvature::k1, 0); },
          "(n,) larger principal curvature")
      .def_property_readonly(
          "k2", [](py::object self) { return curvature_view(self, &VertexCurvature::k2, 0); },
          "(n,) smaller principal curvature")
      .def_property_readonly(
          "d1", [](py::object self) { return curvature_view(self, &VertexCurvature::d1, 3); },
          "(n, 3) direction of k1")
      .def_property_readonly(
          "d2", [](py::object self) { return curvature_view(self, &VertexCurvature::d2, 3); },
          "(n, 3) direction of k2")
      .def_property_readonly(
          "normals",
          [](py::object self) { return curvature_view(self, &VertexCurvature::normal, 3); },
          "(n, 3) unit outward normals the estimate was made with")
      .def_property_readonly(
          "derivatives",
          [](py::object self) -> py::object {
            if (!self.cast<const PyCurvature&>().field->has_derivatives) return py::none();
            return curvature_view(self, &VertexCurvature::dcurv, 4);
          },
          "(n, 4) derivative tensor (a, b, c, d), or None unless derivatives=True")
      .def_property_readonly(
          "status",
          [](py::object self) { return curvature_view(self, &VertexCurvature::status, 0); },
          "(n,) uint8 status codes; status_names[code] is the CSV's name")
      .def_property_readonly(
          "confidence",
          [](py::object self) -> py::object {
            const auto& f = *self.cast<const PyCurvature&>().field;
            if (f.standard_error.size() != f.vertices.size() || f.vertices.empty())
              return py::none();
            return view<float>(f.standard_error.data(), f.size(), 2, sizeof(float) * 2, self);
          },
          "(n, 2) float32 standard errors of (k1, k2) (the CSV's se_k1, se_k2), or None where "
          "the method does not estimate them")
      .def_property_readonly(
          "se_k1", [](py::object self) -> py::object { return standard_error(self, 0); },
          "(n,) float32 standard error of k1 (the CSV's se_k1), or None")
      .def_property_readonly(
          "se_k2", [](py::object self) -> py::object { return standard_error(self, 1); },
          "(n,) float32 standard error of k2 (the CSV's se_k2), or None")
      .def_property_readonly(
          "ok",
          [](const PyCurvature& c) {
            py::array_t<bool> out(static_cast<py::ssize_t>(c.field->size()));
            bool* o = out.mutable_data();
            for (const auto& v : c.field->vertices) *o++ = status_has_estimate(v.status);
            return out;
          },
          "(n,) bool: the vertex has an estimate (status ok, not_converged or truncated)")
      .def_property_readonly(
          "mean",
          [](const PyCurvature& c) {
            py::array_t<double> out(static_cast<py::ssize_t>(c.field->size()));
            double* o = out.mutable_data();
            for (const auto& v : c.field->vertices) *o++ = v.mean();
            return out;
          },
          "(n,) mean curvature (k1 + k2) / 2")
      .def_property_readonly(
          "gaussian",
          [](const PyCurvature& c) {
            py::array_t<double> out(static_cast<py::ssize_t>(c.field->size()));
            double* o = out.mutable_data();
            for (const auto& v : c.field->vertices) *o++ = v.gaussian();
            return out;
          },
          "(n,) Gaussian curvature k1 k2")
      .def_property_readonly(
          "status_names",
          [](const PyCurvature& c) {
            py::list out;
            for (const auto& v : c.field->vertices) out.append(std::string(status_name(v.status)));
            return out;
          },
          "the status of each vertex by its CSV name (a list of str)")
      .def_property_readonly("method", [](const PyCurvature& c) { return c.method; })
      .def_property_readonly("has_derivatives",
                             [](const PyCurvature& c) { return c.field->has_derivatives; })
      .def("__len__", [](const PyCurvature& c) { return c.field->size(); });

  py::class_<PyTruth, std::shared_ptr<PyTruth>>(m, "Truth",
                                                "Exact differential geometry at each vertex.")
      .def_property_readonly("k1",
                             [](py::object self) { return truth_view(self, &TruthVertex::k1, 0); })
      .def_property_readonly("k2",
                             [](py::object self) { return truth_view(self, &TruthVertex::k2, 0); })
      .def_property_readonly(
          "normals", [](py::object self) { return truth_view(self, &TruthVertex::normal, 3); })
      .def_property_readonly("d1",
                             [](py::object self) { return truth_view(self, &TruthVertex::d1, 3); })
      .def_property_readonly("d2",
                             [](py::object self) { return truth_view(self, &TruthVertex::d2, 3); })
      .def_property_readonly(
          "derivatives", [](py::object self) { return truth_view(self, &TruthVertex::dcurv, 4); })
      .def_property_readonly(
          "derivatives_valid",
          [](py::object self) { return truth_view(self, &TruthVertex::has_dcurv, 0); })
      .def_property_readonly(
          "interior", [](py::object self) { return truth_view(self, &TruthVertex::interior, 0); })
      .def("__len__", [](const PyTruth& t) { return t.truth->size(); });

  py::class_<PyGenerated, std::shared_ptr<PyGenerated>>(
      m, "Generated", "A tessellated analytic surface and its exact geometry.")
      .def_readonly("surface", &PyGenerated::surface)
      .def_readonly("truth", &PyGenerated::truth)
      .def_readonly("regions", &PyGenerated::regions, "(m,) int32 true piece of each face");

  m.def("_read", &read, py::arg("path"), py::arg("keep_orientation") = false);
  m.def("_estimate", &estimate);
  m.def("_segment", &segment_surface);
  m.def("_render", &render_surface);
  m.def("_write_image", &write_image);
  m.def("_generate", &generate);
  m.def("evaluate", &evaluate, py::arg("curvature"), py::arg("truth"),
        "Accuracy of an estimate against the truth of curv.generate (interior vertices).");
  m.def(
      "methods",
      [] {
        py::list out;
        for (const auto& mi : available_methods()) {
          py::dict d;
          d["name"] = std::string(mi.name);
          d["meshes"] = mi.meshes;
          d["point_clouds"] = mi.point_clouds;
          d["derivatives"] = mi.derivatives;
          d["summary"] = std::string(mi.summary);
          out.append(d);
        }
        return out;
      },
      "The estimators: name, whether they handle meshes / point clouds / derivatives, summary.");
  py::list names;
  for (int i = 0; i < kVertexStatusCount; ++i)
    names.append(std::string(status_name(static_cast<VertexStatus>(i))));
  m.attr("status_names") = names;
  m.attr("_default_method") = std::string(name_of(EstimateOptions{}.method));

  py::dict docs, rows;
  docs["estimate"] = describe(frontend::estimate_options());
  docs["segment"] = describe(frontend::segment_options());
  docs["render"] = describe(frontend::render_options());
  docs["generate"] = describe(frontend::generate_options());
  rows["estimate"] = table_rows(frontend::estimate_options());
  rows["segment"] = table_rows(frontend::segment_options());
  rows["render"] = table_rows(frontend::render_options());
  rows["generate"] = table_rows(frontend::generate_options());
  m.attr("_option_docs") = docs;
  m.attr("_option_rows") = rows;
}

}  // namespace

}  // namespace curv::python

PYBIND11_MODULE(_curv, m) { curv::python::bind(m); }
