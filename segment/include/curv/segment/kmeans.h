#pragma once
//! \file
//! Deterministic weighted K-means of 2D points (Lloyd iterations from k-means++ seeds,
//! Arthur & Vassilvitskii 2007), with the project's own random generator: the same points, weights
//! and seed give bitwise the same result on every platform, for any thread count, and for any
//! order of the input points (they are sorted internally before seeding).
#include "curv/export.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace curv::segment {

struct KMeansOptions {
  int clusters = 6;          //!< K, the number of clusters asked for
  int max_iterations = 100;  //!< Lloyd iterations at most
  std::uint64_t seed = 1;    //!< seeds the k-means++ draws
  int threads = 0;  //!< for the assignment steps (0: all cores); results never depend on it
};

struct KMeansResult {
  //! Cluster centres, sorted lexicographically (x, then y). Fewer than K when the points have
  //! fewer than K distinct positions of positive weight.
  std::vector<Eigen::Vector2d> centers;
  std::vector<int> assignment;  //!< per input point, index into centers (nearest centre)
  int iterations = 0;           //!< Lloyd iterations run
  bool converged = false;       //!< assignments stopped changing before max_iterations
};

//! Weighted K-means: minimises sum_i w_i |p_i - c(i)|^2. k-means++ seeding with probabilities
//! proportional to weight (first centre) and to weight x squared distance (the others); an empty
//! cluster is reseeded at the point of largest weighted squared distance. Ties go to the lower
//! centre index. Points of zero weight are assigned but do not move centres.
//! \throw UsageError if sizes differ, clusters < 1, a weight is negative or not finite, or a point
//! is not finite.
CURV_API KMeansResult kmeans(const std::vector<Eigen::Vector2d>& points,
                             const std::vector<double>& weights, const KMeansOptions& options = {});

}  // namespace curv::segment
