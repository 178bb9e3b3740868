#pragma once
//! \file
//! Accuracy of an estimate against analytic ground truth, the figures of `curv eval` and of
//! the paper's Fig. 10: RMS error of k1 and k2 over interior vertices, gross errors, normal error.
#include "curv/core/curvature.h"
#include "curv/export.h"
#include "curv/surfaces/ground_truth.h"

#include <vector>

namespace curv {

struct AccuracyStats {
  int vertices = 0;  //!< interior vertices measured
  int failed = 0;    //!< interior vertices without an estimate (counted as gross errors)
  double rms_k1 = 0, rms_k2 = 0;  //!< over interior vertices with an estimate
  double rms_mean = 0;            //!< RMS error of the mean curvature
  double max_abs_k1 = 0, max_abs_k2 = 0;
  //! Fraction of interior vertices with |k - k*| > 0.5 max|k*| for k1 or k2 (max over the
  //! interior truth), plus the failed ones.
  double gross_fraction = 0;
  double normal_error_mean_deg = 0;  //!< mean angle between estimate normal and truth normal
  double normal_error_p99_deg = 0;
  double direction_error_mean_deg = 0;  //!< mean angle of d1 to the truth d1 (mod 180 degrees),
                                        //!< over vertices with |k1* - k2*| > 0.1 max|k*|
};

//! \throw UsageError if the sizes differ.
CURV_API AccuracyStats measure_accuracy(const CurvatureField& estimate,
                                        const std::vector<TruthVertex>& truth);

}  // namespace curv
