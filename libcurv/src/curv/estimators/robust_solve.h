#pragma once
// Private to the estimators (robust.cpp, rusinkiewicz.cpp): the reciprocal-condition test of
// their small least-squares systems without Eigen's estimate where the answer is already sure.
#include <cmath>

namespace curv::detail {

//! Whether an LDLT's reciprocal condition estimate (rcond()) exceeds `limit`; `trace` is the
//! factorised matrix's trace. The estimate (it costs more than the factorisation and the solve)
//! is computed only where the answer is not already sure. For a symmetric positive definite
//! n x n matrix, rcond_1 = 1 / (|A|_1 |A^-1|_1) >= lambda_min / (n lambda_max) >= det / (n trace^n)
//! (lambda_max <= trace, lambda_min >= det / lambda_max^(n - 1)), and Eigen's estimate of
//! |A^-1|_1 is a lower bound of it (Hager-Higham), so rcond() >= rcond_1. Where the bound (from
//! the factorisation's pivots) exceeds the limit by a factor of 1e4, rounding cannot change the
//! answer, which is then `true` as rcond() > limit would have been; elsewhere rcond() decides.
//! The results are the same either way.
template <class Ldlt>
bool rcond_above(const Ldlt& ldlt, double trace, double limit) {
  const auto d = ldlt.vectorD();
  const int n = static_cast<int>(d.size());
  double det = 1.0, tn = 1.0;
  bool positive = true;
  for (int i = 0; i < n; ++i) {
    positive = positive && d(i) > 0.0;
    det *= d(i);
    tn *= trace;
  }
  if (positive && std::isfinite(det) && std::isfinite(tn) && tn > 0.0 && det > 1e4 * limit * n * tn)
    return true;
  return ldlt.rcond() > limit;
}

}  // namespace curv::detail
