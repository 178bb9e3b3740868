#pragma once
//! \file
//! A pool of per-thread scratch workspaces (private to curv): a parallel loop's chunk takes one,
//! uses it for its points and gives it back, so each workspace is made once per thread that
//! needs it, not once per chunk. Workspaces hold scratch only: which one a chunk gets never
//! changes a result. Used by the robust, cubic and normal-cycle estimators.
#include <functional>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace curv::detail {

template <class Workspace>
class WorkspacePool {
 public:
  using Make = std::function<std::unique_ptr<Workspace>()>;
  //! `make` builds a new workspace when none is free (outside the pool's lock).
  explicit WorkspacePool(Make make) : make_(std::move(make)) {}

  std::unique_ptr<Workspace> acquire() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        auto ws = std::move(free_.back());
        free_.pop_back();
        return ws;
      }
    }
    return make_();
  }
  void release(std::unique_ptr<Workspace> ws) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(ws));
  }

 private:
  Make make_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Workspace>> free_;
};

}  // namespace curv::detail
