#pragma once
//! \file Checks the estimator tests share: two fields equal bit for bit (thread-count
//! independence), and a field that moves with the input under a rotation and a scaling; and the
//! Max (1999) input normals most of them estimate from. Their analytic surfaces come from
//! surfaces/surface_test_util.h (test::make).
#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/normals/normals.h"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace curv::test {

//! Max (1999) vertex normals of a mesh.
inline std::vector<Vec3> max_normals(const Surface& mesh, const MeshTopology& topology) {
  NormalOptions no;
  no.method = NormalMethod::max1999;
  return vertex_normals(mesh, &topology, no);
}
inline std::vector<Vec3> max_normals(const Surface& mesh) {
  const MeshTopology topology(mesh);
  return max_normals(mesh, topology);
}

//! Fails (once, naming the first vertex that differs) unless `a` and `b` have the same status,
//! k1, k2, d1, normal and derivative tensor at every vertex, compared exactly.
inline void expect_identical_fields(const CurvatureField& a, const CurvatureField& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    const VertexCurvature& x = a.vertices[i];
    const VertexCurvature& y = b.vertices[i];
    const bool same = x.status == y.status && x.k1 == y.k1 && x.k2 == y.k2 && x.d1 == y.d1 &&
                      x.normal == y.normal && x.dcurv == y.dcurv;
    ASSERT_TRUE(same) << "vertex " << i << ": k1 " << x.k1 << " vs " << y.k1 << ", k2 " << x.k2
                      << " vs " << y.k2;
  }
}

//! A surface and its normals moved by p -> scale q p (normals by q).
struct MovedInput {
  Surface surface;
  std::vector<Vec3> normals;
};
inline MovedInput moved(const Surface& s, const std::vector<Vec3>& normals, double scale,
                        const Eigen::Matrix3d& q) {
  MovedInput m{s, normals};
  for (auto& p : m.surface.positions) p = scale * (q * p);
  for (auto& n : m.normals) n = q * n;
  return m;
}

//! `after` was estimated on the input moved by p -> scale q p: same statuses, curvatures divided
//! by `scale` (within `tolerance` relative to 1 + |k|), and, where k1 and k2 are distinct, d1
//! rotated by q (up to its sign).
inline void expect_covariant(const CurvatureField& before, const CurvatureField& after,
                             double scale, const Eigen::Matrix3d& q, double tolerance) {
  ASSERT_EQ(before.size(), after.size());
  for (int i = 0; i < before.size(); ++i) {
    const VertexCurvature& a = before.vertices[i];
    const VertexCurvature& b = after.vertices[i];
    ASSERT_EQ(b.status, a.status) << "vertex " << i;
    EXPECT_NEAR(b.k1 * scale, a.k1, tolerance * (1 + std::abs(a.k1))) << "vertex " << i;
    EXPECT_NEAR(b.k2 * scale, a.k2, tolerance * (1 + std::abs(a.k2))) << "vertex " << i;
    if (a.k1 - a.k2 > 1e-3) {
      EXPECT_NEAR(std::abs(b.d1.dot(q * a.d1)), 1.0, 1e-6) << "vertex " << i;
    }
  }
}

}  // namespace curv::test
