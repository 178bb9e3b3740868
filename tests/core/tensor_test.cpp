#include "curv/core/curvature.h"
#include "curv/core/tensor_frames.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace curv {
namespace {

constexpr double kTight = 1e-12;

// C(w, w, w) for w = (x, y) in the tensor's frame.
double cubic_form(const Tensor3& c, double x, double y) {
  return c[0] * x * x * x + 3 * c[1] * x * x * y + 3 * c[2] * x * y * y + c[3] * y * y * y;
}

TEST(Frames, TangentFrameIsRightHandedOrthonormal) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int i = 0; i < 200; ++i) {
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    Vec3 u, v;
    tangent_frame(n, u, v);
    EXPECT_NEAR(u.norm(), 1.0, kTight);
    EXPECT_NEAR(v.norm(), 1.0, kTight);
    EXPECT_NEAR(u.dot(n), 0.0, kTight);
    EXPECT_NEAR(u.cross(v).dot(n), 1.0, kTight);
  }
}

TEST(Principal, OrderedSignedAndRightHanded) {
  const Vec3 n(0, 0, 1), u(1, 0, 0), v(0, 1, 0);
  VertexCurvature out;
  // [[-2, 0], [0, 1]]: k1 = 1 along v even though |-2| is larger.
  set_principal_from_tensor(-2.0, 0.0, 1.0, u, v, n, out);
  EXPECT_DOUBLE_EQ(out.k1, 1.0);
  EXPECT_DOUBLE_EQ(out.k2, -2.0);
  EXPECT_NEAR(std::abs(out.d1.dot(v)), 1.0, kTight);
  EXPECT_NEAR(out.d1.cross(out.d2).dot(n), 1.0, kTight);
  // A general symmetric tensor: eigen-equations hold.
  set_principal_from_tensor(0.3, -0.7, -0.1, u, v, n, out);
  const Eigen::Matrix2d S{{0.3, -0.7}, {-0.7, -0.1}};
  const Eigen::Vector2d d1(out.d1.dot(u), out.d1.dot(v)), d2(out.d2.dot(u), out.d2.dot(v));
  EXPECT_NEAR((S * d1 - out.k1 * d1).norm(), 0.0, kTight);
  EXPECT_NEAR((S * d2 - out.k2 * d2).norm(), 0.0, kTight);
  EXPECT_GE(out.k1, out.k2);
}

TEST(Frames, ProjectTensorPreservesTheQuadraticAndCubicForms) {
  // Same normal, rotated frame: forms evaluated on the same 3D direction must agree.
  const Vec3 n = Vec3(0.2, -0.3, 0.9).normalized();
  Vec3 u, v;
  tangent_frame(n, u, v);
  const double a = 0.7;
  const Vec3 u2 = std::cos(a) * u + std::sin(a) * v, v2 = n.cross(u2);
  const Tensor2 t{0.4, -0.25, 1.1};
  const Tensor3 c{0.3, -0.2, 0.5, 0.9};
  const Tensor2 t2 = project_tensor(t, u, v, u2, v2);
  const Tensor3 c2 = project_tensor(c, u, v, u2, v2);
  for (double th = 0; th < 6.3; th += 0.37) {
    const Vec3 w = std::cos(th) * u2 + std::sin(th) * v2;
    const double x = w.dot(u), y = w.dot(v), x2 = std::cos(th), y2 = std::sin(th);
    EXPECT_NEAR(t.e * x * x + 2 * t.f * x * y + t.g * y * y,
                t2.e * x2 * x2 + 2 * t2.f * x2 * y2 + t2.g * y2 * y2, kTight);
    EXPECT_NEAR(cubic_form(c, x, y), cubic_form(c2, x2, y2), kTight);
  }
  // rotate_tensor is the same map written with the new axis' coordinates.
  const Tensor3 c3 = rotate_tensor(c, u2.dot(u), u2.dot(v));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(c3[k], c2[k], kTight);
}

TEST(Frames, PreparedFramesProjectBitForBitAsThePlainOnes) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  const auto bits_equal = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const Tensor2 t{0.4, -0.25, 1.1};
  const Tensor3 c{0.3, -0.2, 0.5, 0.9};
  for (int i = 0; i < 2000; ++i) {
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    // Near the same normal, anywhere, opposite and nearly opposite (the rotation's special cases).
    const double scale = i % 4 == 0 ? 1e-3 : i % 4 == 1 ? 1.0 : i % 4 == 2 ? 1e-9 : 1.5e-6;
    const Vec3 jitter = scale * Vec3(g(rng), g(rng), g(rng));
    const Vec3 m = ((i % 8 < 4 ? n : -n) + jitter).normalized();
    Vec3 u, v, u2, v2;
    tangent_frame(n, u, v);
    tangent_frame(m, u2, v2);
    const PreparedFrame from = prepare_frame(u, v), to = prepare_frame(u2, v2);
    const Tensor2 a = project_tensor(t, u, v, u2, v2), b = project_tensor(t, from, to);
    EXPECT_TRUE(bits_equal(a.e, b.e) && bits_equal(a.f, b.f) && bits_equal(a.g, b.g)) << i;
    const Tensor3 a3 = project_tensor(c, u, v, u2, v2), b3 = project_tensor(c, from, to);
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(bits_equal(a3[k], b3[k])) << i << " " << k;
  }
}

TEST(Frames, RotateFrameAlignsNormal) {
  Vec3 u(1, 0, 0), v(0, 1, 0);
  const Vec3 target = Vec3(0.3, 0.4, 0.5).normalized();
  rotate_frame(u, v, target);
  EXPECT_NEAR(u.cross(v).dot(target), 1.0, kTight);
  EXPECT_NEAR(u.dot(v), 0.0, kTight);
  Vec3 a(1, 0, 0), b(0, 1, 0);
  rotate_frame(a, b, Vec3(0, 0, -1));  // opposite normal
  EXPECT_NEAR(a.cross(b).z(), -1.0, kTight);
}

}  // namespace
}  // namespace curv
