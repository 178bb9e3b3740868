// Curvature through the library, as a program of your own would call it.
//
//   estimate_sphere         a noisy unit sphere: robust and rusinkiewicz against the exact k = 1
//   estimate_sphere MESH    any file the readers take (e.g. examples/fandisk.off): statuses and H
//
// Built with the project when CURV_BUILD_TESTS is on, or on its own against an installed curv
// (see examples/CMakeLists.txt).
#include <curv/core/curvature.h>
#include <curv/estimators/estimate.h>
#include <curv/eval/accuracy.h>
#include <curv/io/read.h>
#include <curv/surfaces/ground_truth.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

namespace {

// How many vertices got each status, and the spread of the mean curvature H = (k1 + k2) / 2.
void print_summary(const curv::CurvatureField& field) {
  const auto counts = field.status_counts();
  for (int s = 0; s < curv::kVertexStatusCount; ++s)
    if (counts[s] > 0) {
      const std::string_view name = curv::status_name(static_cast<curv::VertexStatus>(s));
      std::printf("  %-16.*s %d\n", static_cast<int>(name.size()), name.data(), counts[s]);
    }
  std::vector<double> h;
  for (const curv::VertexCurvature& v : field.vertices)
    if (curv::status_has_estimate(v.status)) h.push_back(v.mean());
  if (h.empty()) return;
  std::sort(h.begin(), h.end());
  const auto at = [&](double q) { return h[static_cast<std::size_t>(q * double(h.size() - 1))]; };
  std::printf("  H: 5%% %.4f  median %.4f  95%% %.4f\n", at(0.05), at(0.5), at(0.95));
}

}  // namespace

int main(int argc, char** argv) try {
  curv::EstimateOptions options;  // Method::robust: Kalogerakis et al. 2007 with its defaults
  if (argc > 1) {
    const curv::Surface surface = curv::read_surface(argv[1]);
    const curv::CurvatureField field = curv::estimate_curvature(surface, options);
    const std::string name(curv::name_of(options.method));
    std::printf("%s: %d vertices, method %s\n", argv[1], field.size(), name.c_str());
    print_summary(field);
    return 0;
  }
  // A unit sphere, irregularly tessellated, each vertex moved by 10% of the median edge length.
  curv::GenerateOptions g;
  g.surface = curv::AnalyticSurface::sphere;
  g.tessellation = curv::Tessellation::irregular;
  g.vertices = 4000;
  g.noise = 0.1;
  const curv::GeneratedSurface sphere = curv::generate_surface(g);
  std::printf("unit sphere, %d vertices, noise 0.1 x median edge; exact k1 = k2 = 1\n",
              sphere.mesh.num_vertices());
  for (const curv::Method method : {curv::Method::robust, curv::Method::rusinkiewicz}) {
    options.method = method;
    const curv::CurvatureField field = curv::estimate_curvature(sphere.mesh, options);
    const curv::AccuracyStats acc = curv::measure_accuracy(field, sphere.truth);
    const std::string name(curv::name_of(method));
    std::printf("%s: RMS error k1 %.4f, k2 %.4f; normals %.2f deg off on average\n", name.c_str(),
                acc.rms_k1, acc.rms_k2, acc.normal_error_mean_deg);
    print_summary(field);
  }
  return 0;
} catch (const std::exception& e) {  // InputError, UsageError: a message, never a crash
  std::fprintf(stderr, "estimate_sphere: %s\n", e.what());
  return 2;
}
