#include "curv/core/topology.h"
#include "curv/core/areas.h"
#include "curv/core/error.h"
#include "curv/io/read.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace curv {
namespace {

Surface make_mesh(std::vector<Vec3> positions, std::vector<Face> faces) {
  Surface s;
  s.positions = std::move(positions);
  s.faces = std::move(faces);
  set_identity_face_source(s);
  return s;
}

Surface tetrahedron() {
  return make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                   {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

TEST(Topology, ClosedTetrahedron) {
  const Surface s = tetrahedron();
  const MeshTopology t(s);
  EXPECT_EQ(t.num_edges(), 6);
  EXPECT_EQ(t.num_boundary_edges(), 0);
  EXPECT_EQ(t.num_nonmanifold_edges(), 0);
  EXPECT_EQ(t.num_nonmanifold_vertices(), 0);
  for (int v = 0; v < 4; ++v) {
    EXPECT_EQ(t.vertex_faces(v).size(), 3u);
    EXPECT_EQ(t.vertex_neighbors(v).size(), 3u);
    EXPECT_FALSE(t.is_boundary_vertex(v));
  }
  for (const auto& e : t.edges()) EXPECT_EQ(e.face_count, 2);
  EXPECT_EQ(t.find_edge(2, 0), t.find_edge(0, 2));
  EXPECT_GE(t.find_edge(0, 3), 0);
  // Face edges: edge i of a face is opposite corner i.
  for (int f = 0; f < 4; ++f)
    for (int i = 0; i < 3; ++i) {
      const Edge& e = t.edges()[t.face_edges(f)[i]];
      const int a = s.faces[f][(i + 1) % 3], b = s.faces[f][(i + 2) % 3];
      EXPECT_EQ(std::min(a, b), e.v0);
      EXPECT_EQ(std::max(a, b), e.v1);
    }
}

TEST(Topology, UnreferencedBoundaryAndDegenerate) {
  Surface s = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}}, {{0, 1, 2}, {0, 1, 1}});
  const MeshTopology t(s);
  EXPECT_FALSE(t.is_referenced(3));
  EXPECT_TRUE(t.is_referenced(0));
  EXPECT_EQ(t.num_unreferenced_vertices(), 1);
  EXPECT_EQ(t.num_degenerate_faces(), 1);
  EXPECT_EQ(t.num_boundary_edges(),
            2);  // (0,2) and (1,2); (0,1) is shared with the degenerate face
  EXPECT_TRUE(t.is_boundary_vertex(2));
}

TEST(Topology, NonManifoldEdgeAndBowtie) {
  // Three triangles on edge (0, 1): a non-manifold edge.
  const Surface fin = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                                {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const MeshTopology t(fin);
  EXPECT_EQ(t.num_nonmanifold_edges(), 1);
  EXPECT_TRUE(t.is_nonmanifold_vertex(0));
  EXPECT_TRUE(t.is_nonmanifold_vertex(1));
  EXPECT_FALSE(t.is_nonmanifold_vertex(2));
  // Two triangles sharing only vertex 0: a bowtie.
  const Surface bowtie =
      make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  const MeshTopology b(bowtie);
  EXPECT_EQ(b.num_nonmanifold_edges(), 0);
  EXPECT_EQ(b.num_nonmanifold_vertices(), 1);
  EXPECT_TRUE(b.is_nonmanifold_vertex(0));
}

// A fin (non-manifold edge), a bowtie, a degenerate face, a boundary and an unreferenced vertex.
const char* const kAwkwardOff =
    "OFF\n8 5 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n-1 0 0\n-1 -1 0\n9 9 9\n"
    "3 0 1 2\n3 1 0 3\n3 0 1 4\n3 0 5 6\n3 5 6 6\n";

TEST(Topology, ReaderCountsBeforeTheEdgesMatchTheFullTopology) {
  // The reader's topology has its counts from a transient copy of the edges and builds its edge
  // structures on first use; `all` builds them first.
  ReadOptions ro;
  ro.keep_topology = true;
  ReadReport report;
  const Surface s = read_surface_from_memory("awkward.off", kAwkwardOff, ro, &report);
  ASSERT_NE(report.topology, nullptr);
  const MeshTopology& lean = *report.topology;
  const MeshTopology all(s);
  EXPECT_FALSE(all.edges().empty());
  EXPECT_EQ(lean.num_vertices(), all.num_vertices());
  EXPECT_EQ(lean.num_edges(), all.num_edges());
  EXPECT_EQ(lean.num_boundary_edges(), all.num_boundary_edges());
  EXPECT_EQ(lean.num_nonmanifold_edges(), all.num_nonmanifold_edges());
  EXPECT_EQ(lean.num_nonmanifold_vertices(), all.num_nonmanifold_vertices());
  EXPECT_EQ(lean.num_unreferenced_vertices(), all.num_unreferenced_vertices());
  EXPECT_EQ(lean.num_degenerate_faces(), all.num_degenerate_faces());
  EXPECT_GE(all.num_nonmanifold_edges(), 1);
  EXPECT_GE(all.num_nonmanifold_vertices(), 2);
  EXPECT_EQ(all.num_unreferenced_vertices(), 1);
  EXPECT_EQ(all.num_degenerate_faces(), 1);
  for (int v = 0; v < s.num_vertices(); ++v) {
    const auto a = all.vertex_faces(v), l = lean.vertex_faces(v);
    EXPECT_TRUE(std::equal(a.begin(), a.end(), l.begin(), l.end())) << v;
    EXPECT_EQ(lean.is_referenced(v), all.is_referenced(v));
    EXPECT_EQ(lean.is_boundary_vertex(v), all.is_boundary_vertex(v));
    EXPECT_EQ(lean.is_nonmanifold_vertex(v), all.is_nonmanifold_vertex(v));
  }
  // Built later, the edge structures are the same.
  ASSERT_EQ(lean.edges().size(), all.edges().size());
  for (size_t e = 0; e < all.edges().size(); ++e) {
    EXPECT_EQ(lean.edges()[e].v0, all.edges()[e].v0);
    EXPECT_EQ(lean.edges()[e].v1, all.edges()[e].v1);
    EXPECT_EQ(lean.edges()[e].f0, all.edges()[e].f0);
    EXPECT_EQ(lean.edges()[e].f1, all.edges()[e].f1);
    EXPECT_EQ(lean.edges()[e].face_count, all.edges()[e].face_count);
  }
  for (int f = 0; f < s.num_faces(); ++f) EXPECT_EQ(lean.face_edges(f), all.face_edges(f));
}

TEST(Topology, EdgesBuiltOnFirstUseFollowTheFaces) {
  // Face edges opposite each corner, on the degenerate faces too: the topology rebuilds the faces'
  // corner order from the vertex -> face lists and one byte a face. Copies before and after the
  // build agree with the original.
  const Surface s = make_mesh(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {-1, 0, 0}, {-1, -1, 0}, {9, 9, 9}},
      {{0, 1, 2}, {1, 0, 3}, {4, 1, 0}, {6, 5, 0}, {5, 6, 6}, {6, 5, 6}, {2, 2, 2}});
  const MeshTopology t(s);
  const MeshTopology before(t);
  for (int f = 0; f < s.num_faces(); ++f) {
    const Face& face = s.faces[f];
    for (int i = 0; i < 3; ++i) {
      const int x = face[(i + 1) % 3], y = face[(i + 2) % 3];
      const int e = t.face_edges(f)[i];
      if (x == y) {
        EXPECT_EQ(e, -1) << f << " " << i;
        continue;
      }
      ASSERT_GE(e, 0) << f << " " << i;
      EXPECT_EQ(t.edges()[e].v0, std::min(x, y));
      EXPECT_EQ(t.edges()[e].v1, std::max(x, y));
      EXPECT_EQ(t.find_edge(x, y), e);
    }
  }
  const MeshTopology after(t);
  for (const MeshTopology* c : {&before, &after}) {
    ASSERT_EQ(c->num_edges(), t.num_edges());
    for (int f = 0; f < s.num_faces(); ++f) EXPECT_EQ(c->face_edges(f), t.face_edges(f));
    for (int v = 0; v < s.num_vertices(); ++v) {
      const auto a = t.vertex_neighbors(v), b = c->vertex_neighbors(v);
      EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << v;
    }
  }
}

TEST(Topology, PointCloudIsRejected) {
  Surface s;
  s.kind = SurfaceKind::point_cloud;
  s.positions = {{0, 0, 0}};
  EXPECT_THROW(MeshTopology{s}, UsageError);
}

TEST(Areas, CornersSumToFaceAreaAndSplitAsMeyer) {
  // Equilateral: a third each.
  const double h = std::sqrt(3.0) / 2.0;
  Surface eq = make_mesh({{0, 0, 0}, {1, 0, 0}, {0.5, h, 0}}, {{0, 1, 2}});
  auto c = corner_areas(eq);
  const double area = 0.5 * h;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c[0][i], area / 3.0, 1e-15);
  // Right triangle (not obtuse): Voronoi areas; the right-angle corner gets half... check sum and
  // the known values: legs 1, 1 -> corners at the acute angles get 1/8 each, the right angle 1/4.
  Surface right = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  c = corner_areas(right);
  EXPECT_NEAR(c[0][0], 0.25, 1e-15);
  EXPECT_NEAR(c[0][1], 0.125, 1e-15);
  EXPECT_NEAR(c[0][2], 0.125, 1e-15);
  // Obtuse at corner 2: half to it, a quarter to the others.
  Surface obtuse = make_mesh({{0, 0, 0}, {4, 0, 0}, {2, 0.5, 0}}, {{0, 1, 2}});
  c = corner_areas(obtuse);
  EXPECT_NEAR(c[0][2], 0.5, 1e-15);
  EXPECT_NEAR(c[0][0], 0.25, 1e-15);
  EXPECT_NEAR(c[0][1], 0.25, 1e-15);
  // Degenerate face: zero.
  Surface flat = make_mesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}});
  c = corner_areas(flat);
  EXPECT_EQ(c[0][0] + c[0][1] + c[0][2], 0.0);
  const auto va = vertex_areas(tetrahedron(), corner_areas(tetrahedron()));
  double total = 0;
  for (double a : va) total += a;
  EXPECT_NEAR(total, 1.5 + std::sqrt(3.0) / 2.0, 1e-12);
}

}  // namespace
}  // namespace curv

namespace curv {
namespace {
TEST(Topology, NeighboursSortedAndEdgesConsistentOnAGrid) {
  // A 30 x 30 grid of quads split into triangles, faces listed in a scrambled order.
  const int n = 30;
  Surface s;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) s.positions.emplace_back(i, j, 0);
  std::vector<Face> faces;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      faces.push_back({a, b, d});
      faces.push_back({a, d, c});
    }
  for (size_t k = 0; k < faces.size(); ++k) s.faces.push_back(faces[(k * 7919) % faces.size()]);
  set_identity_face_source(s);
  const MeshTopology t(s);
  EXPECT_EQ(t.num_edges(), 2 * n * (n - 1) + (n - 1) * (n - 1));
  EXPECT_EQ(t.num_boundary_edges(), 4 * (n - 1));
  for (int v = 0; v < t.num_vertices(); ++v) {
    const auto nb = t.vertex_neighbors(v);
    EXPECT_TRUE(std::is_sorted(nb.begin(), nb.end())) << v;
    for (size_t k = 0; k < nb.size(); ++k) {
      const Edge& e = t.edges()[t.vertex_edges(v)[k]];
      EXPECT_EQ(std::min(v, nb[k]), e.v0);
      EXPECT_EQ(std::max(v, nb[k]), e.v1);
      EXPECT_EQ(t.find_edge(v, nb[k]), t.vertex_edges(v)[k]);
    }
  }
  for (const auto& e : t.edges()) EXPECT_LT(e.f0, e.f1 < 0 ? s.num_faces() : e.f1);
}
}  // namespace
}  // namespace curv
