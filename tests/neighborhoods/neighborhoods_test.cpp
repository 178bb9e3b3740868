// Neighbourhood gathering: geodesic balls, k-rings, kd-tree queries, mean 6-NN distance, each
// checked against a brute-force computation in the test.
#include "curv/neighborhoods/neighborhoods.h"
#include "curv/core/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <vector>

// Counting global allocator: the library's allocations go through it too (the replacement is
// program-wide), so a warm query can be shown to allocate nothing. g++ flags malloc/free inside
// replaced operators as mismatched once inlined: that is the point of a replacement.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace curv {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A flat nx x ny grid with unit spacing in the plane z = 0, each square split by the diagonal
// (i, j) - (i+1, j+1) into two counter-clockwise triangles (seen from +z). Vertex (i, j) is
// j * nx + i. `jitter` moves vertices in the plane by up to that amount (irregular edge lengths).
Surface grid_mesh(int nx, int ny, double jitter = 0.0, unsigned seed = 1) {
  Surface s;
  s.kind = SurfaceKind::mesh;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      Vec3 p(i, j, 0.0);
      if (jitter > 0) p += Vec3(u(rng), u(rng), 0.0);
      s.positions.push_back(p);
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      s.faces.push_back({a, b, c});
      s.faces.push_back({a, c, d});
    }
  set_identity_face_source(s);
  return s;
}

// Plain O(V^2) Dijkstra over the mesh edges (no radius bound), the test's ground truth.
std::vector<double> brute_dijkstra(const Surface& m, const MeshTopology& t, int src) {
  const int n = m.num_vertices();
  std::vector<double> d(n, kInf);
  std::vector<char> done(n, 0);
  d[src] = 0.0;
  for (;;) {
    int v = -1;
    for (int i = 0; i < n; ++i)
      if (!done[i] && d[i] < kInf && (v < 0 || d[i] < d[v])) v = i;
    if (v < 0) break;
    done[v] = 1;
    for (int w : t.vertex_neighbors(v))
      d[w] = std::min(d[w], d[v] + (m.positions[w] - m.positions[v]).norm());
  }
  return d;
}

void expect_ball_order(const std::vector<Neighbor>& ball, int center) {
  ASSERT_FALSE(ball.empty());
  EXPECT_EQ(ball[0].index, center);
  EXPECT_EQ(ball[0].distance, 0.0);
  for (size_t i = 2; i < ball.size(); ++i) {
    const auto& a = ball[i - 1];
    const auto& b = ball[i];
    EXPECT_TRUE(a.distance < b.distance || (a.distance == b.distance && a.index < b.index))
        << "entries " << i - 1 << " and " << i << " out of order";
  }
}

TEST(GeodesicBall, UnitGridMatchesBruteForceDijkstra) {
  const Surface m = grid_mesh(21, 21);
  const MeshTopology t(m);
  GeodesicBall ball(m.num_vertices());
  std::vector<Neighbor> out;
  for (int center : {220, 0, 20, 105, 431}) {
    const std::vector<double> truth = brute_dijkstra(m, t, center);
    for (double r : {0.0, 1.0, 2.0, 2.5, 3.0, std::sqrt(2.0), 4.9}) {
      ball.gather(m, t, center, r, out);
      expect_ball_order(out, center);
      std::vector<int> got, want;
      for (const auto& n : out) {
        got.push_back(n.index);
        EXPECT_DOUBLE_EQ(n.distance, truth[n.index]) << "vertex " << n.index;
      }
      for (int v = 0; v < m.num_vertices(); ++v)
        if (truth[v] <= r) want.push_back(v);
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, want) << "centre " << center << " radius " << r;
    }
  }
}

TEST(GeodesicBall, UnitGridRadiusOneIsTheAxisNeighbours) {
  // On the grid the axis edges have length 1 and the diagonals sqrt 2: radius 1 gathers the
  // centre and its 4 axis neighbours, by distance then index.
  const Surface m = grid_mesh(5, 5);
  const MeshTopology t(m);
  GeodesicBall ball(m.num_vertices());
  std::vector<Neighbor> out;
  ball.gather(m, t, 12, 1.0, out);
  ASSERT_EQ(out.size(), 5u);
  const int expect[] = {12, 7, 11, 13, 17};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(out[i].index, expect[i]);
    EXPECT_EQ(out[i].distance, i == 0 ? 0.0 : 1.0);
  }
}

TEST(GeodesicBall, IrregularGridMatchesBruteForce) {
  const Surface m = grid_mesh(25, 25, 0.3, 7);
  const MeshTopology t(m);
  GeodesicBall ball(m.num_vertices());
  std::vector<Neighbor> out;
  for (int center : {312, 3, 600}) {
    const std::vector<double> truth = brute_dijkstra(m, t, center);
    for (double r : {0.7, 2.3, 5.1}) {
      ball.gather(m, t, center, r, out);
      expect_ball_order(out, center);
      std::vector<char> in(m.num_vertices(), 0);
      for (const auto& n : out) {
        in[n.index] = 1;
        EXPECT_NEAR(n.distance, truth[n.index], 1e-12);
      }
      for (int v = 0; v < m.num_vertices(); ++v) {
        if (std::abs(truth[v] - r) < 1e-9) continue;  // on the boundary: rounding decides
        EXPECT_EQ(in[v] != 0, truth[v] <= r) << "vertex " << v << " truth " << truth[v];
      }
    }
  }
}

TEST(GeodesicBall, WarmQueriesRepeatAndDoNotAllocate) {
  const Surface m = grid_mesh(30, 30, 0.2, 3);
  const MeshTopology t(m);
  GeodesicBall ball(m.num_vertices());
  std::vector<Neighbor> first, again, other;
  ball.gather(m, t, 465, 4.0, first);  // warms the workspace
  ball.gather(m, t, 10, 6.0, other);   // a larger, different query in between
  ball.gather(m, t, 465, 4.0, again);
  ASSERT_EQ(first.size(), again.size());
  for (size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].index, again[i].index);
    EXPECT_EQ(first[i].distance, again[i].distance);
  }
  // Same queries again into warm output vectors: no allocation at all.
  const long before = g_allocations.load();
  ball.gather(m, t, 465, 4.0, again);
  ball.gather(m, t, 10, 6.0, other);
  ball.gather(m, t, 465, 4.0, again);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(again.size(), first.size());
}

TEST(GeodesicBall, StaysInTheCentresComponent) {
  // Two separate triangles: the ball of a vertex of one never reaches the other.
  Surface m;
  m.positions = {Vec3(0, 0, 0),   Vec3(1, 0, 0),   Vec3(0, 1, 0),
                 Vec3(0.1, 0, 0), Vec3(1, 0.1, 0), Vec3(0, 1.1, 0)};
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  set_identity_face_source(m);
  const MeshTopology t(m);
  GeodesicBall ball(m.num_vertices());
  std::vector<Neighbor> out;
  ball.gather(m, t, 0, 100.0, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].index, 0);
  EXPECT_EQ(out[1].index, 1);  // distance 1, ties by index with vertex 2
  EXPECT_EQ(out[2].index, 2);
}

TEST(GeodesicBall, RejectsBadArguments) {
  const Surface m = grid_mesh(3, 3);
  const MeshTopology t(m);
  GeodesicBall ball(m.num_vertices());
  GeodesicBall wrong(4);
  std::vector<Neighbor> out;
  EXPECT_THROW(ball.gather(m, t, 9, 1.0, out), UsageError);
  EXPECT_THROW(ball.gather(m, t, -1, 1.0, out), UsageError);
  EXPECT_THROW(ball.gather(m, t, 0, -1.0, out), UsageError);
  EXPECT_THROW(wrong.gather(m, t, 0, 1.0, out), UsageError);
}

TEST(KRing, MatchesBreadthFirstHopCount) {
  const Surface m = grid_mesh(12, 9, 0.1, 5);
  const MeshTopology t(m);
  std::vector<int> out, scratch;
  for (int center : {0, 50, 107}) {
    // Hop counts by BFS.
    std::vector<int> hops(m.num_vertices(), -1), queue{center};
    hops[center] = 0;
    for (size_t h = 0; h < queue.size(); ++h)
      for (int w : t.vertex_neighbors(queue[h]))
        if (hops[w] < 0) {
          hops[w] = hops[queue[h]] + 1;
          queue.push_back(w);
        }
    for (int rings : {0, 1, 2, 3, 30}) {
      k_ring(t, center, rings, out, scratch);
      std::vector<int> want;
      for (int v = 0; v < m.num_vertices(); ++v)
        if (v != center && hops[v] >= 0 && hops[v] <= rings) want.push_back(v);
      EXPECT_EQ(out, want) << "centre " << center << " rings " << rings;
      EXPECT_TRUE(std::all_of(scratch.begin(), scratch.end(), [](int x) { return x == 0; }));
    }
    k_ring(t, center, 1, out, scratch);
    const auto nb = t.vertex_neighbors(center);
    EXPECT_EQ(out, std::vector<int>(nb.begin(), nb.end()));
  }
}

// ---------------------------------------------------------------------------------------------
// PointIndex

std::vector<Neighbor> brute_knn(const std::vector<Vec3>& pts, const Vec3& q, int k, int exclude) {
  std::vector<std::pair<double, int>> all;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i)
    if (i != exclude) all.emplace_back((pts[i] - q).squaredNorm(), i);
  std::sort(all.begin(), all.end());
  std::vector<Neighbor> out;
  for (int i = 0; i < k && i < static_cast<int>(all.size()); ++i)
    out.push_back({all[i].second, std::sqrt(all[i].first)});
  return out;
}

std::vector<Vec3> random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> p(n);
  for (auto& x : p) x = Vec3(u(rng), u(rng), u(rng));
  return p;
}

// Integer grid: many exact distance ties.
std::vector<Vec3> integer_grid(int n) {
  std::vector<Vec3> p;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) p.emplace_back(x, y, z);
  // Shuffle deterministically so index order is not the tree's spatial order.
  std::mt19937 rng(11);
  std::shuffle(p.begin(), p.end(), rng);
  return p;
}

void expect_same(const std::vector<Neighbor>& got, const std::vector<Neighbor>& want,
                 const char* what, int query) {
  ASSERT_EQ(got.size(), want.size()) << what << " query " << query;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].index, want[i].index) << what << " query " << query << " rank " << i;
    EXPECT_NEAR(got[i].distance, want[i].distance, 1e-14) << what << " query " << query;
  }
}

TEST(PointIndex, KnnMatchesBruteForceOnRandomPoints) {
  const auto pts = random_points(2000, 42);
  const PointIndex index(pts);
  EXPECT_EQ(index.size(), 2000);
  std::vector<Neighbor> out;
  for (int i = 0; i < 2000; i += 37) {
    for (int k : {1, 6, 16}) {
      index.knn_of(i, k, out);
      expect_same(out, brute_knn(pts, pts[i], k, i), "knn_of", i);
    }
    const Vec3 q = pts[i] + Vec3(0.01, -0.02, 0.005);
    index.knn(q, 10, out);
    expect_same(out, brute_knn(pts, q, 10, -1), "knn", i);
  }
}

TEST(PointIndex, KnnTiesAreBrokenByIndexOnAGrid) {
  const auto pts = integer_grid(9);
  const PointIndex index(pts);
  std::vector<Neighbor> out;
  for (int i = 0; i < static_cast<int>(pts.size()); i += 7) {
    for (int k : {3, 6, 7, 19, 27}) {  // cut through shells of equal distance
      index.knn_of(i, k, out);
      expect_same(out, brute_knn(pts, pts[i], k, i), "knn_of grid", i);
    }
    index.knn(pts[i], 5, out);  // includes the point itself, first
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out[0].index, i);
    expect_same(out, brute_knn(pts, pts[i], 5, -1), "knn grid", i);
  }
}

TEST(PointIndex, KnnOfExcludesOnlyItselfAmongDuplicates) {
  std::vector<Vec3> pts(5, Vec3(1, 2, 3));
  pts.emplace_back(1, 2, 4);
  const PointIndex index(pts);
  std::vector<Neighbor> out;
  index.knn_of(2, 10, out);
  ASSERT_EQ(out.size(), 5u);  // fewer than k: the set is smaller
  const int expect[] = {0, 1, 3, 4, 5};
  for (int t = 0; t < 5; ++t) EXPECT_EQ(out[t].index, expect[t]);
  EXPECT_EQ(out[3].distance, 0.0);
  EXPECT_EQ(out[4].distance, 1.0);
}

TEST(PointIndex, RadiusMatchesBruteForceInclusive) {
  const auto grid = integer_grid(7);
  const PointIndex gi(grid);
  std::vector<Neighbor> out;
  for (int i = 0; i < static_cast<int>(grid.size()); i += 11) {
    for (double r : {0.0, 1.0, std::sqrt(2.0), std::sqrt(3.0), 2.0, 2.5}) {
      gi.radius(grid[i], r, out);
      std::vector<Neighbor> want;
      // The documented criterion: squared distance <= radius^2 (fl(sqrt 3)^2 < 3, so radius
      // sqrt(3) does not reach the cube corners).
      for (const auto& n : brute_knn(grid, grid[i], static_cast<int>(grid.size()), -1))
        if ((grid[n.index] - grid[i]).squaredNorm() <= r * r) want.push_back(n);
      expect_same(out, want, "radius grid", i);
    }
  }
  const auto pts = random_points(3000, 9);
  const PointIndex ri(pts);
  for (int i = 0; i < 3000; i += 101) {
    const Vec3 q = pts[i] * 0.9;
    ri.radius(q, 0.25, out);
    std::vector<Neighbor> want;
    for (const auto& n : brute_knn(pts, q, 3000, -1))
      if ((pts[n.index] - q).squaredNorm() <= 0.25 * 0.25) want.push_back(n);
    expect_same(out, want, "radius random", i);
  }
  ri.radius(pts[0], -1.0, out);
  EXPECT_TRUE(out.empty());
}

TEST(PointIndex, EmptyAndMoved) {
  const PointIndex empty(std::vector<Vec3>{});
  std::vector<Neighbor> out{{1, 1.0}};
  empty.knn(Vec3::Zero(), 3, out);
  EXPECT_TRUE(out.empty());
  empty.radius(Vec3::Zero(), 1.0, out);
  EXPECT_TRUE(out.empty());
  EXPECT_THROW(empty.knn_of(0, 3, out), UsageError);

  PointIndex a(random_points(50, 1));
  PointIndex b(std::move(a));
  b.knn_of(0, 4, out);
  EXPECT_EQ(out.size(), 4u);
  PointIndex c(std::vector<Vec3>{Vec3::Zero()});
  c = std::move(b);
  EXPECT_EQ(c.size(), 50);
}

TEST(MeanKnnDistance, PlanarUnitGrid) {
  // 6-NN on a planar unit square grid: interior points have 4 neighbours at 1 and 4 at sqrt 2,
  // the 6 nearest are the 4 axis neighbours and 2 diagonals.
  const int n = 12;
  std::vector<Vec3> pts;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) pts.emplace_back(x, y, 0.0);
  const PointIndex index(pts);
  const std::vector<double> mean = mean_knn_distance(index, index.size());
  ASSERT_EQ(mean.size(), pts.size());
  const double interior = (4.0 + 2.0 * std::sqrt(2.0)) / 6.0;
  const double corner = (1 + 1 + std::sqrt(2.0) + 2 + 2 + std::sqrt(5.0)) / 6.0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double m = mean[y * n + x];
      if (x > 0 && y > 0 && x + 1 < n && y + 1 < n) {
        EXPECT_NEAR(m, interior, 1e-15) << x << "," << y;
      }
      if ((x == 0 || x == n - 1) && (y == 0 || y == n - 1)) {
        EXPECT_NEAR(m, corner, 1e-15) << x << "," << y;
      }
    }
  // k = 4: exactly the axis neighbours.
  const std::vector<double> four = mean_knn_distance(index, index.size(), 4);
  EXPECT_NEAR(four[5 * n + 5], 1.0, 1e-15);
  // A prefix of the points, and precondition failures.
  EXPECT_EQ(mean_knn_distance(index, 10).size(), 10u);
  EXPECT_THROW(mean_knn_distance(index, index.size() + 1), UsageError);
  EXPECT_THROW(mean_knn_distance(index, 5, 0), UsageError);
  const PointIndex single(std::vector<Vec3>{Vec3(1, 1, 1)});
  EXPECT_EQ(mean_knn_distance(single, 1)[0], 0.0);
}

TEST(MeanKnnDistance, MatchesBruteForceOnRandomPoints) {
  const auto pts = random_points(1500, 77);
  const PointIndex index(pts);
  const std::vector<double> mean = mean_knn_distance(index, index.size());
  for (int i = 0; i < 1500; i += 13) {
    double s = 0;
    for (const auto& nb : brute_knn(pts, pts[i], 6, i)) s += nb.distance;
    EXPECT_NEAR(mean[i], s / 6.0, 1e-14);
  }
}

}  // namespace
}  // namespace curv
