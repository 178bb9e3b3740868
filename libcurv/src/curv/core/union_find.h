#pragma once
//! \file
//! Union-find over the integers 0..n-1 (private to curv): path halving, and the smaller of
//! two roots becomes the root of their union, so a root is the smallest member of its set. Used
//! by the mesh topology (fans around a vertex) and the segmentation (feature lines).
#include <cstddef>
#include <numeric>
#include <vector>

namespace curv::detail {

class UnionFind {
 public:
  explicit UnionFind(int n = 0) { reset(n); }

  //! Every element of 0..n-1 its own set; keeps the storage of a larger earlier size.
  void reset(int n) {
    parent_.resize(static_cast<std::size_t>(n));
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  //! The root of i's set.
  int find(int i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }

  //! Joins the sets of a and b.
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a < b)
      parent_[b] = a;
    else if (b < a)
      parent_[a] = b;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace curv::detail
