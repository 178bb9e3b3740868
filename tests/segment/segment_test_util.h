#pragma once
// Helpers shared by the segmentation tests.
#include "curv/core/surface.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>
#include <vector>

namespace curv::test {

//! Fraction of faces whose label is matched to their true region, after a one-to-one matching of
//! labels to regions: cells of the contingency table by decreasing face count, each label and
//! region used once (greedy maximum overlap). Unmatched labels count as wrong.
inline double matched_accuracy(const std::vector<int>& labels, const std::vector<int>& truth) {
  std::map<std::pair<int, int>, long> cells;
  for (std::size_t i = 0; i < labels.size(); ++i) ++cells[{labels[i], truth[i]}];
  std::vector<std::tuple<long, int, int>> order;
  for (const auto& [k, n] : cells) order.emplace_back(-n, k.first, k.second);
  std::sort(order.begin(), order.end());
  std::set<int> used_l, used_t;
  long good = 0;
  for (const auto& [n, l, t] : order) {
    if (used_l.count(l) || used_t.count(t)) continue;
    used_l.insert(l);
    used_t.insert(t);
    good += -n;
  }
  return labels.empty() ? 1.0 : static_cast<double>(good) / static_cast<double>(labels.size());
}

inline int count_labels(const std::vector<int>& labels) {
  return static_cast<int>(std::set<int>(labels.begin(), labels.end()).size());
}

}  // namespace curv::test
