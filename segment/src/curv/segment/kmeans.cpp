#include "curv/segment/kmeans.h"

#include "curv/core/error.h"
#include "curv/core/parallel.h"
#include "curv/core/splitmix64.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace curv::segment {

namespace {

using Vec2 = Eigen::Vector2d;

int nearest(const std::vector<Vec2>& centers, const Vec2& p, double* dist2 = nullptr) {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (int c = 0; c < static_cast<int>(centers.size()); ++c) {
    const double d = (p - centers[c]).squaredNorm();
    if (d < bd) {
      bd = d;
      best = c;
    }
  }
  if (dist2) *dist2 = bd;
  return best;
}

//! Index i of the first cumulative weight exceeding target (cum is non-decreasing).
int pick(const std::vector<double>& cum, double target) {
  const auto it = std::upper_bound(cum.begin(), cum.end(), target);
  return static_cast<int>(
      std::min<std::ptrdiff_t>(it - cum.begin(), static_cast<std::ptrdiff_t>(cum.size()) - 1));
}

}  // namespace

KMeansResult kmeans(const std::vector<Vec2>& points, const std::vector<double>& weights,
                    const KMeansOptions& options) {
  if (points.size() != weights.size())
    throw UsageError("kmeans: points and weights differ in size");
  if (options.clusters < 1) throw UsageError("kmeans: at least one cluster is needed");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw UsageError("kmeans: a point is not finite");
    if (!std::isfinite(weights[i]) || weights[i] < 0.0)
      throw UsageError("kmeans: a weight is negative or not finite");
  }
  KMeansResult result;
  const int n = static_cast<int>(points.size());
  result.assignment.assign(n, 0);
  if (n == 0) return result;

  // Sorted order makes everything below independent of the input order.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (points[a].x() != points[b].x()) return points[a].x() < points[b].x();
    if (points[a].y() != points[b].y()) return points[a].y() < points[b].y();
    if (weights[a] != weights[b]) return weights[a] < weights[b];
    return false;
  });
  std::vector<Vec2> p(n);
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) {
    p[i] = points[order[i]];
    w[i] = weights[order[i]];
  }
  double total = 0.0;
  for (double x : w) total += x;
  if (total <= 0.0) {  // no weight at all: every point counts once
    std::fill(w.begin(), w.end(), 1.0);
    total = n;
  }

  // k-means++ seeding.
  // The segmentation's own stream: the seed offset by a fixed constant before the first step.
  curv::detail::SplitMix64 rng(options.seed ^ 0x6a09e667f3bcc909ULL);
  std::vector<Vec2> centers;
  std::vector<double> cum(n);
  {
    double acc = 0.0;
    for (int i = 0; i < n; ++i) cum[i] = acc += w[i];
    centers.push_back(p[pick(cum, rng.uniform() * acc)]);
  }
  std::vector<double> d2(n);
  for (int i = 0; i < n; ++i) d2[i] = (p[i] - centers[0]).squaredNorm();
  while (static_cast<int>(centers.size()) < options.clusters) {
    double acc = 0.0;
    for (int i = 0; i < n; ++i) cum[i] = acc += w[i] * d2[i];
    if (!(acc > 0.0)) break;  // fewer distinct points than clusters
    const Vec2 c = p[pick(cum, rng.uniform() * acc)];
    centers.push_back(c);
    for (int i = 0; i < n; ++i) d2[i] = std::min(d2[i], (p[i] - c).squaredNorm());
  }

  // Lloyd iterations.
  const int k = static_cast<int>(centers.size());
  std::vector<int> assign(n, -1);
  std::vector<int> fresh(n);
  for (int it = 0; it < options.max_iterations; ++it) {
    parallel_for(n, options.threads, 16384, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) fresh[i] = nearest(centers, p[i]);
    });
    const bool changed = fresh != assign;
    assign.swap(fresh);
    result.iterations = it + 1;
    if (!changed) {
      result.converged = true;
      break;
    }
    std::vector<Vec2> sum(k, Vec2::Zero());
    std::vector<double> mass(k, 0.0);
    for (int i = 0; i < n; ++i) {
      sum[assign[i]] += w[i] * p[i];
      mass[assign[i]] += w[i];
    }
    for (int c = 0; c < k; ++c) {
      if (mass[c] > 0.0) {
        centers[c] = sum[c] / mass[c];
        continue;
      }
      // Empty cluster: reseed at the point farthest (weighted) from its centre.
      int far = -1;
      double fd = 0.0;
      for (int i = 0; i < n; ++i) {
        const double d = w[i] * (p[i] - centers[assign[i]]).squaredNorm();
        if (d > fd) {
          fd = d;
          far = i;
        }
      }
      if (far >= 0) centers[c] = p[far];
    }
  }

  // Canonical order of the centres, then the final nearest-centre assignment.
  std::sort(centers.begin(), centers.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  centers.erase(std::unique(centers.begin(), centers.end()), centers.end());
  for (int i = 0; i < n; ++i) result.assignment[order[i]] = nearest(centers, p[i]);
  result.centers = std::move(centers);
  return result;
}

}  // namespace curv::segment
