#pragma once
//! \file
//! Comparing estimators on a real surface without ground truth (`curv compare`):
//! distributions, disagreement with a reference estimate, rank correlations.
#include "curv/core/curvature.h"
#include "curv/eval/accuracy.h"
#include "curv/export.h"

#include <array>
#include <string>
#include <vector>

namespace curv {

//! Percentiles reported for each distribution, in percent.
inline constexpr std::array<double, 7> kComparePercentiles = {1, 5, 25, 50, 75, 95, 99};

struct Distribution {
  std::array<double, kComparePercentiles.size()> percentile{};
  double mean = 0.0;
};

struct MethodSummary {
  std::string method;
  double seconds = 0.0;
  int estimated = 0;          //!< vertices with an estimate
  Distribution k1, k2, mean;  //!< over vertices with an estimate
  //! Fraction of vertices (estimated by both) whose k1, k2 or mean curvature differs from the
  //! reference method's by more than threshold x (95th percentile of the reference's |k|).
  double differs_fraction = 0.0;
};

struct ComparisonOptions {
  int reference = 0;        //!< index of the reference method (the robust estimate when present)
  double threshold = 0.25;  //!< relative to the reference's 95th percentile of max(|k1|, |k2|)
};

struct Comparison {
  std::vector<MethodSummary> methods;
  //! Spearman rank correlation of the mean curvature between methods i and j, over vertices
  //! estimated by both (1 on the diagonal).
  std::vector<std::vector<double>> rank_correlation;
  double threshold_value = 0.0;  //!< the absolute threshold used
};

//! \throw UsageError if the fields have different sizes or there are none.
CURV_API Comparison compare_fields(const std::vector<std::string>& names,
                                   const std::vector<CurvatureField>& fields,
                                   const std::vector<double>& seconds,
                                   const ComparisonOptions& options = {});

//! The comparison as CSV, one row per method: method[,seconds],estimated,differs_fraction, the
//! percentiles and mean of k1, k2 and the mean curvature (k1_p1 ... mean_mean), spearman_<m> for
//! every method, and with `accuracy` (one entry per method) rms_k1, rms_k2, rms_mean,
//! gross_fraction, failed, normal_error_mean_deg. Numbers as append_number writes them (shortest
//! round-trip form). Leave `seconds` out for output that must not change from run to run.
CURV_API std::string comparison_csv(const Comparison& c, bool seconds,
                                    const std::vector<AccuracyStats>* accuracy = nullptr);

//! Spearman rank correlation of two equally long samples (average ranks for ties); 0 when either
//! sample is constant.
CURV_API double spearman(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace curv
