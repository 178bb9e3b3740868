#include "curv/surfaces/ground_truth.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/surfaces/analytic.h"
#include "curv/surfaces/random.h"
#include "curv/surfaces/tessellate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

namespace curv {

namespace {

constexpr std::array<std::pair<AnalyticSurface, std::string_view>, 10> kSurfaceNames{{
    {AnalyticSurface::sphere, "sphere"},
    {AnalyticSurface::ellipsoid, "ellipsoid"},
    {AnalyticSurface::torus, "torus"},
    {AnalyticSurface::cylinder, "cylinder"},
    {AnalyticSurface::helicoid, "helicoid"},
    {AnalyticSurface::monkey_saddle, "monkey-saddle"},
    {AnalyticSurface::cylinder_cone, "cylinder-cone"},
    {AnalyticSurface::gaussian_bump, "gaussian-bump"},
    {AnalyticSurface::box, "box"},
    {AnalyticSurface::rounded_box, "rounded-box"},
}};

constexpr std::array<std::pair<Tessellation, std::string_view>, 4> kTessellationNames{{
    {Tessellation::regular, "regular"},
    {Tessellation::irregular, "irregular"},
    {Tessellation::mixed, "mixed"},
    {Tessellation::slivers, "slivers"},
}};

template <typename Table>
std::string joined_names(const Table& table) {
  std::string s;
  for (const auto& [value, name] : table) s += (s.empty() ? "" : ", ") + std::string(name);
  return s;
}

//! Euler characteristic of each surface: closed sphere-like 2, torus 0, open cylinders (annuli) 0,
//! discs 1.
int expected_euler(AnalyticSurface s) {
  switch (s) {
    case AnalyticSurface::sphere:
    case AnalyticSurface::ellipsoid:
    case AnalyticSurface::box:
    case AnalyticSurface::rounded_box: return 2;
    case AnalyticSurface::torus:
    case AnalyticSurface::cylinder:
    case AnalyticSurface::cylinder_cone: return 0;
    default: return 1;
  }
}

bool is_closed(AnalyticSurface s) {
  return s == AnalyticSurface::sphere || s == AnalyticSurface::ellipsoid ||
         s == AnalyticSurface::torus || s == AnalyticSurface::box ||
         s == AnalyticSurface::rounded_box;
}

//! Segmentation truth per face (GeneratedSurface::face_region).
std::vector<int> face_regions(AnalyticSurface s, const detail::ParamMesh& pm, const Surface& mesh) {
  std::vector<int> region(mesh.faces.size(), 0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    if (s == AnalyticSurface::box) {
      region[f] = pm.face_region[f];
    } else if (s == AnalyticSurface::rounded_box) {
      const Vec3 centroid =
          (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
      region[f] = detail::rounded_box_piece(centroid);
    } else if (s == AnalyticSurface::cylinder_cone) {
      // No triangle crosses the crease: a vertex above it puts the face on the cone.
      for (int v : t)
        if (pm.params[v][1] > 0.0) region[f] = 1;
    }
  }
  return region;
}

//! Drops vertices no face uses (a hull may leave out a nearly coplanar point).
void compact(detail::ParamMesh& pm) {
  std::vector<int> remap(pm.params.size(), -1);
  for (const auto& f : pm.faces)
    for (int v : f) remap[v] = 0;
  int next = 0;
  for (std::size_t i = 0; i < remap.size(); ++i)
    if (remap[i] == 0) {
      pm.params[next] = pm.params[i];
      remap[i] = next++;
    }
  pm.params.resize(static_cast<std::size_t>(next));
  for (auto& f : pm.faces)
    for (int& v : f) v = remap[v];
}

//! The tessellation must be an oriented 2-manifold of the surface's topology without degenerate
//! triangles. Too few vertices for the domain can break that: reported as a usage error.
void check_mesh(const Surface& mesh, AnalyticSurface s, Tessellation t, int requested, double h) {
  std::string problem;
  for (const auto& f : mesh.faces) {
    const Vec3& a = mesh.positions[f[0]];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] ||
        (mesh.positions[f[1]] - a).cross(mesh.positions[f[2]] - a).norm() <= 1e-12 * h * h) {
      problem = "a degenerate triangle";
      break;
    }
  }
  std::vector<std::pair<int, int>> directed;
  directed.reserve(mesh.faces.size() * 3);
  for (const auto& f : mesh.faces)
    for (int i = 0; i < 3; ++i) directed.emplace_back(f[i], f[(i + 1) % 3]);
  std::sort(directed.begin(), directed.end());
  if (problem.empty() && std::adjacent_find(directed.begin(), directed.end()) != directed.end())
    problem = "an edge used twice in the same direction";
  if (problem.empty()) {
    const MeshTopology topo(mesh);
    const int euler = mesh.num_vertices() - topo.num_edges() + mesh.num_faces();
    if (topo.num_nonmanifold_vertices() > 0 || topo.num_nonmanifold_edges() > 0)
      problem = "non-manifold elements";
    else if (is_closed(s) && topo.num_boundary_edges() > 0)
      problem = "boundary edges on a closed surface";
    else if (euler != expected_euler(s))
      problem = "Euler characteristic " + std::to_string(euler) + " instead of " +
                std::to_string(expected_euler(s));
  }
  if (!problem.empty())
    throw UsageError("generate_surface: " + std::string(name_of(s)) + " (" +
                     std::string(name_of(t)) + ") with " + std::to_string(requested) +
                     " vertices gives " + problem + "; ask for more vertices");
}

}  // namespace

AnalyticSurface parse_analytic_surface(std::string_view name) {
  for (const auto& [value, n] : kSurfaceNames)
    if (n == name) return value;
  throw UsageError("unknown surface '" + std::string(name) + "' (expected one of " +
                   joined_names(kSurfaceNames) + ")");
}

Tessellation parse_tessellation(std::string_view name) {
  for (const auto& [value, n] : kTessellationNames)
    if (n == name) return value;
  throw UsageError("unknown tessellation '" + std::string(name) + "' (expected one of " +
                   joined_names(kTessellationNames) + ")");
}

std::string_view name_of(AnalyticSurface s) {
  for (const auto& [value, n] : kSurfaceNames)
    if (value == s) return n;
  return "unknown";
}

std::string_view name_of(Tessellation t) {
  for (const auto& [value, n] : kTessellationNames)
    if (value == t) return n;
  return "unknown";
}

GeneratedSurface generate_surface(const GenerateOptions& options) {
  if (options.vertices < 16)
    throw UsageError("generate_surface: at least 16 vertices are needed (asked for " +
                     std::to_string(options.vertices) + ")");
  if (!std::isfinite(options.noise) || options.noise < 0.0)
    throw UsageError("generate_surface: noise must be finite and >= 0");
  if (name_of(options.surface) == "unknown" || name_of(options.tessellation) == "unknown")
    throw UsageError("generate_surface: unknown surface or tessellation value");
  if (options.sliver_fraction && options.tessellation != Tessellation::slivers)
    throw UsageError(
        "generate_surface: a sliver fraction applies to the slivers tessellation "
        "only, not to " +
        std::string(name_of(options.tessellation)));
  const double slivers = options.sliver_fraction.value_or(kDefaultSliverFraction);
  if (!(slivers >= 0.0 && slivers <= 0.5))
    throw UsageError("generate_surface: the sliver fraction must be in [0, 0.5] (asked for " +
                     std::to_string(slivers) + ")");

  const auto model = detail::make_model(options.surface);
  detail::Rng rng(options.seed, detail::RandomStream::tessellation);
  detail::ParamMesh pm = detail::tessellate(*model, options.surface, options.tessellation,
                                            options.vertices, slivers, rng);
  compact(pm);

  GeneratedSurface out;
  out.mesh.kind = SurfaceKind::mesh;
  out.mesh.positions.reserve(pm.params.size());
  for (const auto& q : pm.params) out.mesh.positions.push_back(model->position(q));
  out.mesh.faces = pm.faces;
  set_identity_face_source(out.mesh);
  const double h = mean_edge_length(out.mesh);
  check_mesh(out.mesh, options.surface, options.tessellation, options.vertices, h);
  out.face_region = face_regions(options.surface, pm, out.mesh);

  out.truth.reserve(pm.params.size());
  for (const auto& q : pm.params) {
    const bool near_crease = model->crease_distance(q) < kCreaseMarginEdges * h;
    TruthVertex t = detail::truth_at(*model, q, !near_crease);
    if (near_crease) {
      t.has_dcurv = false;
      t.dcurv = {0, 0, 0, 0};
    }
    t.interior = !near_crease && model->boundary_distance(q) >= kBoundaryMarginEdges * h;
    out.truth.push_back(t);
  }
  if (options.noise > 0.0) add_noise(out.mesh, options.noise, options.seed);
  return out;
}

void add_noise(Surface& mesh, double noise, std::uint64_t seed) {
  if (!std::isfinite(noise) || noise < 0.0)
    throw UsageError("add_noise: noise must be finite and >= 0");
  if (!mesh.is_mesh() || mesh.faces.empty())
    throw UsageError("add_noise: needs a triangle mesh (the noise unit is its median edge length)");
  const double magnitude = noise * median_edge_length(mesh);
  detail::Rng rng(seed, detail::RandomStream::noise);
  for (auto& p : mesh.positions) p += magnitude * rng.unit_direction();
}

}  // namespace curv
