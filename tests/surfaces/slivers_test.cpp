// The slivers tessellation: a valid oriented manifold with the requested share of near-duplicate
// vertices (1-5% of the median edge from their source), slivers, valence-3 vertices and exact
// truth at the inserted vertices; deterministic; bad fractions rejected. The generic checks of
// every tessellation (mesh_test.cpp, truth_test.cpp) run on it too.
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "surface_test_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>

namespace curv::test {
namespace {

constexpr int kVertices = 6000;
constexpr double kCloseEdges = 0.05;  // a near-duplicate is closer than this x the median edge

//! Distance of every vertex to its nearest other vertex (vertices sorted by x, each scanning
//! both ways until |dx| exceeds its best distance).
std::vector<double> nearest_distances(const std::vector<Vec3>& p) {
  const int n = static_cast<int>(p.size());
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return p[a].x() < p[b].x(); });
  std::vector<double> best(p.size(), 1e300);
  for (int i = 0; i < n; ++i) {
    const int a = order[i];
    for (int step : {1, -1})
      for (int j = i + step; j >= 0 && j < n; j += step) {
        const int b = order[j];
        if (std::abs(p[b].x() - p[a].x()) >= best[a]) break;
        best[a] = std::min(best[a], (p[a] - p[b]).norm());
      }
  }
  return best;
}

//! Vertices whose nearest neighbour is closer than kCloseEdges median edges.
int count_close(const Surface& m) {
  const double h = median_edge_length(m);
  int close = 0;
  for (double d : nearest_distances(m.positions)) close += d < kCloseEdges * h;
  return close;
}

std::vector<int> valences(const Surface& m) {
  std::vector<int> v(m.positions.size(), 0);
  for (const auto& [a, b] : unique_edges(m)) {
    ++v[a];
    ++v[b];
  }
  return v;
}

constexpr AnalyticSurface kSurfaces[] = {AnalyticSurface::torus, AnalyticSurface::helicoid};

TEST(Slivers, ValidOrientedManifoldAtEveryFraction) {
  for (int s = 0; s <= static_cast<int>(AnalyticSurface::rounded_box); ++s)
    for (double fraction : {0.05, 0.5}) {
      const auto surface = static_cast<AnalyticSurface>(s);
      const std::string what = std::string(name_of(surface)) + " at " + std::to_string(fraction);
      const auto g = make_slivers(surface, 3000, fraction);
      const MeshTopology topo(g.mesh);
      EXPECT_EQ(topo.num_nonmanifold_edges(), 0) << what;
      EXPECT_EQ(topo.num_nonmanifold_vertices(), 0) << what;
      EXPECT_EQ(topo.num_degenerate_faces(), 0) << what;
      EXPECT_EQ(topo.num_unreferenced_vertices(), 0) << what;
      EXPECT_EQ(is_closed(surface), topo.num_boundary_edges() == 0) << what;
      const auto irregular = make(surface, Tessellation::irregular, 3000);
      const MeshTopology itopo(irregular.mesh);
      EXPECT_EQ(g.mesh.num_vertices() - topo.num_edges() + g.mesh.num_faces(),
                irregular.mesh.num_vertices() - itopo.num_edges() + irregular.mesh.num_faces())
          << what << ": the Euler characteristic of the surface";
      double worst = 1.0;  // face normal . exact normal at its corners
      for (const auto& f : g.mesh.faces) {
        const Vec3 n = face_cross(g.mesh, f).normalized();
        for (int v : f) worst = std::min(worst, n.dot(g.truth[v].normal));
      }
      EXPECT_GT(worst, 0.4) << what << ": a fold (the inserter keeps 60 degrees)";
      std::printf("[ measure  ] %-28s %5d vertices, worst face normal . exact normal %.3f\n",
                  what.c_str(), g.mesh.num_vertices(), worst);
      EXPECT_GE(g.mesh.num_vertices(), 2990) << what << ": a few sources at most passed over";
    }
}

//! 2k vertices have a neighbour closer than 0.05 median edges (each near-duplicate and its
//! source) plus the ~1% the random points of the irregular mesh bring; the irregular mesh alone
//! has that ~1% only.
TEST(Slivers, ShareOfNearDuplicatesIsTheFraction) {
  for (auto s : kSurfaces) {
    const auto irregular = make(s, Tessellation::irregular, kVertices);
    const double base = static_cast<double>(count_close(irregular.mesh)) / kVertices;
    EXPECT_LT(base, 0.02) << name_of(s);
    for (double fraction : {0.0, 0.05, 0.2}) {
      const auto g = make_slivers(s, kVertices, fraction);
      ASSERT_EQ(g.mesh.num_vertices(), kVertices) << name_of(s) << " at " << fraction;
      const double share = static_cast<double>(count_close(g.mesh)) / kVertices;
      EXPECT_GE(share, 2 * fraction) << name_of(s) << " at " << fraction;
      EXPECT_LE(share, 2 * fraction + 0.02) << name_of(s) << " at " << fraction;
      std::printf(
          "[ measure  ] %-9s slivers %.2f: %.2f%% of the vertices closer than 0.05 median "
          "edges to another (irregular %.2f%%)\n",
          std::string(name_of(s)).c_str(), fraction, 100 * share, 100 * base);
    }
  }
}

//! The inserted vertices (the last k) are each 1-5% of the median edge from their nearest
//! vertex, log-uniformly (median ratio sqrt(0.01 x 0.05) = 0.0224, 43% below 0.02): the shortest
//! edge reaches below 0.02 median edges and there are hundreds of such edges, not a few.
TEST(Slivers, NearDuplicateDistancesAreLogUniformInOneToFivePercent) {
  for (auto s : kSurfaces) {
    const double fraction = 0.2;
    const auto g = make_slivers(s, kVertices, fraction);
    const int k = static_cast<int>(std::lround(fraction * kVertices));
    const double h = median_edge_length(g.mesh);
    const auto nearest = nearest_distances(g.mesh.positions);
    std::vector<double> ratio;
    for (int v = kVertices - k; v < kVertices; ++v) ratio.push_back(nearest[v] / h);
    std::sort(ratio.begin(), ratio.end());
    EXPECT_GE(ratio.front(), 0.01 * (1 - 1e-6)) << name_of(s);
    EXPECT_LE(ratio.back(), 0.05 * (1 + 1e-6)) << name_of(s);
    EXPECT_NEAR(ratio[ratio.size() / 2], std::sqrt(0.01 * 0.05), 0.002) << name_of(s);
    const auto first_above = std::lower_bound(ratio.begin(), ratio.end(), 0.02);
    const double below = static_cast<double>(first_above - ratio.begin()) / k;
    EXPECT_NEAR(below, std::log(2.0) / std::log(5.0), 0.05) << name_of(s);
    double shortest = 1e300;
    int short_edges = 0, irregular_short = 0;
    for (const auto& [a, b] : unique_edges(g.mesh)) {
      const double len = (g.mesh.positions[a] - g.mesh.positions[b]).norm();
      shortest = std::min(shortest, len);
      short_edges += len < 0.02 * h;
    }
    const auto irregular = make(s, Tessellation::irregular, kVertices);
    const double hi = median_edge_length(irregular.mesh);
    for (const auto& [a, b] : unique_edges(irregular.mesh)) {
      const double len = (irregular.mesh.positions[a] - irregular.mesh.positions[b]).norm();
      irregular_short += len < 0.02 * hi;
    }
    EXPECT_LT(shortest, 0.02 * h) << name_of(s);
    EXPECT_GT(short_edges, 0.35 * k) << name_of(s);
    EXPECT_LT(irregular_short, 0.05 * k) << name_of(s);
    std::printf(
        "[ measure  ] %-9s slivers 0.2: min edge %.4f median, %d edges below 0.02 median "
        "(irregular %d), median ratio %.4f\n",
        std::string(name_of(s)).c_str(), shortest / h, short_edges, irregular_short,
        ratio[ratio.size() / 2]);
  }
}

//! About half the insertions are face splits: valence-3 vertices, each with two slivers; every
//! insertion makes two triangles with an edge below 0.05 median edges.
TEST(Slivers, Valence3VerticesAndSliverTriangles) {
  for (auto s : kSurfaces) {
    const double fraction = 0.05;
    const int k = static_cast<int>(std::lround(fraction * kVertices));
    const auto g = make_slivers(s, kVertices, fraction);
    const auto irregular = make(s, Tessellation::irregular, kVertices);
    const auto val = valences(g.mesh), ival = valences(irregular.mesh);
    const MeshTopology topo(g.mesh);
    int inserted3 = 0, all3 = 0, irregular3 = 0;
    for (int v = 0; v < kVertices; ++v) {
      if (topo.is_boundary_vertex(v)) continue;
      all3 += val[v] == 3;
      if (v >= kVertices - k) inserted3 += val[v] == 3;
    }
    const MeshTopology itopo(irregular.mesh);
    for (int v = 0; v < kVertices; ++v) irregular3 += !itopo.is_boundary_vertex(v) && ival[v] == 3;
    EXPECT_GT(inserted3, 0.35 * k) << name_of(s);
    EXPECT_LT(inserted3, 0.65 * k) << name_of(s);
    EXPECT_GE(all3, irregular3 + inserted3 - 0.1 * k) << name_of(s);
    const double h = median_edge_length(g.mesh);
    int slivers = 0;
    for (const auto& f : g.mesh.faces) {
      double shortest = 1e300;
      for (int i = 0; i < 3; ++i) {
        const Vec3 e = g.mesh.positions[f[i]] - g.mesh.positions[f[(i + 1) % 3]];
        shortest = std::min(shortest, e.norm());
      }
      slivers += shortest < kCloseEdges * h && aspect_ratio(g.mesh, f) > 10.0;
    }
    EXPECT_GE(slivers, 1.8 * k) << name_of(s);  // 2 per insertion, a few below aspect 10
    std::printf(
        "[ measure  ] %-9s slivers 0.05: %d interior valence-3 vertices (%d inserted of %d; "
        "irregular %d), %d sliver triangles\n",
        std::string(name_of(s)).c_str(), all3, inserted3, k, irregular3, slivers);
  }
}

//! The inserted vertices lie on the surface and carry its exact normal and curvatures, recomputed
//! here from their positions through the charts (not copied from their sources).
TEST(Slivers, InsertedVerticesHaveExactTruth) {
  constexpr double kExact = 1e-10;
  const double c = 0.5;  // helicoid pitch
  for (auto s : kSurfaces) {
    const auto g = make_slivers(s, kVertices, 0.2);
    const auto nearest = nearest_distances(g.mesh.positions);
    const int k = static_cast<int>(std::lround(0.2 * kVertices));
    double worst = 0.0;
    std::vector<double> moved;  // |normal - source's normal| / distance
    for (int v = kVertices - k; v < kVertices; ++v) {
      const Vec3& p = g.mesh.positions[v];
      const TruthVertex& t = g.truth[v];
      Vec3 n;
      double k1, k2, off;
      if (s == AnalyticSurface::torus) {
        const double tube = std::atan2(p.z(), std::hypot(p.x(), p.y()) - 4.0);
        const double big = std::atan2(p.y(), p.x());
        off = std::abs(std::hypot(std::hypot(p.x(), p.y()) - 4.0, p.z()) - 1.0);
        n = Vec3(std::cos(tube) * std::cos(big), std::cos(tube) * std::sin(big), std::sin(tube));
        k1 = 1.0;
        k2 = std::cos(tube) / (4.0 + std::cos(tube));
      } else {
        const double pv = p.z() / c;
        const double u = p.x() * std::cos(pv) + p.y() * std::sin(pv);
        off = (p - Vec3(u * std::cos(pv), u * std::sin(pv), c * pv)).norm();
        n = Vec3(c * std::sin(pv), -c * std::cos(pv), u) / std::sqrt(u * u + c * c);
        k1 = c / (u * u + c * c);
        k2 = -k1;
      }
      worst =
          std::max({worst, off, (t.normal - n).norm(), std::abs(t.k1 - k1), std::abs(t.k2 - k2)});
      // Its source's truth differs by about curvature x distance, not by zero.
      for (int w = 0; w < kVertices; ++w)
        if (w != v && (g.mesh.positions[w] - p).norm() == nearest[v])
          moved.push_back((g.truth[w].normal - t.normal).norm() / nearest[v]);
    }
    EXPECT_LT(worst, kExact) << name_of(s);
    ASSERT_EQ(static_cast<int>(moved.size()), k) << name_of(s);
    std::sort(moved.begin(), moved.end());
    EXPECT_GT(moved.front(), 0.0) << name_of(s) << ": truth copied from the source";
    EXPECT_GT(moved[moved.size() / 2], 0.1) << name_of(s) << ": |dn / ds| is |S e|, at least 0.2";
  }
}

TEST(Slivers, DeterministicForTheSeedAndIrregularAtZero) {
  for (auto s : kSurfaces) {
    const auto a = make_slivers(s, 3000, 0.1, 0.02, 9);
    const auto b = make_slivers(s, 3000, 0.1, 0.02, 9);
    const auto other = make_slivers(s, 3000, 0.1, 0.02, 10);
    EXPECT_TRUE(a.mesh.positions == b.mesh.positions) << name_of(s);
    EXPECT_TRUE(a.mesh.faces == b.mesh.faces) << name_of(s);
    for (std::size_t i = 0; i < a.truth.size(); ++i) {
      ASSERT_EQ(a.truth[i].normal, b.truth[i].normal);
      ASSERT_EQ(a.truth[i].k1, b.truth[i].k1);
      ASSERT_EQ(a.truth[i].interior, b.truth[i].interior);
    }
    EXPECT_FALSE(a.mesh.faces == other.mesh.faces) << name_of(s);
    const auto zero = make_slivers(s, 3000, 0.0, 0.0, 9);
    const auto irregular = make(s, Tessellation::irregular, 3000, 0.0, 9);
    EXPECT_TRUE(zero.mesh.positions == irregular.mesh.positions) << name_of(s);
    EXPECT_TRUE(zero.mesh.faces == irregular.mesh.faces) << name_of(s);
  }
}

TEST(Slivers, BadFractionIsAUsageError) {
  for (double bad : {-0.01, 0.51, 1.0, std::nan(""), HUGE_VAL}) {
    EXPECT_THROW(make_slivers(AnalyticSurface::torus, 2000, bad), UsageError) << bad;
  }
  for (auto other : {Tessellation::regular, Tessellation::irregular, Tessellation::mixed}) {
    GenerateOptions o;
    o.surface = AnalyticSurface::sphere;
    o.tessellation = other;
    o.vertices = 2000;
    o.sliver_fraction = 0.05;
    EXPECT_THROW(generate_surface(o), UsageError) << name_of(other);
  }
  EXPECT_NO_THROW(make_slivers(AnalyticSurface::torus, 2000, 0.5));
  EXPECT_NO_THROW(make(AnalyticSurface::torus, Tessellation::slivers, 2000));  // the default 0.05
  EXPECT_EQ(parse_tessellation("slivers"), Tessellation::slivers);
  EXPECT_EQ(name_of(Tessellation::slivers), "slivers");
}

}  // namespace
}  // namespace curv::test
