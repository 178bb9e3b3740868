// Tessellations: topology, orientation, vertex counts, boundaries and the interior flag, mesh
// quality of the mixed tessellation, Gauss-Bonnet with the exact curvature, determinism, noise.
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/surfaces/random.h"
#include "surface_test_util.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace curv::test {
namespace {

constexpr int kVertices = 4000;

TEST(Names, RoundTripAndRejectUnknown) {
  for (const auto& c : all_combos()) {
    EXPECT_EQ(parse_analytic_surface(name_of(c.surface)), c.surface);
    EXPECT_EQ(parse_tessellation(name_of(c.tessellation)), c.tessellation);
  }
  EXPECT_EQ(parse_analytic_surface("monkey-saddle"), AnalyticSurface::monkey_saddle);
  EXPECT_EQ(parse_analytic_surface("cylinder-cone"), AnalyticSurface::cylinder_cone);
  EXPECT_EQ(parse_analytic_surface("gaussian-bump"), AnalyticSurface::gaussian_bump);
  EXPECT_THROW(parse_analytic_surface("Torus"), UsageError);
  EXPECT_THROW(parse_analytic_surface("monkey_saddle"), UsageError);
  EXPECT_THROW(parse_tessellation("random"), UsageError);
}

TEST(Generate, RejectsBadOptions) {
  EXPECT_THROW(make(AnalyticSurface::torus, Tessellation::regular, 15), UsageError);
  EXPECT_THROW(make(AnalyticSurface::torus, Tessellation::regular, 1000, -0.1), UsageError);
  EXPECT_THROW(make(AnalyticSurface::torus, Tessellation::regular, 1000, std::nan("")), UsageError);
  EXPECT_THROW(make(AnalyticSurface::torus, Tessellation::mixed, 1000), UsageError);
  EXPECT_THROW(make(AnalyticSurface::cylinder, Tessellation::mixed, 1000), UsageError);
  Surface empty;
  EXPECT_THROW(add_noise(empty, 0.1, 1), UsageError);
}

//! Small counts give a valid mesh or a UsageError, never a broken mesh or a crash (the generator
//! checks manifoldness, orientation, degenerate faces and the Euler characteristic itself).
TEST(Generate, SmallCountsAreValidOrRejected) {
  int built = 0;
  for (const auto& c : all_combos())
    for (int n : {16, 17, 25, 40, 64, 100}) {
      try {
        const auto g = make(c.surface, c.tessellation, n);
        EXPECT_EQ(g.truth.size(), g.mesh.positions.size());
        ++built;
      } catch (const UsageError&) {
      }
    }
  EXPECT_GT(built, 150);  // of 180: only a few tiny random meshes cannot be built
}

TEST(Tessellation, VertexCountWithinFivePercent) {
  for (const auto& c : all_combos())
    for (int n : {1000, 6000}) {
      const auto g = make(c.surface, c.tessellation, n);
      EXPECT_NEAR(g.mesh.num_vertices(), n, 0.05 * n) << label(c);
      if (c.tessellation == Tessellation::irregular || c.tessellation == Tessellation::slivers) {
        EXPECT_EQ(g.mesh.num_vertices(), n) << label(c);
      }
      EXPECT_EQ(g.mesh.face_source.size(), g.mesh.faces.size());
      EXPECT_EQ(g.mesh.input_face_count, g.mesh.num_faces());
    }
}

int expected_euler(AnalyticSurface s) {
  switch (s) {
    case AnalyticSurface::sphere:
    case AnalyticSurface::ellipsoid:
    case AnalyticSurface::box:
    case AnalyticSurface::rounded_box: return 2;
    case AnalyticSurface::torus:
    case AnalyticSurface::cylinder:       // an annulus
    case AnalyticSurface::cylinder_cone:  // an annulus
      return 0;
    default: return 1;  // discs: helicoid strip, monkey saddle, bump
  }
}

TEST(Tessellation, ManifoldWithTheSurfacesEulerCharacteristic) {
  for (const auto& c : all_combos()) {
    const auto g = make(c.surface, c.tessellation, kVertices);
    const MeshTopology topo(g.mesh);
    EXPECT_EQ(g.mesh.num_vertices() - topo.num_edges() + g.mesh.num_faces(),
              expected_euler(c.surface))
        << label(c);
    EXPECT_EQ(topo.num_nonmanifold_edges(), 0) << label(c);
    EXPECT_EQ(topo.num_nonmanifold_vertices(), 0) << label(c);
    EXPECT_EQ(topo.num_unreferenced_vertices(), 0) << label(c);
    EXPECT_EQ(topo.num_degenerate_faces(), 0) << label(c);
    if (is_closed(c.surface))
      EXPECT_EQ(topo.num_boundary_edges(), 0) << label(c);
    else
      EXPECT_GT(topo.num_boundary_edges(), 0) << label(c);
  }
}

//! Consistent winding (each directed edge once) and outward: every face's normal agrees with the
//! exact normal at its three vertices; no zero-area face.
TEST(Tessellation, OutwardConsistentOrientation) {
  for (const auto& c : all_combos()) {
    const auto g = make(c.surface, c.tessellation, kVertices);
    std::vector<std::pair<int, int>> directed;
    double worst = 1.0;
    for (const auto& f : g.mesh.faces) {
      const Vec3 n = face_cross(g.mesh, f);
      ASSERT_GT(n.norm(), 0.0) << label(c);
      for (int v : f) worst = std::min(worst, n.normalized().dot(g.truth[v].normal));
      for (int i = 0; i < 3; ++i) directed.emplace_back(f[i], f[(i + 1) % 3]);
    }
    std::sort(directed.begin(), directed.end());
    EXPECT_EQ(std::adjacent_find(directed.begin(), directed.end()), directed.end()) << label(c);
    EXPECT_GT(worst, 0.0) << label(c) << ": a face normal against the exact normal";
  }
}

//! The domain's boundary is exactly the mesh boundary: boundary vertices lie on the analytic
//! boundary curves (so the parameter domain is covered, not chopped by Delaunay).
TEST(Tessellation, BoundaryVerticesOnTheDomainBoundary) {
  for (const auto& c : all_combos()) {
    if (is_closed(c.surface)) continue;
    const auto g = make(c.surface, c.tessellation, kVertices);
    const MeshTopology topo(g.mesh);
    int count = 0;
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      if (!topo.is_boundary_vertex(v)) continue;
      ++count;
      const Vec3& p = g.mesh.positions[v];
      double off = 0.0;  // distance of the boundary vertex from the analytic boundary
      switch (c.surface) {
        case AnalyticSurface::cylinder: off = std::abs(std::abs(p.z()) - 2.0); break;
        case AnalyticSurface::cylinder_cone:
          off = std::min(std::abs(p.z() + 2.0), std::abs(std::hypot(p.x(), p.y()) - 0.2));
          break;
        case AnalyticSurface::helicoid: {
          const double v_par = p.z() / 0.5;
          off = std::min(std::abs(std::hypot(p.x(), p.y()) - 1.0), std::abs(std::abs(v_par) - kPi));
          break;
        }
        case AnalyticSurface::monkey_saddle: off = std::abs(std::hypot(p.x(), p.y()) - 1.0); break;
        case AnalyticSurface::gaussian_bump:
          off = std::abs(std::max(std::abs(p.x()), std::abs(p.y())) - 1.0);
          break;
        default: break;
      }
      EXPECT_LT(off, 1e-12) << label(c) << " vertex " << v;
      EXPECT_FALSE(g.truth[v].interior) << label(c);
    }
    EXPECT_GT(count, 0) << label(c);
  }
}

//! No interior vertex is within kBoundaryMarginEdges mean edge lengths of a boundary vertex (nor
//! within kCreaseMarginEdges of the crease circle of cylinder-cone, where has_dcurv is false);
//! most vertices are interior. On the cylinder the flag is exactly "2 - |z| >= 3 h".
TEST(Tessellation, InteriorFlagKeepsAwayFromBoundariesAndCrease) {
  for (const auto& c : all_combos()) {
    const auto g = make(c.surface, c.tessellation, kVertices);
    const double h = mean_edge_length(g.mesh);
    const MeshTopology topo(g.mesh);
    std::vector<int> boundary;
    for (int v = 0; v < g.mesh.num_vertices(); ++v)
      if (topo.is_boundary_vertex(v)) boundary.push_back(v);
    int interior = 0;
    double closest = 1e300;  // smallest distance of an interior vertex to a boundary vertex
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      const Vec3& p = g.mesh.positions[v];
      const auto& t = g.truth[v];
      if (c.surface == AnalyticSurface::cylinder_cone) {
        const double to_crease = std::hypot(std::hypot(p.x(), p.y()) - 1.0, p.z());
        if (to_crease < kCreaseMarginEdges * h * (1 - 1e-9)) {
          EXPECT_FALSE(t.interior) << label(c);
          EXPECT_FALSE(t.has_dcurv) << label(c);
        }
        if (!t.has_dcurv) {
          EXPECT_LT(to_crease, kCreaseMarginEdges * h * (1 + 1e-9));
        }
      }
      if (c.surface == AnalyticSurface::cylinder) {
        EXPECT_EQ(t.interior, 2.0 - std::abs(p.z()) >= kBoundaryMarginEdges * h) << p.z();
      }
      if (c.surface == AnalyticSurface::box) {  // distance to the nearest edge of the box
        const Vec3 gap = Vec3(1.0, 0.75, 0.5) - p.cwiseAbs();
        std::array<double, 3> sorted{gap.x(), gap.y(), gap.z()};
        std::sort(sorted.begin(), sorted.end());  // sorted[0] = 0 on a side
        EXPECT_EQ(t.interior, sorted[1] >= kCreaseMarginEdges * h) << label(c);
        EXPECT_EQ(t.has_dcurv, t.interior) << label(c);
      }
      if (!t.interior) continue;
      ++interior;
      for (int b : boundary) closest = std::min(closest, (g.mesh.positions[b] - p).norm());
    }
    if (c.surface == AnalyticSurface::box || c.surface == AnalyticSurface::rounded_box) {
      // Closed, but the box's edges are creases and the rounded box's seams curvature jumps.
      EXPECT_GT(interior, g.mesh.num_vertices() / 3) << label(c);
      EXPECT_LT(interior, g.mesh.num_vertices()) << label(c);
    } else if (is_closed(c.surface)) {
      EXPECT_EQ(interior, g.mesh.num_vertices()) << label(c);
    } else {
      EXPECT_GE(closest, kBoundaryMarginEdges * h * (1 - 1e-9)) << label(c);
      EXPECT_GT(interior, g.mesh.num_vertices() / 2) << label(c);
      std::printf("[ measure  ] %-22s interior %5d of %5d, closest to boundary %.2f h\n",
                  label(c).c_str(), interior, g.mesh.num_vertices(), closest / h);
    }
  }
}

//! The mixed tessellation has bad-aspect triangles (longest edge / shortest altitude > 10); the
//! regular one of the same surface does not.
TEST(Tessellation, MixedHasBadAspectTriangles) {
  for (auto s :
       {AnalyticSurface::monkey_saddle, AnalyticSurface::sphere, AnalyticSurface::ellipsoid}) {
    double worst[2] = {0, 0};
    int t = 0;
    for (auto tess : {Tessellation::mixed, Tessellation::regular}) {
      const auto g = make(s, tess, kVertices);
      for (const auto& f : g.mesh.faces) worst[t] = std::max(worst[t], aspect_ratio(g.mesh, f));
      ++t;
    }
    EXPECT_GT(worst[0], 10.0) << name_of(s);
    EXPECT_LT(worst[1], 10.0) << name_of(s);
    std::printf("[ measure  ] %-14s max aspect ratio: mixed %.1f, regular %.1f\n",
                std::string(name_of(s)).c_str(), worst[0], worst[1]);
  }
}

//! Gauss-Bonnet with the exact K and barycentric vertex areas: sum K A = 2 pi chi (sphere and
//! ellipsoid 4 pi, torus 0) up to the O(h^2) quadrature error of the piecewise-flat areas.
TEST(Tessellation, GaussBonnetWithExactCurvature) {
  constexpr double kRelative = 5e-3;  // of the total |K| A, at 4000 vertices
  for (const auto& c : all_combos()) {
    // The box's curvature is concentrated on its corners and the rounded box's K jumps on its
    // seams (an O(h) quadrature error): RegionsOfTheBoxes checks their total curvature.
    if (!is_closed(c.surface) || c.surface == AnalyticSurface::box ||
        c.surface == AnalyticSurface::rounded_box)
      continue;
    const auto g = make(c.surface, c.tessellation, kVertices);
    const auto area = vertex_areas(g.mesh);
    double total = 0.0, total_abs = 0.0;
    for (int v = 0; v < g.mesh.num_vertices(); ++v) {
      total += g.truth[v].k1 * g.truth[v].k2 * area[v];
      total_abs += std::abs(g.truth[v].k1 * g.truth[v].k2) * area[v];
    }
    const double expected = 2.0 * kPi * expected_euler(c.surface);
    EXPECT_NEAR(total, expected, kRelative * total_abs) << label(c);
    std::printf("[ measure  ] %-20s sum K A = %.6f (2 pi chi = %.6f), |error| / sum |K| A = %.1e\n",
                label(c).c_str(), total, expected, std::abs(total - expected) / total_abs);
  }
}

//! face_region: one region on one-piece surfaces, cylinder 0 / cone 1 split at the crease.
TEST(Regions, SmoothSurfaces) {
  for (const auto& c : all_combos()) {
    if (c.surface == AnalyticSurface::box || c.surface == AnalyticSurface::rounded_box) continue;
    const auto g = make(c.surface, c.tessellation, 2000);
    ASSERT_EQ(g.face_region.size(), g.mesh.faces.size()) << label(c);
    int cone = 0;
    for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) {
      if (c.surface != AnalyticSurface::cylinder_cone) {
        ASSERT_EQ(g.face_region[f], 0) << label(c);
        continue;
      }
      ASSERT_TRUE(g.face_region[f] == 0 || g.face_region[f] == 1);
      cone += g.face_region[f];
      for (int v : g.mesh.faces[f]) {
        if (g.face_region[f] == 1) {
          ASSERT_GE(g.mesh.positions[v].z(), 0.0) << label(c);
        } else {
          ASSERT_LE(g.mesh.positions[v].z(), 0.0) << label(c);
        }
      }
    }
    if (c.surface == AnalyticSurface::cylinder_cone) {
      EXPECT_GT(cone, 0);
    }
  }
}

//! Faces of one region form one edge-connected patch.
bool regions_connected(const Surface& m, const std::vector<int>& region, int count) {
  std::vector<int> parent(m.faces.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<std::array<int, 3>> edges;  // (v0, v1, face)
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = m.faces[f][i], b = m.faces[f][(i + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f)});
    }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i + 1 < edges.size(); ++i)
    if (edges[i][0] == edges[i + 1][0] && edges[i][1] == edges[i + 1][1] &&
        region[edges[i][2]] == region[edges[i + 1][2]])
      parent[find(edges[i][2])] = find(edges[i + 1][2]);
  std::vector<int> root(static_cast<std::size_t>(count), -1);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    int& r = root[region[f]];
    if (r < 0) r = find(static_cast<int>(f));
    if (find(static_cast<int>(f)) != r) return false;
  }
  return true;
}

//! Piece of the rounded box (half extents (1, 0.75, 0.5), radius 0.25) a point near it lies on,
//! by the documented layout of GeneratedSurface::face_region.
int rounded_piece(const Vec3& p) {
  const Vec3 inner = Vec3(1.0, 0.75, 0.5) - Vec3::Constant(0.25);
  std::vector<int> out, in;
  for (int i = 0; i < 3; ++i) (std::abs(p[i]) > inner[i] ? out : in).push_back(i);
  if (out.size() == 1) return 2 * out[0] + (p[out[0]] < 0 ? 1 : 0);
  if (out.size() == 2) return 6 + 4 * in[0] + 2 * (p[out[0]] > 0) + (p[out[1]] > 0);
  return 18 + 4 * (p.x() > 0) + 2 * (p.y() > 0) + (p.z() > 0);
}

//! Box: the region of a face is the side all its vertices lie on, region areas are the sides'.
//! Rounded box: 26 connected regions whose areas are those of the flat sides (4 (A - r)(B - r)),
//! quarter cylinders (pi r / 2 x 2 (A - r)) and sphere octants (pi r^2 / 2), up to the faces
//! straddling seams; the octants' total curvature is 4 pi (Gauss-Bonnet).
TEST(Regions, BoxAndRoundedBox) {
  const Vec3 half(1.0, 0.75, 0.5);
  const double r = 0.25;
  const Vec3 inner = half - Vec3::Constant(r);
  constexpr double kSeamTolerance = 0.05;  // relative area of faces straddling seams, at 8k
  for (auto tess : {Tessellation::regular, Tessellation::irregular}) {
    const auto box = make(AnalyticSurface::box, tess, 8000);
    ASSERT_EQ(box.face_region.size(), box.mesh.faces.size());
    std::array<double, 6> side_area{};
    for (std::size_t f = 0; f < box.mesh.faces.size(); ++f) {
      const int id = box.face_region[f];
      ASSERT_TRUE(id >= 0 && id < 6);
      const int axis = id / 2;
      const double sign = id % 2 ? -1.0 : 1.0;
      for (int v : box.mesh.faces[f]) ASSERT_EQ(box.mesh.positions[v][axis], sign * half[axis]);
      side_area[id] += face_cross(box.mesh, box.mesh.faces[f]).norm() / 2;
    }
    for (int id = 0; id < 6; ++id) {
      const int a = id / 2;
      EXPECT_NEAR(side_area[id], 4 * half[(a + 1) % 3] * half[(a + 2) % 3], 1e-12) << id;
    }
    EXPECT_TRUE(regions_connected(box.mesh, box.face_region, 6));

    const auto rb = make(AnalyticSurface::rounded_box, tess, 8000);
    ASSERT_EQ(rb.face_region.size(), rb.mesh.faces.size());
    std::array<double, 26> area{};
    for (std::size_t f = 0; f < rb.mesh.faces.size(); ++f) {
      ASSERT_TRUE(rb.face_region[f] >= 0 && rb.face_region[f] < 26);
      // No triangle crosses a seam: each vertex, nudged into the triangle, is on its piece.
      const Face& t = rb.mesh.faces[f];
      const Vec3 centroid =
          (rb.mesh.positions[t[0]] + rb.mesh.positions[t[1]] + rb.mesh.positions[t[2]]) / 3;
      ASSERT_EQ(rounded_piece(centroid), rb.face_region[f]) << name_of(tess);
      for (int v : t)
        ASSERT_EQ(rounded_piece(rb.mesh.positions[v] + 1e-6 * (centroid - rb.mesh.positions[v])),
                  rb.face_region[f])
            << name_of(tess) << " face " << f;
      area[rb.face_region[f]] += face_cross(rb.mesh, rb.mesh.faces[f]).norm() / 2;
    }
    double octants = 0.0;
    for (int id = 0; id < 26; ++id) {
      double exact = 0.0;
      if (id < 6) {
        const int a = id / 2;
        exact = 4 * inner[(a + 1) % 3] * inner[(a + 2) % 3];
      } else if (id < 18) {
        exact = kPi * r / 2 * 2 * inner[(id - 6) / 4];
      } else {
        exact = kPi * r * r / 2;
        octants += area[id];
      }
      EXPECT_NEAR(area[id], exact, kSeamTolerance * exact) << name_of(tess) << " region " << id;
    }
    EXPECT_NEAR(octants / (r * r), 4 * kPi, kSeamTolerance * 4 * kPi) << name_of(tess);
    EXPECT_TRUE(regions_connected(rb.mesh, rb.face_region, 26)) << name_of(tess);
    std::printf("[ measure  ] rounded-box/%s: total K of the octant regions %.4f (4 pi = %.4f)\n",
                std::string(name_of(tess)).c_str(), octants / (r * r), 4 * kPi);
  }
}

//! The random generator matches the published reference outputs (splitmix64 seeded with 1234567;
//! xoshiro256** from the state {1, 2, 3, 4}), so the streams are the same on every platform.
TEST(Random, MatchesReferenceVectors) {
  std::uint64_t state = 1234567;
  const std::uint64_t sm[5] = {6457827717110365317ULL, 3203168211198807973ULL,
                               9817491932198370423ULL, 4593380528125082431ULL,
                               16408922859458223821ULL};
  for (auto expected : sm) EXPECT_EQ(detail::splitmix64(state), expected);
  detail::Rng rng(std::array<std::uint64_t, 4>{1, 2, 3, 4});
  const std::uint64_t xo[10] = {11520ULL,
                                0ULL,
                                1509978240ULL,
                                1215971899390074240ULL,
                                1216172134540287360ULL,
                                607988272756665600ULL,
                                16172922978634559625ULL,
                                8476171486693032832ULL,
                                10595114339597558777ULL,
                                2904607092377533576ULL};
  for (auto expected : xo) EXPECT_EQ(rng.next(), expected);
}

//! Uniform unit directions: unit length, mean ~ 0, second moments ~ I / 3.
TEST(Random, UnitDirectionsAreUniform) {
  detail::Rng rng(7, detail::RandomStream::noise);
  constexpr int kSamples = 200000;
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 d = rng.unit_direction();
    ASSERT_NEAR(d.norm(), 1.0, 1e-15);
    mean += d / kSamples;
    second += d * d.transpose() / kSamples;
  }
  const double sigma = 1.0 / std::sqrt(3.0 * kSamples);  // std of a mean component
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 5 * sigma);
  EXPECT_LT((second - Eigen::Matrix3d::Identity() / 3.0).cwiseAbs().maxCoeff(), 0.005);
}

bool same_positions(const Surface& a, const Surface& b) {
  if (a.positions.size() != b.positions.size()) return false;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    if (a.positions[i] != b.positions[i]) return false;
  return true;
}

TEST(Generate, DeterministicForTheSeed) {
  for (const auto& c : all_combos()) {
    const auto a = make(c.surface, c.tessellation, 2000, 0.1, 5);
    const auto b = make(c.surface, c.tessellation, 2000, 0.1, 5);
    const auto other = make(c.surface, c.tessellation, 2000, 0.1, 6);
    EXPECT_TRUE(same_positions(a.mesh, b.mesh)) << label(c);
    EXPECT_EQ(a.mesh.faces, b.mesh.faces) << label(c);
    for (std::size_t i = 0; i < a.truth.size(); ++i) {
      ASSERT_EQ(a.truth[i].k1, b.truth[i].k1);
      ASSERT_EQ(a.truth[i].dcurv, b.truth[i].dcurv);
    }
    EXPECT_FALSE(same_positions(a.mesh, other.mesh)) << label(c);
    if (c.tessellation == Tessellation::irregular || c.tessellation == Tessellation::slivers) {
      // A different seed gives different sample points, not only different noise.
      const auto clean5 = make(c.surface, c.tessellation, 2000, 0.0, 5);
      const auto clean6 = make(c.surface, c.tessellation, 2000, 0.0, 6);
      EXPECT_FALSE(same_positions(clean5.mesh, clean6.mesh)) << label(c);
    }
  }
}

//! Noise moves every vertex by exactly p x median edge length (of the clean mesh), leaves faces
//! and truth unchanged, and equals add_noise applied to the clean mesh with the same seed.
TEST(Generate, NoiseMagnitudeIsPTimesMedianEdge) {
  for (auto c : {Combo{AnalyticSurface::torus, Tessellation::irregular},
                 Combo{AnalyticSurface::helicoid, Tessellation::slivers},
                 Combo{AnalyticSurface::monkey_saddle, Tessellation::mixed},
                 Combo{AnalyticSurface::sphere, Tessellation::regular}}) {
    const double p = 0.25;
    const auto clean = make(c.surface, c.tessellation, kVertices, 0.0, 3);
    const auto noisy = make(c.surface, c.tessellation, kVertices, p, 3);
    const double expected = p * median_edge_length(clean.mesh);
    ASSERT_GT(expected, 0.0);
    ASSERT_EQ(clean.mesh.faces, noisy.mesh.faces);
    Vec3 mean = Vec3::Zero();
    for (int v = 0; v < clean.mesh.num_vertices(); ++v) {
      const Vec3 d = noisy.mesh.positions[v] - clean.mesh.positions[v];
      ASSERT_NEAR(d.norm(), expected, 1e-12 * (1 + clean.mesh.positions[v].norm())) << label(c);
      mean += d / expected / clean.mesh.num_vertices();
      ASSERT_EQ(noisy.truth[v].k1, clean.truth[v].k1);
      ASSERT_EQ(noisy.truth[v].normal, clean.truth[v].normal);
      ASSERT_EQ(noisy.truth[v].interior, clean.truth[v].interior);
    }
    EXPECT_LT(mean.norm(), 5.0 / std::sqrt(clean.mesh.num_vertices())) << "isotropic directions";
    Surface again = clean.mesh;
    add_noise(again, p, 3);
    EXPECT_TRUE(same_positions(again, noisy.mesh)) << label(c);
  }
}

}  // namespace
}  // namespace curv::test
