// Estimates the curvature of a generated sphere through the installed library.
#include <curv/estimators/estimate.h>
#include <curv/surfaces/ground_truth.h>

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
  std::printf("consumer: %zu vertices, k1 = %.6f\n", f.vertices.size(), f.vertices[0].k1);
  return 0;
}
