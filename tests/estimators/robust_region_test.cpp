// The robust estimator's bounded Dijkstra (robust_region.h) against GeodesicBall: one algorithm
// (neighborhoods/bounded_dijkstra.h), so this checks that the edge lengths computed once per call
// give the same vertices in the same order with the same distance doubles as the lengths computed
// per relaxation, for every centre and several radii (GeodesicBall itself is checked against a
// brute-force Dijkstra in neighborhoods_test.cpp).
#include "curv/estimators/robust_region.h"
#include "curv/core/topology.h"
#include "curv/neighborhoods/neighborhoods.h"
#include "curv/surfaces/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace curv {
namespace {

double mean_edge_length(const Surface& m, const MeshTopology& t) {
  double sum = 0.0;
  for (const Edge& e : t.edges()) sum += (m.positions[e.v1] - m.positions[e.v0]).norm();
  return t.edges().empty() ? 0.0 : sum / static_cast<double>(t.edges().size());
}

// Every centre of m at radii from 0 to 8 mean edge lengths (the robust estimator's regions are
// ~3 x the mean 6-NN distance), and every 7th at 30 (a frontier beyond RegionBall's sorted
// queue: its heap phase) and at an infinite radius (the whole component).
void expect_same_balls(const Surface& m, const std::string& name) {
  const MeshTopology t(m);
  const detail::EdgeLengths lengths(m, t, 1);
  detail::RegionBall region(m.num_vertices());
  GeodesicBall ball(m.num_vertices());
  const double e = mean_edge_length(m, t);
  std::vector<Neighbor> got, want;
  int mismatches = 0;
  const double inf = std::numeric_limits<double>::infinity();
  for (double r : {0.0, 0.7 * e, 1.0 * e, 2.5 * e, 4.0 * e, 8.0 * e, 30.0 * e, inf}) {
    for (int c = 0; c<m.num_vertices(); c += r> 8.0 * e ? 7 : 1) {
      region.gather(t, lengths, c, r, got);
      ball.gather(m, t, c, r, want);
      bool same = got.size() == want.size();
      for (size_t i = 0; same && i < got.size(); ++i)
        same = got[i].index == want[i].index && got[i].distance == want[i].distance;
      if (!same && ++mismatches <= 5)
        ADD_FAILURE() << name << ": centre " << c << " radius " << r << ": " << got.size() << " vs "
                      << want.size() << " vertices";
    }
  }
  EXPECT_EQ(mismatches, 0) << name;
}

TEST(RegionBall, MatchesGeodesicBallOnGeneratedMeshes) {
  struct Case {
    AnalyticSurface surface;
    Tessellation tessellation;
    double noise;
  };
  for (const Case& k : {Case{AnalyticSurface::torus, Tessellation::regular, 0.0},
                        Case{AnalyticSurface::torus, Tessellation::irregular, 0.3},
                        Case{AnalyticSurface::sphere, Tessellation::mixed, 0.1},
                        Case{AnalyticSurface::box, Tessellation::regular, 0.0},
                        Case{AnalyticSurface::cylinder, Tessellation::irregular, 0.0}}) {
    GenerateOptions o;
    o.surface = k.surface;
    o.tessellation = k.tessellation;
    o.noise = k.noise;
    o.vertices = 3000;
    const GeneratedSurface g = generate_surface(o);
    expect_same_balls(g.mesh,
                      std::string(name_of(k.surface)) + " " + std::string(name_of(k.tessellation)));
  }
}

// Ties: a regular grid (many equal path lengths), coincident vertices (zero-length edges) and
// an isolated vertex.
TEST(RegionBall, MatchesGeodesicBallWithTiesAndZeroLengthEdges) {
  Surface m;
  const int n = 12;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) m.positions.push_back(Vec3(x, y, 0.0));
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
    }
  expect_same_balls(m, "grid");
  // Coincident vertices: vertex 13 moved onto 14, 50 onto 62 (zero-length edges), one unused.
  m.positions[13] = m.positions[14];
  m.positions[50] = m.positions[62];
  m.positions.push_back(Vec3(100.0, 0.0, 0.0));
  expect_same_balls(m, "grid with coincident vertices");
}

}  // namespace
}  // namespace curv
