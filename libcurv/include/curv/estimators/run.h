#pragma once
//! \file
//! What every estimator call takes besides its method's parameters: whether to estimate the
//! curvature derivatives, how many threads to use, and where to report progress. Passed alongside
//! the method's options to each entry point (estimate_curvature, robust_curvature,
//! rusinkiewicz_curvature, normal_cycle_curvature, normal_cycle_ball_curvature, cubic_curvature,
//! robust_normals, robust_trace_vertex), so these three live in one place.
#include "curv/core/parallel.h"

namespace curv {

struct RunOptions {
  //! Also estimate the curvature derivative tensor (VertexCurvature::dcurv,
  //! CurvatureField::has_derivatives). An entry point that cannot (normal cycle, robust_normals,
  //! robust_trace_vertex) throws UsageError when asked.
  bool derivatives = false;
  //! Threads; 0: all cores. Results are bit-identical for any thread count.
  int threads = 0;
  //! Optional: called with the fraction of the call's work done (0..1), from one thread at a
  //! time.
  ProgressFn progress;
};

}  // namespace curv
