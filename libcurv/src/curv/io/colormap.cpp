#include "curv/io/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace curv {

double robust_curvature_limit(const CurvatureField& field) {
  std::vector<double> h;
  h.reserve(field.vertices.size());
  for (const auto& v : field.vertices)
    if (status_has_estimate(v.status) && std::isfinite(v.mean())) h.push_back(std::abs(v.mean()));
  if (h.empty()) return 1.0;
  auto it = h.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(h.size() - 1));
  std::nth_element(h.begin(), it, h.end());
  return *it > 0.0 ? *it : 1.0;
}

std::array<unsigned char, 3> diverging_color(double h, double limit) {
  // Blue (concave) - white - red (convex), linear in each half.
  double t = std::clamp(h / limit, -1.0, 1.0);
  const double blue[3] = {0.23, 0.30, 0.75}, red[3] = {0.71, 0.02, 0.15},
               white[3] = {0.97, 0.97, 0.97};
  const double* end = t < 0 ? blue : red;
  t = std::abs(t);
  std::array<unsigned char, 3> rgb{};
  for (int i = 0; i < 3; ++i)
    rgb[i] = static_cast<unsigned char>(std::lround(255.0 * ((1 - t) * white[i] + t * end[i])));
  return rgb;
}

}  // namespace curv
