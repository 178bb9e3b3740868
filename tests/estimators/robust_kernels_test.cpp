// The robust estimator's inner loops (robust_kernels.h) against the straightforward scalar loops
// they replace, bit for bit, with the AVX2 and the SSE2 kernels: the claim that the vectorised
// IRLS gives the same doubles as the plain code (docs/performance.md) is checked here directly,
// not only through whole-run comparisons. And the windowed median against nth_element.
#include "curv/estimators/robust_kernels.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace curv::detail {
namespace {

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Random samples in structure-of-arrays form; owns the arrays a SampleView points into.
struct Samples {
  std::vector<double> dpu, dpv, dnu, dnv, dnw, prior, prior2, lscale;
  std::vector<std::uint64_t> cutmask;

  Samples(int n, std::mt19937_64& rng) {
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> pos(0.1, 3.0);
    for (int i = 0; i < n; ++i) {
      dpu.push_back(g(rng));
      dpv.push_back(g(rng));
      dnu.push_back(0.3 * g(rng));
      dnv.push_back(0.3 * g(rng));
      dnw.push_back(0.05 * g(rng));
      prior.push_back(pos(rng));
      prior2.push_back(prior.back() * 2.0);
      lscale.push_back(1.0 / (dpu.back() * dpu.back() + dpv.back() * dpv.back()));
      cutmask.push_back(i % 7 == 0 ? 0 : ~std::uint64_t{0});  // some one-ring samples
    }
  }
  SampleView view(bool scaled) const {
    SampleView s;
    s.n = static_cast<int>(dpu.size());
    s.dpu = dpu.data();
    s.dpv = dpv.data();
    s.dnu = dnu.data();
    s.dnv = dnv.data();
    s.dnw = dnw.data();
    s.prior = prior.data();
    s.prior2 = prior2.data();
    s.lscale = scaled ? lscale.data() : nullptr;
    s.cutmask = cutmask.data();
    return s;
  }
};

// The straightforward loops, each sum in sample order, each term as the documentation states.
void reference_residuals(const SampleView& s, double e, double f, double g, double* r) {
  for (int i = 0; i < s.n; ++i) {
    const double ru = e * s.dpu[i] + f * s.dpv[i] - s.dnu[i];
    const double rv = f * s.dpu[i] + g * s.dpv[i] - s.dnv[i];
    double x = ru * ru + rv * rv;
    if (s.lscale) x = x * s.lscale[i];
    r[i] = std::sqrt(x);
  }
}

double reference_cost(const SampleView& s, const double* r, double sigma) {
  const double s2 = sigma * sigma;
  double c = 0.0;
  for (int i = 0; i < s.n; ++i) {
    const double r2 = r[i] * r[i];
    c += s.prior[i] * (r2 / (s2 + r2));
  }
  return c;
}

void add_equation_terms(const SampleView& s, int i, double lw, NormalEquations& q) {
  if (lw == 0.0) return;  // skipped
  const double u = s.dpu[i], v = s.dpv[i], du = s.dnu[i], dv = s.dnv[i];
  const double wu = lw * u, wv = lw * v;
  q.a00 += wu * u;
  q.a01 += wu * v;
  q.a11 += wu * u + wv * v;
  q.a22 += wv * v;
  q.b0 += wu * du;
  q.b1 += wv * du + wu * dv;
  q.b2 += wv * dv;
}

double reference_weigh(const SampleView& s, const double* r, double sigma, double cutoff, double* w,
                       NormalEquations& q) {
  const double s2 = sigma * sigma, lim = cutoff * sigma;
  q = {};
  double c = 0.0;
  for (int i = 0; i < s.n; ++i) {
    const double r2 = r[i] * r[i], d = s2 + r2, qq = s2 / d;
    double wi = s.prior2[i] * qq * qq;
    if (cutoff > 0.0 && r[i] > lim && s.cutmask[i] != 0) wi = 0.0;
    w[i] = wi;
    add_equation_terms(s, i, s.lscale ? wi * s.lscale[i] : wi, q);
    c += s.prior[i] * (r2 / d);
  }
  return c;
}

NormalEquations reference_accumulate(const SampleView& s, const double* w, bool scale) {
  NormalEquations q;
  for (int i = 0; i < s.n; ++i)
    add_equation_terms(s, i, scale && s.lscale ? w[i] * s.lscale[i] : w[i], q);
  return q;
}

void reference_model_sums(const SampleView& s, const double* w, double out[9]) {
  for (int k = 0; k < 9; ++k) out[k] = 0.0;
  for (int i = 0; i < s.n; ++i) {
    const double lw = s.lscale ? w[i] * s.lscale[i] : w[i];
    if (lw == 0.0) continue;
    const double x = s.dpu[i], y = s.dpv[i];
    const double wx = lw * x, wy = lw * y;
    const double cu = lw * s.dnu[i], cv = lw * s.dnv[i], cw = lw * s.dnw[i];
    const double t[9] = {wx * x, wx * y, wy * y, cu * x, cu * y, cv * x, cv * y, cw * x, cw * y};
    for (int k = 0; k < 9; ++k) out[k] += t[k];
  }
}

void expect_same(const NormalEquations& a, const NormalEquations& b, const std::string& what) {
  const double x[7] = {a.a00, a.a01, a.a11, a.a22, a.b0, a.b1, a.b2};
  const double y[7] = {b.a00, b.a01, b.a11, b.a22, b.b0, b.b1, b.b2};
  for (int k = 0; k < 7; ++k) EXPECT_EQ(bits(x[k]), bits(y[k])) << what << " entry " << k;
}

class RobustKernels : public ::testing::TestWithParam<KernelIsa> {
 protected:
  void SetUp() override { set_kernel_isa(GetParam()); }
  void TearDown() override { set_kernel_isa(KernelIsa::automatic); }
};

TEST_P(RobustKernels, BitIdenticalToTheStraightforwardLoops) {
  std::mt19937_64 rng(7);
  // Sizes around the vector widths (tails of 0..3 samples) and typical sample counts.
  for (int n : {0, 1, 2, 3, 4, 5, 7, 8, 9, 31, 66, 405}) {
    const Samples data(n, rng);
    for (int variant = 0; variant < 4; ++variant) {
      const bool scaled = variant % 2 == 1;
      // finite: the kernels leave out the zero-weight mask (their terms are then +-0).
      SampleView s = data.view(scaled);
      s.finite = variant >= 2;
      const std::string what =
          "n " + std::to_string(n) + (scaled ? " scaled" : "") + (s.finite ? " unmasked" : "");
      const double e = 0.7, f = -0.2, g = 0.3;
      std::vector<double> r(n + 1), rr(n + 1);
      residuals(s, e, f, g, r.data());
      reference_residuals(s, e, f, g, rr.data());
      for (int i = 0; i < n; ++i) ASSERT_EQ(bits(r[i]), bits(rr[i])) << what << " residual " << i;
      for (double sigma : {0.05, 0.4, 3.0}) {
        std::vector<double> r2(n + 1);
        const double c = residuals_cost(s, e, f, g, sigma, r2.data());
        EXPECT_EQ(bits(c), bits(reference_cost(s, rr.data(), sigma))) << what << " cost";
        for (double cutoff : {0.0, 2.0}) {
          std::vector<double> w(n + 1), wr(n + 1), wo(n + 1);
          NormalEquations q, qr;
          const double cw = weigh(s, r.data(), sigma, cutoff, w.data(), q);
          const double cr = reference_weigh(s, rr.data(), sigma, cutoff, wr.data(), qr);
          EXPECT_EQ(bits(cw), bits(cr)) << what << " weigh cost";
          expect_same(q, qr, what + " weigh");
          weights(s, r.data(), sigma, cutoff, wo.data());
          for (int i = 0; i < n; ++i) {
            ASSERT_EQ(bits(w[i]), bits(wr[i])) << what << " weight " << i;
            ASSERT_EQ(bits(wo[i]), bits(wr[i])) << what << " weights-only " << i;
          }
          if (cutoff > 0.0 && sigma == 0.05 && n > 8) {  // the cutoff did drop some samples
            int zeros = 0;
            for (int i = 0; i < n; ++i) zeros += wr[i] == 0.0;
            EXPECT_GT(zeros, 0) << what;
          }
          for (bool scale : {false, true})
            expect_same(accumulate(s, w.data(), scale), reference_accumulate(s, wr.data(), scale),
                        what + " accumulate");
          double m[9], mr[9];
          model_sums(s, w.data(), m);
          reference_model_sums(s, wr.data(), mr);
          for (int k = 0; k < 9; ++k) EXPECT_EQ(bits(m[k]), bits(mr[k])) << what << " model " << k;
        }
      }
    }
  }
}

TEST_P(RobustKernels, MedianNearIsTheExactMedianWhateverTheHint) {
  std::mt19937_64 rng(11);
  std::vector<double> tmp;
  int checks = 0;
  for (int n : {1, 2, 31, 32, 33, 64, 65, 400, 401, 1000}) {
    for (int kind = 0; kind < 4; ++kind) {
      std::vector<double> x(n);
      std::exponential_distribution<double> ex(3.0);
      for (double& v : x) {
        v = ex(rng);
        if (kind == 1) v = std::round(v * 8.0) / 8.0;  // many ties
        if (kind == 2 && rng() % 4 == 0) v = 0.0;      // zero residuals
      }
      if (kind == 3) x[n / 3] = std::numeric_limits<double>::quiet_NaN();
      const double exact = median_exact(x.data(), n, tmp);
      for (double rel : {1.0, 1.0 + 1e-9, 0.99, 1.3, 0.2, 5.0, 60.0}) {
        for (double width0 : {1.0 / 1024, 0.125, 0.25, 8.0}) {
          for (double hint : {exact * rel, -1.0, 0.0, std::numeric_limits<double>::infinity()}) {
            double width = width0;
            const double m = median_near(x.data(), n, hint, width, tmp);
            if (std::isnan(exact)) {
              EXPECT_TRUE(std::isnan(m));
            } else {
              ASSERT_EQ(bits(m), bits(exact))
                  << "n " << n << " kind " << kind << " hint " << hint << " width " << width0;
            }
            EXPECT_GE(width, 1.0 / 1024);
            EXPECT_LE(width, 8.0);
            ++checks;
          }
        }
      }
    }
  }
  EXPECT_EQ(checks, 10 * 4 * 7 * 4 * 4);
}

std::string isa_name(const ::testing::TestParamInfo<KernelIsa>& p) {
  switch (p.param) {
    case KernelIsa::automatic: return "Widest";
    case KernelIsa::avx2: return "AtMostAvx2";
    case KernelIsa::baseline: break;
  }
  return "Sse2";
}

INSTANTIATE_TEST_SUITE_P(Isa, RobustKernels,
                         ::testing::Values(KernelIsa::automatic, KernelIsa::avx2,
                                           KernelIsa::baseline),
                         isa_name);

}  // namespace
}  // namespace curv::detail
