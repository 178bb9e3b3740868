#include "curv/surfaces/cad_shapes.h"

#include "curv/core/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace curv {

namespace {

//! Grid coordinates along one axis of the outer box [-e, e]: fillet strips of width r at both ends
//! (nodes r tan(theta) with theta evenly spaced, so the mapped arc is evenly divided), the middle
//! [-(e - r), e - r] evenly divided with about `spacing`.
std::vector<double> axis_nodes(double e, double r, double spacing) {
  std::vector<double> x;
  const double inner = e - r;
  const int nm = std::max(1, static_cast<int>(std::lround(2.0 * inner / spacing)));
  int nr = 0;
  if (r > 0.0)
    nr = std::max(2, static_cast<int>(std::lround(0.5 * std::numbers::pi * r / spacing / 2.0)));
  // Left strip, from -e up to (excluding) -inner.
  for (int k = nr; k >= 1; --k) {
    const double t = k == nr ? r : r * std::tan(0.25 * std::numbers::pi * k / nr);
    x.push_back(-inner - t);
  }
  for (int i = 0; i <= nm; ++i) x.push_back(i == nm ? inner : -inner + 2.0 * inner * i / nm);
  for (int k = 1; k <= nr; ++k) {
    const double t = k == nr ? r : r * std::tan(0.25 * std::numbers::pi * k / nr);
    x.push_back(inner + t);
  }
  return x;
}

const char* axis_name(int a) { return a == 0 ? "x" : (a == 1 ? "y" : "z"); }
const char* sign_name(bool positive) { return positive ? "+" : "-"; }

}  // namespace

LabeledSurface make_box(const BoxOptions& options) {
  const Vec3 e = options.half_extents;
  const double r = options.fillet_radius;
  const double h = options.spacing;
  if (!e.allFinite() || e.minCoeff() <= 0.0)
    throw UsageError("make_box: half extents must be finite and positive");
  if (!std::isfinite(r) || r < 0.0 || r >= e.minCoeff())
    throw UsageError(
        "make_box: fillet radius must be finite, >= 0 and below the smallest half extent");
  if (!std::isfinite(h) || h <= 0.0)
    throw UsageError("make_box: spacing must be finite and positive");

  std::array<std::vector<double>, 3> nodes;
  for (int a = 0; a < 3; ++a) nodes[a] = axis_nodes(e[a], r, h);
  const std::array<long, 3> n{static_cast<long>(nodes[0].size()),
                              static_cast<long>(nodes[1].size()),
                              static_cast<long>(nodes[2].size())};
  const double cells = 2.0 * (static_cast<double>(n[0] - 1) * static_cast<double>(n[1] - 1) +
                              static_cast<double>(n[1] - 1) * static_cast<double>(n[2] - 1) +
                              static_cast<double>(n[0] - 1) * static_cast<double>(n[2] - 1));
  if (2.0 * cells > 2e7)
    throw UsageError("make_box: spacing too small (more than 20 million triangles)");

  LabeledSurface out;
  Surface& mesh = out.mesh;
  mesh.kind = SurfaceKind::mesh;

  // Regions: faces, fillets (by the axis they run along and the signs on the other two), corners.
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s)
      out.regions.push_back({RegionKind::plane, 0.0, 0.0, true,
                             std::string("face ") + sign_name(s == 1) + axis_name(a)});
  if (r > 0.0) {
    for (int w = 0; w < 3; ++w)
      for (int combo = 0; combo < 4; ++combo) {
        const int a1 = (w + 1) % 3, a2 = (w + 2) % 3;
        out.regions.push_back({RegionKind::cylinder, 1.0 / r, 0.0, true,
                               std::string("fillet ") + axis_name(a1) + sign_name(combo & 1) +
                                   axis_name(a2) + sign_name(combo & 2)});
      }
    for (int bits = 0; bits < 8; ++bits)
      out.regions.push_back({RegionKind::sphere, 1.0 / r, 1.0 / r, true,
                             std::string("corner ") + sign_name(bits & 1) + "x" +
                                 sign_name(bits & 2) + "y" + sign_name(bits & 4) + "z"});
  }
  auto fillet_id = [](int w, int other1, bool positive1, bool positive2) {
    // other1 is (w + 1) % 3 or (w + 2) % 3; combo bit 1 is the sign on (w + 1) % 3.
    const int a1 = (w + 1) % 3;
    const bool s1 = other1 == a1 ? positive1 : positive2;
    const bool s2 = other1 == a1 ? positive2 : positive1;
    return 6 + 4 * w + (s1 ? 1 : 0) + (s2 ? 2 : 0);
  };

  // Lattice node -> vertex index (only surface nodes get one).
  std::vector<int> vid(static_cast<std::size_t>(n[0] * n[1] * n[2]), -1);
  auto vertex = [&](const std::array<long, 3>& ijk) {
    int& id = vid[static_cast<std::size_t>(ijk[0] + n[0] * (ijk[1] + n[1] * ijk[2]))];
    if (id < 0) {
      const Vec3 q(nodes[0][ijk[0]], nodes[1][ijk[1]], nodes[2][ijk[2]]);
      Vec3 p = q;
      if (r > 0.0) {
        Vec3 c;
        for (int a = 0; a < 3; ++a) c[a] = std::clamp(q[a], -(e[a] - r), e[a] - r);
        p = c + r * (q - c).normalized();
      }
      id = static_cast<int>(mesh.positions.size());
      mesh.positions.push_back(p);
    }
    return id;
  };

  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // u x v = +axis
      const long fixed = side == 1 ? n[axis] - 1 : 0;
      for (long b = 0; b + 1 < n[v]; ++b)
        for (long a = 0; a + 1 < n[u]; ++a) {
          auto node = [&](long da, long db) {
            std::array<long, 3> ijk{};
            ijk[axis] = fixed;
            ijk[u] = a + da;
            ijk[v] = b + db;
            return vertex(ijk);
          };
          const int c00 = node(0, 0), c10 = node(1, 0), c11 = node(1, 1), c01 = node(0, 1);
          // Region of the cell from its centre.
          const double cu = 0.5 * (nodes[u][a] + nodes[u][a + 1]);
          const double cv = 0.5 * (nodes[v][b] + nodes[v][b + 1]);
          const bool out_u = r > 0.0 && std::abs(cu) > e[u] - r;
          const bool out_v = r > 0.0 && std::abs(cv) > e[v] - r;
          int region;
          if (!out_u && !out_v) {
            region = 2 * axis + side;
          } else if (out_u && out_v) {
            std::array<bool, 3> pos{};
            pos[axis] = side == 1;
            pos[u] = cu > 0.0;
            pos[v] = cv > 0.0;
            region = 18 + (pos[0] ? 1 : 0) + (pos[1] ? 2 : 0) + (pos[2] ? 4 : 0);
          } else if (out_u) {
            region = fillet_id(v, axis, side == 1, cu > 0.0);
          } else {
            region = fillet_id(u, axis, side == 1, cv > 0.0);
          }
          std::array<Face, 2> tris;
          if ((a + b) % 2 == 0) {
            tris = {Face{c00, c10, c11}, Face{c00, c11, c01}};
          } else {
            tris = {Face{c00, c10, c01}, Face{c10, c11, c01}};
          }
          for (Face f : tris) {
            if (side == 0) std::swap(f[1], f[2]);  // the -axis side is seen from -axis
            mesh.faces.push_back(f);
            out.face_region.push_back(region);
          }
        }
    }
  set_identity_face_source(mesh);
  return out;
}

LabeledSurface cylinder_cone_regions(const GeneratedSurface& surface) {
  const Surface& mesh = surface.mesh;
  if (!mesh.is_mesh() || surface.truth.size() != mesh.positions.size())
    throw UsageError("cylinder_cone_regions: the truth does not match the mesh");
  const double cone_nz = std::sqrt(0.5);
  std::vector<unsigned char> on_cone(mesh.positions.size(), 0);
  for (std::size_t i = 0; i < surface.truth.size(); ++i) {
    const double nz = surface.truth[i].normal.z();
    if (std::abs(nz) < 1e-9) continue;
    if (std::abs(nz - cone_nz) < 1e-9) {
      on_cone[i] = 1;
      continue;
    }
    throw UsageError("cylinder_cone_regions: not a cylinder-cone (vertex " + std::to_string(i) +
                     " has a truth normal neither horizontal nor at 45 degrees)");
  }
  LabeledSurface out;
  out.mesh = mesh;
  out.regions = {{RegionKind::cylinder, 1.0, 0.0, true, "cylinder"},
                 {RegionKind::cone, 0.0, 0.0, false, "cone"}};
  out.face_region.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces)
    out.face_region.push_back(on_cone[f[0]] || on_cone[f[1]] || on_cone[f[2]] ? 1 : 0);
  return out;
}

}  // namespace curv
