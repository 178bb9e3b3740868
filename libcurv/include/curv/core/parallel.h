#pragma once
//! \file
//! Deterministic data parallelism for per-vertex work. Each index is processed exactly once
//! by a function that writes only its own outputs, so results never depend on the thread count.
#include "curv/export.h"

#include <functional>

namespace curv {

//! Called with the fraction of work done (0..1), from one thread at a time.
using ProgressFn = std::function<void(double)>;

//! Number of threads `requested` resolves to: requested > 0 as is, otherwise all cores.
CURV_API int resolve_threads(int requested);

//! Runs body(begin, end) over [0, n) in chunks of `chunk` indices on `threads` threads
//! (0: all cores). Exceptions thrown by body are rethrown in the caller (the first one).
CURV_API void parallel_for(int n, int threads, int chunk, const std::function<void(int, int)>& body,
                           const ProgressFn& progress = {});

}  // namespace curv
