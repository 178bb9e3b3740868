// The matrix-shaped results (estimators/principal_curvature.h): libigl's principal_curvature
// shape on Eigen matrices of several scalar types, against the analytic torus per vertex, and the
// whole field as matrices.
#include "curv/estimators/principal_curvature.h"
#include "curv/surfaces/ground_truth.h"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>

namespace curv {
namespace {

// Per-vertex tolerance on the clean regular torus (R = 4, r = 1: k1 = 1, k2 between -1/3 and
// 1/5) of 10K vertices, for the default robust estimator: its RMS there is 1.5e-3 (results.md).
constexpr double kTorusTolerance = 0.02;

TEST(PrincipalCurvature, LibiglShapedOnTheTorus) {
  GenerateOptions g;
  g.vertices = 10000;
  const GeneratedSurface t = generate_surface(g);
  const Surface& s = t.mesh;
  Eigen::Matrix<float, Eigen::Dynamic, 3> V(s.num_vertices(), 3);
  for (int i = 0; i < s.num_vertices(); ++i) V.row(i) = s.positions[i].cast<float>().transpose();
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic> F(s.num_faces(), 3);
  for (int f = 0; f < s.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = s.faces[f][k];
  Eigen::MatrixXd PD1, PD2;
  Eigen::VectorXd PV1, PV2;
  principal_curvature(V, F, PD1, PD2, PV1, PV2);
  ASSERT_EQ(PD1.rows(), s.num_vertices());
  ASSERT_EQ(PD1.cols(), 3);
  ASSERT_EQ(PV2.size(), s.num_vertices());
  int checked = 0;
  for (int i = 0; i < s.num_vertices(); ++i) {
    if (!t.truth[i].interior) continue;
    ASSERT_TRUE(std::isfinite(PV1(i))) << i;
    EXPECT_GE(PV1(i), PV2(i)) << i;
    // float positions: the torus loses ~1e-7 relative, far below the tolerance.
    EXPECT_NEAR(PV1(i), t.truth[i].k1, kTorusTolerance) << "vertex " << i;
    EXPECT_NEAR(PV2(i), t.truth[i].k2, kTorusTolerance) << "vertex " << i;
    EXPECT_NEAR(PD1.row(i).norm(), 1.0, 1e-9);
    EXPECT_NEAR(PD1.row(i).dot(PD2.row(i)), 0.0, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, s.num_vertices() / 2);
}

TEST(PrincipalCurvature, TheWholeFieldAsMatrices) {
  GenerateOptions g;
  g.surface = AnalyticSurface::sphere;
  g.vertices = 2000;
  const GeneratedSurface t = generate_surface(g);
  EstimateOptions o;
  o.method = Method::rusinkiewicz;
  RunOptions run;
  run.derivatives = true;
  const CurvatureField f = estimate_curvature(t.mesh, o, run);
  const CurvatureMatrices m = to_matrices(f);
  const auto n = static_cast<Eigen::Index>(f.vertices.size());
  ASSERT_EQ(m.N.rows(), n);
  ASSERT_EQ(m.D.cols(), 4);
  EXPECT_EQ(m.SE.cols(), 0);  // rusinkiewicz gives no standard errors
  for (Eigen::Index i = 0; i < n; ++i) {
    const VertexCurvature& v = f.vertices[static_cast<size_t>(i)];
    EXPECT_EQ(m.status(i), static_cast<int>(v.status));
    EXPECT_EQ(m.PV1(i), v.k1);
    EXPECT_EQ(m.PD2.row(i), v.d2.transpose());
    EXPECT_EQ(m.N.row(i), v.normal.transpose());
    EXPECT_EQ(m.D(i, 3), v.dcurv[3]);
  }
  // A vertex without an estimate: NaN rows, its status kept.
  CurvatureField g2 = f;
  g2.vertices[0].status = VertexStatus::degenerate;
  const CurvatureMatrices m2 = to_matrices(g2);
  EXPECT_TRUE(std::isnan(m2.PV1(0)) && std::isnan(m2.PD1(0, 2)) && std::isnan(m2.D(0, 0)));
  EXPECT_EQ(m2.status(0), static_cast<int>(VertexStatus::degenerate));
}

}  // namespace
}  // namespace curv
