// The pieces of the segmentation library: CAD shapes with region truth, sharp edges, K-means,
// the palette.
#include "segment/segment_test_util.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/segment/kmeans.h"
#include "curv/segment/palette.h"
#include "curv/segment/sharp_edges.h"
#include "curv/surfaces/cad_shapes.h"
#include "curv/surfaces/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

namespace curv::test {
namespace {

double mesh_area(const Surface& m) {
  double a = 0.0;
  for (const Face& f : m.faces)
    a +=
        0.5 *
        (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]).norm();
  return a;
}

// --- CAD shapes --------------------------------------------------------------------------------

TEST(CadShapes, BoxIsAClosedManifoldWithSixFaces) {
  BoxOptions bo;
  bo.spacing = 0.1;
  const LabeledSurface s = make_box(bo);
  const MeshTopology topo(s.mesh);
  EXPECT_EQ(topo.num_boundary_edges(), 0);
  EXPECT_EQ(topo.num_nonmanifold_edges(), 0);
  EXPECT_EQ(topo.num_nonmanifold_vertices(), 0);
  EXPECT_EQ(s.mesh.num_vertices() - topo.num_edges() + s.mesh.num_faces(), 2);  // sphere-like
  ASSERT_EQ(s.regions.size(), 6u);
  EXPECT_EQ(count_labels(s.face_region), 6);
  const Vec3 e = bo.half_extents;
  EXPECT_NEAR(mesh_area(s.mesh), 8.0 * (e.x() * e.y() + e.y() * e.z() + e.x() * e.z()), 1e-12);
  // Every face of region "face +z" lies in the plane z = +c, outward normal +z.
  for (std::size_t f = 0; f < s.mesh.faces.size(); ++f) {
    if (s.regions[s.face_region[f]].name != "face +z") continue;
    const Face& fv = s.mesh.faces[f];
    const Vec3 n = (s.mesh.positions[fv[1]] - s.mesh.positions[fv[0]])
                       .cross(s.mesh.positions[fv[2]] - s.mesh.positions[fv[0]]);
    EXPECT_GT(n.z(), 0.0);
    for (int v : fv) EXPECT_DOUBLE_EQ(s.mesh.positions[v].z(), e.z());
  }
}

TEST(CadShapes, RoundedBoxRegionsAreExact) {
  BoxOptions bo;
  bo.fillet_radius = 0.2;
  bo.spacing = 0.05;
  const LabeledSurface s = make_box(bo);
  const MeshTopology topo(s.mesh);
  EXPECT_EQ(topo.num_boundary_edges(), 0);
  EXPECT_EQ(topo.num_nonmanifold_edges(), 0);
  EXPECT_EQ(s.mesh.num_vertices() - topo.num_edges() + s.mesh.num_faces(), 2);
  ASSERT_EQ(s.regions.size(), 26u);
  EXPECT_EQ(count_labels(s.face_region), 26);
  const double r = bo.fillet_radius;
  const Vec3 c = bo.half_extents - Vec3::Constant(r);
  // Every vertex of a face lies on its region's surface: the plane, the fillet cylinder, the
  // corner sphere (centres on the inner box).
  for (std::size_t f = 0; f < s.mesh.faces.size(); ++f) {
    const RegionTruth& t = s.regions[s.face_region[f]];
    for (int v : s.mesh.faces[f]) {
      const Vec3& p = s.mesh.positions[v];
      Vec3 q;
      for (int a = 0; a < 3; ++a) q[a] = std::clamp(p[a], -c[a], c[a]);
      const int outside = (std::abs(p.x()) > c.x() + 1e-12) + (std::abs(p.y()) > c.y() + 1e-12) +
                          (std::abs(p.z()) > c.z() + 1e-12);
      EXPECT_NEAR((p - q).norm(), r, 1e-12);
      if (t.kind == RegionKind::plane) {
        EXPECT_LE(outside, 1);
      }
      if (t.kind == RegionKind::sphere) {
        EXPECT_GE(outside, 1);
      }
    }
    if (t.kind == RegionKind::cylinder) {
      EXPECT_DOUBLE_EQ(t.k1, 1.0 / r);
    }
    if (t.kind == RegionKind::sphere) {
      EXPECT_DOUBLE_EQ(t.k2, 1.0 / r);
    }
  }
  // Area: flats + quarter cylinders + one whole sphere, less the chord error (second order).
  const double exact = 8.0 * (c.x() * c.y() + c.y() * c.z() + c.x() * c.z()) +
                       4.0 * std::numbers::pi * r * (c.x() + c.y() + c.z()) +
                       4.0 * std::numbers::pi * r * r;
  EXPECT_NEAR(mesh_area(s.mesh), exact, 0.01 * exact);
  EXPECT_LT(mesh_area(s.mesh), exact);
}

TEST(CadShapes, CylinderConeTruth) {
  GenerateOptions go;
  go.surface = AnalyticSurface::cylinder_cone;
  go.vertices = 3000;
  for (Tessellation t : {Tessellation::regular, Tessellation::irregular}) {
    go.tessellation = t;
    const GeneratedSurface g = generate_surface(go);
    const LabeledSurface s = cylinder_cone_regions(g);
    ASSERT_EQ(s.regions.size(), 2u);
    EXPECT_EQ(count_labels(s.face_region), 2);
    for (std::size_t f = 0; f < s.mesh.faces.size(); ++f) {
      double zmax = -1e9, zmin = 1e9;
      for (int v : s.mesh.faces[f]) {
        zmax = std::max(zmax, s.mesh.positions[v].z());
        zmin = std::min(zmin, s.mesh.positions[v].z());
      }
      if (s.face_region[f] == 0) {
        EXPECT_LE(zmax, 1e-12);  // cylinder: z <= 0
      } else {
        EXPECT_GE(zmin, -1e-12);  // cone: z >= 0
      }
    }
  }
  GenerateOptions torus;
  torus.surface = AnalyticSurface::torus;
  torus.vertices = 500;
  EXPECT_THROW(cylinder_cone_regions(generate_surface(torus)), UsageError);
}

TEST(CadShapes, BadOptionsThrow) {
  BoxOptions bo;
  bo.fillet_radius = 0.6;  // = smallest half extent
  EXPECT_THROW(make_box(bo), UsageError);
  bo.fillet_radius = 0.0;
  bo.spacing = 0.0;
  EXPECT_THROW(make_box(bo), UsageError);
  bo.spacing = 1e-4;
  EXPECT_THROW(make_box(bo), UsageError);  // too many triangles
}

// --- sharp edges -------------------------------------------------------------------------------

TEST(SharpEdges, BoxEdgesExactly) {
  BoxOptions bo;
  bo.spacing = 0.05;
  LabeledSurface s = make_box(bo);
  for (double noise : {0.0, 0.05}) {
    if (noise > 0) add_noise(s.mesh, noise, 3);
    const MeshTopology topo(s.mesh);
    const auto sharp = segment::detect_sharp_edges(s.mesh, topo);
    for (int e = 0; e < topo.num_edges(); ++e) {
      const Edge& ed = topo.edges()[e];
      const bool on_box_edge = s.face_region[ed.f0] / 2 != s.face_region[ed.f1] / 2;
      EXPECT_EQ(sharp[e] != 0, on_box_edge) << "edge " << e << " noise " << noise;
    }
  }
}

TEST(SharpEdges, RoundedBoxHasNoneAndBoundariesAlwaysAre) {
  BoxOptions bo;
  bo.fillet_radius = 0.2;
  bo.spacing = 0.05;
  const LabeledSurface s = make_box(bo);
  const MeshTopology topo(s.mesh);
  const auto sharp = segment::detect_sharp_edges(s.mesh, topo);
  EXPECT_EQ(std::count(sharp.begin(), sharp.end(), 1), 0);
  GenerateOptions go;
  go.surface = AnalyticSurface::cylinder;
  go.vertices = 1000;
  const Surface cyl = generate_surface(go).mesh;
  const MeshTopology ct(cyl);
  segment::SharpEdgeOptions off;
  off.angle_degrees = 180.0;
  const auto cs = segment::detect_sharp_edges(cyl, ct, off);
  EXPECT_EQ(std::count(cs.begin(), cs.end(), 1), ct.num_boundary_edges());
  EXPECT_GT(ct.num_boundary_edges(), 0);
}

// --- K-means -----------------------------------------------------------------------------------

TEST(KMeans, FindsSeparatedClustersIndependentlyOfOrder) {
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> w;
  const Eigen::Vector2d centres[3] = {{0, 0}, {1, 0}, {0.5, 1}};
  for (int i = 0; i < 300; ++i) {
    const double t = i * 0.618034;
    pts.push_back(centres[i % 3] + 0.05 * Eigen::Vector2d(std::cos(7 * t), std::sin(11 * t)));
    w.push_back(1.0 + (i % 5));
  }
  segment::KMeansOptions ko;
  ko.clusters = 3;
  const auto r = segment::kmeans(pts, w, ko);
  ASSERT_EQ(r.centers.size(), 3u);
  EXPECT_TRUE(r.converged);
  for (int i = 0; i < 300; ++i) EXPECT_EQ(r.assignment[i], r.assignment[i % 3]);
  for (const auto& c : centres) {
    double best = 1e9;
    for (const auto& rc : r.centers) best = std::min(best, (rc - c).norm());
    EXPECT_LT(best, 0.02);
  }
  // Reversed input order: the same centres, bitwise.
  std::vector<Eigen::Vector2d> rp(pts.rbegin(), pts.rend());
  std::vector<double> rw(w.rbegin(), w.rend());
  const auto rr = segment::kmeans(rp, rw, ko);
  ASSERT_EQ(rr.centers.size(), r.centers.size());
  for (std::size_t k = 0; k < r.centers.size(); ++k) EXPECT_EQ(rr.centers[k], r.centers[k]);
  for (int i = 0; i < 300; ++i) EXPECT_EQ(rr.assignment[299 - i], r.assignment[i]);
}

TEST(KMeans, FewerDistinctPointsThanClusters) {
  std::vector<Eigen::Vector2d> pts(50, Eigen::Vector2d(0.3, -0.2));
  pts.resize(80, Eigen::Vector2d(0.9, 0.1));
  const auto r = segment::kmeans(pts, std::vector<double>(80, 1.0), {6, 100, 1});
  EXPECT_EQ(r.centers.size(), 2u);
  EXPECT_THROW(segment::kmeans(pts, std::vector<double>(3, 1.0)), UsageError);
  EXPECT_THROW(segment::kmeans(pts, std::vector<double>(80, -1.0)), UsageError);
}

// --- palette -----------------------------------------------------------------------------------

TEST(Palette, DistinctDeterministicPrefixes) {
  const auto p = segment::region_palette(200);
  std::set<segment::Rgb> seen(p.begin(), p.end());
  EXPECT_EQ(seen.size(), p.size());
  const auto q = segment::region_palette(30);
  for (int i = 0; i < 30; ++i) EXPECT_EQ(q[i], p[i]);
  // The first 20 are far apart (at least 60 in RGB), none grey.
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < i; ++j) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += (p[i][k] - p[j][k]) * double(p[i][k] - p[j][k]);
      EXPECT_GT(std::sqrt(d), 60.0) << i << " " << j;
    }
    EXPECT_FALSE(p[i][0] == p[i][1] && p[i][1] == p[i][2]) << i;
  }
  const auto fc = segment::face_colors({2, 0, 2});
  EXPECT_EQ(fc[0], p[2]);
  EXPECT_EQ(fc[1], p[0]);
  EXPECT_THROW(segment::face_colors({-1}), UsageError);
}

}  // namespace
}  // namespace curv::test
