#pragma once
//! \file
//! Progress of one part of a call (private to libcurv).
#include "curv/core/parallel.h"

namespace curv::detail {

//! Reports the fractions 0..1 of a part of the work as lo..hi of the whole to `p` (empty if `p`
//! is).
inline ProgressFn progress_part(const ProgressFn& p, double lo, double hi) {
  if (!p) return {};
  return [p, lo, hi](double x) { p(lo + (hi - lo) * x); };
}

}  // namespace curv::detail
