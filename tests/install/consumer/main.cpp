// Estimates the curvature of a generated sphere through the installed library: from its own
// Surface, and from Eigen matrices (float positions, long indices) with principal_curvature; a
// matrix with a vertex index out of range must come back as an InputError, not a crash.
#include <curv/core/error.h>
#include <curv/estimators/estimate.h>
#include <curv/estimators/principal_curvature.h>
#include <curv/surfaces/ground_truth.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>

int main() {
  curv::GenerateOptions g;
  g.surface = curv::AnalyticSurface::sphere;
  g.vertices = 2000;
  const auto s = curv::generate_surface(g);
  curv::EstimateOptions o;
  o.method = curv::Method::rusinkiewicz;
  const auto f = curv::estimate_curvature(s.mesh, o);
  for (const auto& v : f.vertices)
    if (std::abs(v.k1 - 1.0) > 1e-6) return 1;

  const Eigen::Index n = s.mesh.num_vertices(), m = s.mesh.num_faces();
  Eigen::MatrixXf V(n, 3);
  Eigen::Matrix<long, Eigen::Dynamic, 3> F(m, 3);
  for (Eigen::Index i = 0; i < n; ++i) V.row(i) = s.mesh.positions[i].cast<float>().transpose();
  for (Eigen::Index t = 0; t < m; ++t)
    for (int c = 0; c < 3; ++c) F(t, c) = s.mesh.faces[t][c];
  Eigen::MatrixXd PD1, PD2;
  Eigen::VectorXd PV1, PV2;
  curv::principal_curvature(V, F, PD1, PD2, PV1, PV2, o);
  // float positions: the sphere's curvature to float precision.
  if (PV1.size() != n || (PV1.array() - 1.0).abs().maxCoeff() > 1e-3) return 2;

  F(0, 1) = n;  // one past the last vertex
  try {
    curv::principal_curvature(V, F, PD1, PD2, PV1, PV2, o);
    return 3;
  } catch (const curv::InputError& e) {
    std::printf("consumer: bad index refused (%s)\n", e.what());
  }
  std::printf("consumer: %zu vertices, k1 = %.6f\n", f.vertices.size(), f.vertices[0].k1);
  return 0;
}
