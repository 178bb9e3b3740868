// The robust estimator's wide normal step (robust_wide.h) on its own, against the analytic normals
// of a torus: exact normals stay exact (the quadratic regression leaves no second-order bias),
// independent noise on the normals is averaged down, a ball of a few pass radii keeps the pass's
// normal bit for bit, balls stop at a crease, and the result does not depend on the thread count.
#include "curv/estimators/robust_wide.h"
#include "curv/neighborhoods/neighborhoods.h"
#include "curv/surfaces/ground_truth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace curv {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Exact normals through a ball of 12 spacings (0.8 radii of the tube, beyond the defaults' 0.4):
// the RMS angle to the truth stays below this (the regression's fourth-order bias; measured
// 0.0095).
constexpr double kExactRmsDeg = 0.03;
// Independent noise of 2 degrees RMS on every normal: the step's RMS error at most this share of
// the input's (a ball of ~80-160 points, kernel-weighted, 6 coefficients per component: the
// intercept's variance is several times a plain mean's; measured 0.34).
constexpr double kNoiseReduction = 0.45;
// Exact normals beside a crease (BallsStopAtACrease): at most this tilt in degrees (measured 1.21;
// without the bend bound 4.8).
constexpr double kCreaseTiltDeg = 1.5;

struct Case {
  GeneratedSurface g;
  std::vector<double> spacing;
  std::vector<Vec3> truth;
};

Case make_case() {
  GenerateOptions o;
  o.surface = AnalyticSurface::torus;
  o.tessellation = Tessellation::irregular;
  o.vertices = 40000;
  o.seed = 3;
  Case c{generate_surface(o), {}, {}};
  const PointIndex index(c.g.mesh.positions);
  c.spacing = mean_knn_distance(index, c.g.mesh.num_vertices());
  for (const auto& t : c.g.truth) c.truth.push_back(t.normal);
  return c;
}

const Case& torus() {
  static const Case c = make_case();
  return c;
}

// A ball of 12 spacings at every vertex: the step in full (beyond 3 pass radii).
std::vector<float> wide_radius(const Case& c) {
  std::vector<float> r;
  for (double h : c.spacing) r.push_back(static_cast<float>(12.0 * h));
  return r;
}

std::vector<Vec3> run(const Case& c, const std::vector<Vec3>& normals,
                      const std::vector<float>& radius, int threads) {
  detail::WideNormalsInput in;
  in.positions = &c.g.mesh.positions;
  in.normals = &normals;
  in.radius = &radius;
  in.spacing = &c.spacing;
  in.threads = threads;
  std::vector<Vec3> out;
  detail::wide_normals(in, out);
  return out;
}

// RMS angle (degrees) to the truth over the vertices whose ball is a wide one.
double rms_angle_deg(const Case& c, const std::vector<Vec3>& n, const std::vector<float>& radius) {
  double sum = 0.0;
  int count = 0;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!(radius[i] >= 9.0 * c.spacing[i])) continue;
    const double a = std::atan2(n[i].cross(c.truth[i]).norm(), n[i].dot(c.truth[i]));
    sum += a * a;
    ++count;
  }
  EXPECT_GT(count, static_cast<int>(n.size()) / 2);
  return std::sqrt(sum / std::max(count, 1)) / kDeg;
}

TEST(RobustWide, ExactNormalsStayExact) {
  const Case& c = torus();
  const auto radius = wide_radius(c);
  EXPECT_LE(rms_angle_deg(c, run(c, c.truth, radius, 0), radius), kExactRmsDeg);
}

TEST(RobustWide, AveragesIndependentNoiseDown) {
  const Case& c = torus();
  const auto radius = wide_radius(c);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 2.0 * kDeg / std::sqrt(2.0));
  std::vector<Vec3> noisy;
  for (const Vec3& n : c.truth) {
    Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    noisy.push_back((n + gauss(rng) * u + gauss(rng) * v).normalized());
  }
  const double in = rms_angle_deg(c, noisy, radius);
  const double out = rms_angle_deg(c, run(c, noisy, radius, 0), radius);
  EXPECT_NEAR(in, 2.0, 0.1);
  EXPECT_LE(out, kNoiseReduction * in) << "in " << in << " out " << out;
}

TEST(RobustWide, SmallBallsKeepThePassNormal) {
  const Case& c = torus();
  std::vector<float> radius;
  for (double h : c.spacing) radius.push_back(static_cast<float>(1.4 * 3.0 * h));
  std::vector<Vec3> tilted;
  for (const Vec3& n : c.truth) tilted.push_back((n + 0.1 * n.unitOrthogonal()).normalized());
  const auto out = run(c, tilted, radius, 0);
  ASSERT_EQ(out.size(), tilted.size());
  for (size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i], tilted[i]) << i;
}

// Two planes meeting at a crease of 60 degrees (face A: z = 0, x <= 0; face B turned up about the
// y axis), exact normals, a small pass radius within two spacings of the crease and 12 spacings
// elsewhere: the balls of face A's points 4-8 spacings from the crease stop at it, and their
// normals stay exact. Without the bend bound (ball reaching across) they tilt by kCreaseTiltDeg.
TEST(RobustWide, BallsStopAtACrease) {
  constexpr double kTheta = 60.0 * kDeg;
  const Vec3 na(0.0, 0.0, 1.0), nb(-std::sin(kTheta), 0.0, std::cos(kTheta));
  std::vector<Vec3> pos, nrm;
  std::vector<double> crease_distance;
  for (int i = -30; i <= 30; ++i)
    for (int j = -30; j <= 30; ++j) {
      const double t = i, y = j;
      pos.push_back(t <= 0 ? Vec3(t, y, 0.0) : Vec3(t * std::cos(kTheta), y, t * std::sin(kTheta)));
      nrm.push_back(t <= 0 ? na : nb);
      crease_distance.push_back(std::abs(t));
    }
  const PointIndex index(pos);
  const std::vector<double> spacing = mean_knn_distance(index, static_cast<int>(pos.size()));
  std::vector<float> radius;
  for (size_t i = 0; i < pos.size(); ++i)
    radius.push_back(static_cast<float>((crease_distance[i] <= 2.0 ? 3.0 : 12.0) * spacing[i]));
  detail::WideNormalsInput in;
  in.positions = &pos;
  in.normals = &nrm;
  in.radius = &radius;
  in.spacing = &spacing;
  std::vector<Vec3> out;
  detail::wide_normals(in, out);
  int checked = 0;
  for (size_t i = 0; i < pos.size(); ++i) {
    if (!(pos[i].x() <= -4.0 && pos[i].x() >= -8.0 && std::abs(pos[i].y()) <= 10.0)) continue;
    const double a = std::atan2(out[i].cross(na).norm(), out[i].dot(na)) / kDeg;
    EXPECT_LE(a, kCreaseTiltDeg) << "point " << i << " at x = " << pos[i].x();
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(RobustWide, IndependentOfTheThreadCount) {
  const Case& c = torus();
  const auto radius = wide_radius(c);
  std::vector<Vec3> tilted;
  for (size_t i = 0; i < c.truth.size(); ++i)
    tilted.push_back(
        (c.truth[i] + 0.01 * std::sin(static_cast<double>(i)) * c.truth[i].unitOrthogonal())
            .normalized());
  const auto a = run(c, tilted, radius, 1);
  const auto b = run(c, tilted, radius, 2);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

}  // namespace
}  // namespace curv
