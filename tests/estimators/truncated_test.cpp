// The status `truncated`: where a neighbourhood bound bites, the estimate is kept and flagged.
// The input that makes them bite is a hub: an N-corner polygon fan-triangulated from corner 0,
// so that corner is adjacent to every other one and every 2-ring holds the whole polygon. On
// ordinary meshes the bounds never bite, and the results are those of the unbounded methods
// bit for bit. Before the bounds had a status, the cut vertices said `ok`; before the ball had
// a bound, normal-cycle-ball did work quadratic in N (every ball was the whole polygon).
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/neighborhoods/neighborhoods.h"
#include "curv/surfaces/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace curv::test {
namespace {

constexpr int kCorners = 2000;

Surface fan_polygon(int corners) {
  Surface s;
  for (int i = 0; i < corners; ++i) {
    const double t = 2.0 * std::numbers::pi * i / corners;
    s.positions.emplace_back(std::cos(t), std::sin(t), 0.0);
  }
  for (int i = 1; i + 1 < corners; ++i) s.faces.push_back({0, i, i + 1});
  s.face_source.assign(s.faces.size(), 0);
  s.input_face_count = 1;
  return s;
}

int count_status(const CurvatureField& f, VertexStatus st) {
  int n = 0;
  for (const auto& v : f.vertices) n += v.status == st;
  return n;
}

CurvatureField run(const Surface& s, const char* method, double ball_bound = -1.0) {
  EstimateOptions o;
  o.method = parse_method(method);
  if (ball_bound >= 0.0) o.normal_cycle_ball.ball_bound = ball_bound;
  return estimate_curvature(s, o);
}

// The gather stops before the vertex whose edges would pass the bound (the hub), and keeps
// exactly the vertices nearer than it.
TEST(TruncatedStatus, GatherStopsBeforeTheHubWithinItsWorkBound) {
  const Surface s = fan_polygon(kCorners);
  const MeshTopology t(s);
  GeodesicBall ball(s.num_vertices());
  std::vector<Neighbor> all, cut;
  const int centre = kCorners / 2;
  EXPECT_EQ(ball.gather(s, t, centre, 10.0, all), std::numeric_limits<double>::infinity());
  EXPECT_EQ(static_cast<int>(all.size()), kCorners);
  const double stopped = ball.gather(s, t, centre, 10.0, cut, /*max_work=*/300);
  ASSERT_LT(stopped, std::numeric_limits<double>::infinity());
  ASSERT_GT(cut.size(), 1u);
  EXPECT_LE(cut.size(), 101u);  // 300 edges of valence-3 rim vertices
  for (const Neighbor& nb : cut) {
    EXPECT_NE(nb.index, 0) << "the hub's 1999 edges are past the bound";
    EXPECT_LT(nb.distance, stopped);
  }
  // The kept vertices are the nearest of the unbounded ball, in its order.
  for (size_t i = 0; i < cut.size(); ++i) EXPECT_EQ(cut[i].index, all[i].index) << i;
  EXPECT_GE(all[cut.size()].distance, stopped);
  // The centre's own edges are always taken: the hub's ball is its one-ring and more.
  std::vector<Neighbor> hub;
  ball.gather(s, t, 0, 10.0, hub, 300);
  EXPECT_GE(hub.size(), 2u);
}

TEST(TruncatedStatus, NormalCycleBallCutsTheBallsAroundAHubOnly) {
  const Surface fan = fan_polygon(kCorners);
  const CurvatureField bounded = run(fan, "normal-cycle-ball");
  const CurvatureField unbounded = run(fan, "normal-cycle-ball", 0.0);
  EXPECT_GT(count_status(bounded, VertexStatus::truncated), kCorners * 9 / 10);
  EXPECT_EQ(count_status(unbounded, VertexStatus::truncated), 0);
  for (const auto& v : bounded.vertices)
    if (v.status == VertexStatus::truncated) {
      EXPECT_TRUE(status_has_estimate(v.status));
      EXPECT_NEAR(v.k1, 0.0, 1e-9);  // a plane, whatever the ball
      EXPECT_NEAR(v.k2, 0.0, 1e-9);
    }

  // An irregular noisy torus: no ball comes near the bound, and the result is the unbounded one
  // bit for bit.
  GenerateOptions g;
  g.surface = AnalyticSurface::torus;
  g.tessellation = Tessellation::irregular;
  g.vertices = 4000;
  g.noise = 0.01;
  const GeneratedSurface torus = generate_surface(g);
  const CurvatureField a = run(torus.mesh, "normal-cycle-ball");
  const CurvatureField b = run(torus.mesh, "normal-cycle-ball", 0.0);
  EXPECT_EQ(count_status(a, VertexStatus::truncated), 0);
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.vertices[i].status, b.vertices[i].status) << i;
    EXPECT_EQ(a.vertices[i].k1, b.vertices[i].k1) << i;
    EXPECT_EQ(a.vertices[i].k2, b.vertices[i].k2) << i;
  }
  // A bound below the balls' size cuts them: the status says so and the estimate stays.
  const CurvatureField tight = run(torus.mesh, "normal-cycle-ball", 0.25);
  const int cut = count_status(tight, VertexStatus::truncated);
  EXPECT_GT(cut, a.size() / 2);
  for (const auto& v : tight.vertices)
    if (v.status == VertexStatus::truncated) {
      EXPECT_TRUE(std::isfinite(v.k1) && std::isfinite(v.k2));
      EXPECT_GT(v.k1 - v.k2, -1e-12);
    }
}

// cubic's rings stop at 256 vertices and robust's region at 512 points: every vertex of the fan
// whose neighbourhood held more says so; the torus has none.
TEST(TruncatedStatus, CubicAndRobustFlagTheVerticesTheirCapsCut) {
  const Surface fan = fan_polygon(kCorners);
  const CurvatureField cubic = run(fan, "cubic");
  // Every 2-ring holds the hub's 1999 neighbours.
  EXPECT_GT(count_status(cubic, VertexStatus::truncated), kCorners * 9 / 10);
  const CurvatureField robust = run(fan, "robust");
  EXPECT_EQ(robust.vertices[0].status, VertexStatus::truncated)
      << status_name(robust.vertices[0].status);
  GenerateOptions g;
  g.surface = AnalyticSurface::torus;
  g.tessellation = Tessellation::irregular;
  g.vertices = 4000;
  const GeneratedSurface torus = generate_surface(g);
  for (const char* m : {"cubic", "robust"})
    EXPECT_EQ(count_status(run(torus.mesh, m), VertexStatus::truncated), 0) << m;
}

}  // namespace
}  // namespace curv::test
