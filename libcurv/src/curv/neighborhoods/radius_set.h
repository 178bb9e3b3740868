#pragma once
//! \file
//! A nanoflann result set (private to curv): every point with squared distance <= r2, inclusive
//! unlike nanoflann's RadiusResultSet, appended with its squared distance in the tree's order.
//! Used by PointIndex::radius and the robust estimator's wide normal step.
#include "curv/neighborhoods/neighborhoods.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace curv::detail {

class InclusiveRadiusSet {
 public:
  InclusiveRadiusSet(double r2, std::vector<Neighbor>& out)
      : r2_(r2), worst_(std::nextafter(r2, std::numeric_limits<double>::infinity())), out_(out) {}
  std::size_t size() const { return out_.size(); }
  bool full() const { return true; }
  double worstDist() const { return worst_; }
  bool addPoint(double dist, std::uint32_t index) {
    if (dist <= r2_) out_.push_back({static_cast<int>(index), dist});
    return true;
  }

 private:
  double r2_, worst_;
  std::vector<Neighbor>& out_;
};

}  // namespace curv::detail
