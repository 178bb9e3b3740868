#pragma once
// Private to the robust estimator (robust.cpp): the per-sample inner loops of the IRLS.
//
// Every floating-point operation is the one the straightforward loops perform, on the same
// operands and, for the sums, in the same order (sample order, one accumulator per quantity), so
// the results are bit-identical to them. What changes is the layout of the work: the element-wise
// part (divisions, square roots, products) runs eight or four samples at a time (AVX-512 or AVX2,
// chosen at run time; else two with SSE2: IEEE operations round the same in a vector lane as in a
// scalar register, and no fused multiply-add is formed), the sums are spread over vector lanes but
// each still takes its terms sample after sample, and the weights, the cost and the normal
// equations of one scale are made in one pass instead of four. See docs/performance.md.
#include <cstdint>
#include <vector>

namespace curv::detail {

//! The samples of one vertex in structure-of-arrays form; all pointers address `n` values.
struct SampleView {
  int n = 0;
  const double* dpu = nullptr;  //!< dp in the tangent frame
  const double* dpv = nullptr;
  const double* dnu = nullptr;  //!< dn in the tangent frame
  const double* dnv = nullptr;
  const double* dnw = nullptr;     //!< dn along the centre's normal
  const double* prior = nullptr;   //!< prior weight
  const double* prior2 = nullptr;  //!< prior * 2 (exact)
  const double* lscale = nullptr;  //!< residual scaling 1 / |dp|^2; null when it is 1
  //! All bits set for samples subject to the leverage cutoff (not one-ring samples), else 0.
  const std::uint64_t* cutmask = nullptr;
  //! Every dp and dn component is finite (then a zero weight gives zero terms without a mask).
  bool finite = false;
};

//! Normal equations of the weighted fit of the symmetric tensor (e, f, g): rows [u v 0], [0 u v]
//! against (du, dv). The (0, 1) and (1, 2) entries are the same sum.
struct NormalEquations {
  double a00 = 0, a01 = 0, a11 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0;
};

//! Normal equations for the least-squares weights w x lscale, or w itself when `scale` is false
//! (samples of zero weight skipped).
NormalEquations accumulate(const SampleView& s, const double* w, bool scale);

//! The IRLS step at scale sigma from residuals r: w = prior x 2 / (1 + (r / sigma)^2)^2 (0 for
//! samples subject to the cutoff with r > cutoff x sigma when cutoff > 0), the normal equations
//! of w x lscale into `eq`; returns the cost sum prior x r^2 / (sigma^2 + r^2).
double weigh(const SampleView& s, const double* r, double sigma, double cutoff, double* w,
             NormalEquations& eq);

//! Weights only (as weigh).
void weights(const SampleView& s, const double* r, double sigma, double cutoff, double* w);

//! Residuals r = sqrt(|S dp - dn|^2 x lscale) of the tensor (e, f, g).
void residuals(const SampleView& s, double e, double f, double g, double* r);

//! Residuals as `residuals`; returns their cost at scale sigma.
double residuals_cost(const SampleView& s, double e, double f, double g, double sigma, double* r);

//! Sums of the section 3 fit of equation (4) with least-squares weights w x lscale (samples of
//! zero weight skipped): out = (sum w du du, sum w du dv, sum w dv dv, then for each normal
//! component n in (u, v, w) the pair (sum w dn du, sum w dn dv)), where (du, dv) is dp.
void model_sums(const SampleView& s, const double* w, double out[9]);

//! out[i] = a[i] / b[i] for i < n.
void divide(const double* a, const double* b, int n, double* out);

//! Which vector width the kernels use: the widest the processor has (automatic: AVX-512, AVX2 or
//! SSE2), at most AVX2, or SSE2 only. The results are the same (this exists to check that);
//! process-wide, for tests and benchmarks.
enum class KernelIsa : int { automatic, baseline, avx2 };
void set_kernel_isa(KernelIsa isa);
//! "avx512", "avx2" or "sse2": the kernels in use.
const char* kernel_isa_name();

//! The median of x[0..n) exactly as nth_element on a copy computes it (the middle element, or
//! for even n the mean of the two middle ones); 0 for n = 0. `tmp` receives the copy.
double median_exact(const double* x, int n, std::vector<double>& tmp);

//! The same value, found by selecting only among the values near `hint` (a previous median): the
//! window hint (1 -+ width) is cut into bins, one branch-free pass counts the values below each
//! bin's edge, and the few values of the bin holding the middle are gathered and sorted. A miss
//! doubles the width and retries; a NaN among the values, or repeated misses, fall back to
//! median_exact. `width` is adapted in place (halved after a hit with a crowded window). The
//! result never depends on the hint or the width, only the time does.
double median_near(const double* x, int n, double hint, double& width, std::vector<double>& tmp);

}  // namespace curv::detail
