#include "curv/eval/accuracy.h"

#include "curv/core/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace curv {

namespace {
double angle_deg(const Vec3& a, const Vec3& b) {
  const double c = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}
}  // namespace

AccuracyStats measure_accuracy(const CurvatureField& estimate,
                               const std::vector<TruthVertex>& truth) {
  if (estimate.size() != static_cast<int>(truth.size()))
    throw UsageError("measure_accuracy: estimate and truth sizes differ");
  AccuracyStats s;
  double max_truth = 0.0;
  for (const auto& t : truth)
    if (t.interior) max_truth = std::max({max_truth, std::abs(t.k1), std::abs(t.k2)});
  const double gross_limit = 0.5 * max_truth;
  double se1 = 0, se2 = 0, seh = 0, sn = 0, sd = 0;
  int measured = 0, gross = 0, ndir = 0;
  std::vector<double> normal_errors;
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto& t = truth[i];
    if (!t.interior) continue;
    ++s.vertices;
    const auto& e = estimate.vertices[i];
    if (!status_has_estimate(e.status)) {
      ++s.failed;
      ++gross;
      continue;
    }
    ++measured;
    const double d1 = e.k1 - t.k1, d2 = e.k2 - t.k2;
    se1 += d1 * d1;
    se2 += d2 * d2;
    seh += 0.25 * (d1 + d2) * (d1 + d2);
    s.max_abs_k1 = std::max(s.max_abs_k1, std::abs(d1));
    s.max_abs_k2 = std::max(s.max_abs_k2, std::abs(d2));
    if (std::abs(d1) > gross_limit || std::abs(d2) > gross_limit) ++gross;
    const double ne = angle_deg(e.normal, t.normal);
    sn += ne;
    normal_errors.push_back(ne);
    if (std::abs(t.k1 - t.k2) > 0.1 * max_truth) {
      const double c = std::clamp(std::abs(e.d1.normalized().dot(t.d1)), 0.0, 1.0);
      sd += std::acos(c) * 180.0 / std::numbers::pi;
      ++ndir;
    }
  }
  if (measured > 0) {
    s.rms_k1 = std::sqrt(se1 / measured);
    s.rms_k2 = std::sqrt(se2 / measured);
    s.rms_mean = std::sqrt(seh / measured);
    s.normal_error_mean_deg = sn / measured;
    auto it = normal_errors.begin() +
              static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(normal_errors.size() - 1));
    std::nth_element(normal_errors.begin(), it, normal_errors.end());
    s.normal_error_p99_deg = *it;
  }
  if (ndir > 0) s.direction_error_mean_deg = sd / ndir;
  if (s.vertices > 0) s.gross_fraction = static_cast<double>(gross) / s.vertices;
  return s;
}

}  // namespace curv
