#include "curv/core/parallel.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>

namespace curv {

int resolve_threads(int requested) { return requested > 0 ? requested : omp_get_num_procs(); }

void parallel_for(int n, int threads, int chunk, const std::function<void(int, int)>& body,
                  const ProgressFn& progress) {
  if (n <= 0) return;
  chunk = std::max(1, chunk);
  const int nchunks = (n + chunk - 1) / chunk;
  const int nthreads = std::min(resolve_threads(threads), nchunks);
  std::exception_ptr error;
  std::mutex mutex;
  std::atomic<int> done{0};
  std::atomic<bool> failed{false};
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
  for (int c = 0; c < nchunks; ++c) {
    if (failed.load(std::memory_order_relaxed)) continue;
    try {
      body(c * chunk, std::min(n, (c + 1) * chunk));
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
    const int finished = done.fetch_add(1) + 1;
    if (progress) {
      std::unique_lock<std::mutex> lock(mutex, std::try_to_lock);
      if (lock.owns_lock()) progress(static_cast<double>(finished) / nchunks);
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace curv
