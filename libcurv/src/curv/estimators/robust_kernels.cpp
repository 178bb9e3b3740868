#include "curv/estimators/robust_kernels.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// The AVX2 and AVX-512 kernels are compiled with GCC's target pragmas; clang (the fuzz build,
// scripts/fuzz.sh) ignores those, so it builds the portable kernels only.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define CURV_ROBUST_AVX2 1
#else
#define CURV_ROBUST_AVX2 0
#endif

namespace curv::detail {

namespace {

// Running sums of the normal equations and the cost, one accumulator each, in sample order.
struct Sums {
  double a00 = 0, a01 = 0, a11 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0, c = 0;
};

// Vector traits: one sample (the tails, and targets without SSE2), two (SSE2), four (AVX2).
// Acc holds the eight sums; add(acc, t) adds the terms t[0..7] of each of the W samples in turn,
// sample by sample (a sum's additions stay in sample order, lanes only spread the sums).
struct Scalar {
  using Acc = Sums;
  static Acc zero() { return {}; }
  static Sums sums(const Acc& a) { return a; }
  static void add(Acc& a, const double* t) {
    a.a00 += t[0];
    a.a01 += t[1];
    a.a11 += t[2];
    a.a22 += t[3];
    a.b0 += t[4];
    a.b1 += t[5];
    a.b2 += t[6];
    a.c += t[7];
  }
  static constexpr int W = 1;
  using V = double;
  using M = bool;
  static V load(const double* p) { return *p; }
  static void store(double* p, V v) { *p = v; }
  static V set1(double x) { return x; }
  static V sqrt(V x) { return std::sqrt(x); }
  static M gt(V a, V b) { return a > b; }
  static M nonzero(V a) { return a != 0.0; }  // true for NaN, as !(a == 0)
  static M mask(const std::uint64_t* p) { return *p != 0; }
  static M both(M a, M b) { return a && b; }
  static V keep(M m, V a) { return m ? a : 0.0; }
  static V drop(M m, V a) { return m ? 0.0 : a; }
  static void spill(V v, double* out) { out[0] = v; }
  using Count = int;
  static Count count_zero() { return 0; }
  static Count count(Count c, M m) { return c + (m ? 1 : 0); }
  static int total(Count c) { return c; }
  static M lt(V a, V b) { return a < b; }
  static M le(V a, V b) { return a <= b; }
  static M ge(V a, V b) { return a >= b; }
  static M unordered(V a) { return a != a; }
  static M no() { return false; }
  static M either(M a, M b) { return a || b; }
  // Writes v to out[0] and returns 1 when m holds, else 0 (out[0] is scratch then).
  static int compress(V v, M m, double* out) {
    out[0] = v;
    return m ? 1 : 0;
  }
  static bool any(M m) { return m; }
  static unsigned bits(M m) { return m ? 1u : 0u; }
  static V max(V a, V b) { return std::max(a, b); }
  static V pick(M m, V a, V b) { return m ? a : b; }
};

#if defined(__SSE2__)
struct Vec2 {
  // Pairs of sums: (a00, a01), (a11, a22), (b0, b1), (b2, c).
  struct Acc {
    __m128d p[4];
  };
  static Acc zero() {
    return {{_mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd()}};
  }
  static Sums sums(const Acc& a) {
    alignas(16) double x[8];
    for (int g = 0; g < 4; ++g) _mm_store_pd(x + 2 * g, a.p[g]);
    return {x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]};
  }
  static void add(Acc& a, const __m128d* t) {
    for (int g = 0; g < 4; ++g) {
      a.p[g] = _mm_add_pd(a.p[g], _mm_unpacklo_pd(t[2 * g], t[2 * g + 1]));  // first sample
      a.p[g] = _mm_add_pd(a.p[g], _mm_unpackhi_pd(t[2 * g], t[2 * g + 1]));  // second
    }
  }
  static constexpr int W = 2;
  using V = __m128d;
  using M = __m128d;
  static V load(const double* p) { return _mm_loadu_pd(p); }
  static void store(double* p, V v) { _mm_storeu_pd(p, v); }
  static V set1(double x) { return _mm_set1_pd(x); }
  static V sqrt(V x) { return _mm_sqrt_pd(x); }
  static M gt(V a, V b) { return _mm_cmpgt_pd(a, b); }
  static M nonzero(V a) { return _mm_cmpneq_pd(a, _mm_setzero_pd()); }
  static M mask(const std::uint64_t* p) {
    return _mm_castsi128_pd(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
  }
  static M both(M a, M b) { return _mm_and_pd(a, b); }
  static V keep(M m, V a) { return _mm_and_pd(m, a); }
  static V drop(M m, V a) { return _mm_andnot_pd(m, a); }
  static void spill(V v, double* out) { _mm_store_pd(out, v); }
  using Count = __m128i;  // two 64-bit counts; a true mask is -1
  static Count count_zero() { return _mm_setzero_si128(); }
  static Count count(Count c, M m) { return _mm_sub_epi64(c, _mm_castpd_si128(m)); }
  static int total(Count c) {
    alignas(16) long long x[2];
    _mm_store_si128(reinterpret_cast<__m128i*>(x), c);
    return static_cast<int>(x[0] + x[1]);
  }
  static M lt(V a, V b) { return _mm_cmplt_pd(a, b); }
  static M le(V a, V b) { return _mm_cmple_pd(a, b); }
  static M ge(V a, V b) { return _mm_cmpge_pd(a, b); }
  static M unordered(V a) { return _mm_cmpunord_pd(a, a); }
  static M no() { return _mm_setzero_pd(); }
  static M either(M a, M b) { return _mm_or_pd(a, b); }
  // The lanes of v where m holds to out[0..), in order, without a branch; returns their number
  // (out[0..2) is written whatever m).
  static int compress(V v, M m, double* out) {
    const int b = _mm_movemask_pd(m);
    _mm_storel_pd(out, v);
    const int first = b & 1;
    _mm_storeh_pd(out + first, v);
    return first + (b >> 1);
  }
  static bool any(M m) { return _mm_movemask_pd(m) != 0; }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm_movemask_pd(m)); }
  static V max(V a, V b) { return _mm_max_pd(a, b); }
  static V pick(M m, V a, V b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); }
};
#endif

}  // namespace

// Bins of the median's window (median_near).
constexpr int kBins = 8;

namespace base {
#if defined(__SSE2__)
using Wide = Vec2;
#else
using Wide = Scalar;
#endif
#include "curv/estimators/robust_kernels_impl.h"
}  // namespace base

#if CURV_ROBUST_AVX2
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
// For each 4-bit lane mask: the 32-bit lanes that move the chosen doubles to the front, in order,
// and how many there are.
struct CompressTable {
  alignas(32) std::int32_t lanes[16][8];
  int count[16];
};
constexpr CompressTable make_compress_table() {
  CompressTable t{};
  for (int b = 0; b < 16; ++b) {
    int k = 0;
    for (int j = 0; j < 4; ++j)
      if (b & (1 << j)) {
        t.lanes[b][2 * k] = 2 * j;
        t.lanes[b][2 * k + 1] = 2 * j + 1;
        ++k;
      }
    t.count[b] = k;
  }
  return t;
}
constexpr CompressTable kCompress = make_compress_table();

// The lanes of v selected by the 4-bit mask b to out[0..), in order, by one permutation and one
// store of the whole register.
inline void store_compressed(__m256d v, unsigned b, double* out) {
  const __m256i order = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.lanes[b]));
  _mm256_storeu_ps(reinterpret_cast<float*>(out),
                   _mm256_permutevar8x32_ps(_mm256_castpd_ps(v), order));
}

struct Vec4 {
  // Quadruples of sums: (a00, a01, a11, a22), (b0, b1, b2, c).
  struct Acc {
    __m256d a, b;
  };
  static Acc zero() { return {_mm256_setzero_pd(), _mm256_setzero_pd()}; }
  static Sums sums(const Acc& x) {
    alignas(32) double v[8];
    _mm256_store_pd(v, x.a);
    _mm256_store_pd(v + 4, x.b);
    return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
  }
  // Transposes four term vectors (one per sum, four samples each) into four sample vectors (the
  // four sums' terms of one sample) and adds those in sample order.
  static __m256d add4(__m256d acc, __m256d t0, __m256d t1, __m256d t2, __m256d t3) {
    const __m256d l01 = _mm256_unpacklo_pd(t0, t1), h01 = _mm256_unpackhi_pd(t0, t1);
    const __m256d l23 = _mm256_unpacklo_pd(t2, t3), h23 = _mm256_unpackhi_pd(t2, t3);
    acc = _mm256_add_pd(acc, _mm256_permute2f128_pd(l01, l23, 0x20));  // sample 0
    acc = _mm256_add_pd(acc, _mm256_permute2f128_pd(h01, h23, 0x20));  // sample 1
    acc = _mm256_add_pd(acc, _mm256_permute2f128_pd(l01, l23, 0x31));  // sample 2
    acc = _mm256_add_pd(acc, _mm256_permute2f128_pd(h01, h23, 0x31));  // sample 3
    return acc;
  }
  static void add(Acc& x, const __m256d* t) {
    x.a = add4(x.a, t[0], t[1], t[2], t[3]);
    x.b = add4(x.b, t[4], t[5], t[6], t[7]);
  }
  static constexpr int W = 4;
  using V = __m256d;
  using M = __m256d;
  static V load(const double* p) { return _mm256_loadu_pd(p); }
  static void store(double* p, V v) { _mm256_storeu_pd(p, v); }
  static V set1(double x) { return _mm256_set1_pd(x); }
  static V sqrt(V x) { return _mm256_sqrt_pd(x); }
  static M gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  static M nonzero(V a) { return _mm256_cmp_pd(a, _mm256_setzero_pd(), _CMP_NEQ_UQ); }
  static M mask(const std::uint64_t* p) {
    return _mm256_castsi256_pd(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
  }
  static M both(M a, M b) { return _mm256_and_pd(a, b); }
  static V keep(M m, V a) { return _mm256_and_pd(m, a); }
  static V drop(M m, V a) { return _mm256_andnot_pd(m, a); }
  static void spill(V v, double* out) { _mm256_store_pd(out, v); }
  using Count = __m256i;  // four 64-bit counts; a true mask is -1
  static Count count_zero() { return _mm256_setzero_si256(); }
  static Count count(Count c, M m) { return _mm256_sub_epi64(c, _mm256_castpd_si256(m)); }
  static int total(Count c) {
    alignas(32) long long x[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(x), c);
    return static_cast<int>(x[0] + x[1] + x[2] + x[3]);
  }
  static M lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
  static M le(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
  static M ge(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
  static M unordered(V a) { return _mm256_cmp_pd(a, a, _CMP_UNORD_Q); }
  static M no() { return _mm256_setzero_pd(); }
  static M either(M a, M b) { return _mm256_or_pd(a, b); }
  // The lanes of v where m holds to out[0..), in order (store_compressed); returns their number.
  static int compress(V v, M m, double* out) {
    const unsigned b = static_cast<unsigned>(_mm256_movemask_pd(m));
    store_compressed(v, b, out);
    return kCompress.count[b];
  }
  static bool any(M m) { return _mm256_movemask_pd(m) != 0; }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm256_movemask_pd(m)); }
  static V max(V a, V b) { return _mm256_max_pd(a, b); }
  static V pick(M m, V a, V b) { return _mm256_blendv_pd(b, a, m); }
};
using Wide = Vec4;
#include "curv/estimators/robust_kernels_impl.h"
}  // namespace avx2
#pragma GCC pop_options
#endif

#if CURV_ROBUST_AVX2
// AVX-512 (F only): eight samples a register. AVX-512F has fused multiply-adds of its own; the
// build compiles this file with -ffp-contract=off (libcurv/CMakeLists.txt) so none is formed.
// GCC 12's own avx512fintrin.h trips -Wmaybe-uninitialized, and -Wuninitialized in the sanitizer
// build (its _mm512_undefined_* placeholders, GCC bug 105593), so both are off for this block.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC push_options
#pragma GCC target("avx512f,popcnt")
namespace avx512 {
struct Vec8 {
  // The eight sums in one register: (a00, a01, a11, a22, b0, b1, b2, c).
  using Acc = __m512d;
  static Acc zero() { return _mm512_setzero_pd(); }
  static Sums sums(const Acc& x) {
    alignas(64) double v[8];
    _mm512_store_pd(v, x);
    return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
  }
  // Transposes the eight term vectors (one per sum, eight samples each) into eight sample vectors
  // (the eight sums' terms of one sample) and adds those in sample order.
  static void add(Acc& acc, const __m512d* t) {
    __m512d a[8], b[8];
    for (int k = 0; k < 4; ++k) {  // a[2k]: even samples of sums 2k, 2k+1; a[2k+1]: odd ones
      a[2 * k] = _mm512_unpacklo_pd(t[2 * k], t[2 * k + 1]);
      a[2 * k + 1] = _mm512_unpackhi_pd(t[2 * k], t[2 * k + 1]);
    }
    for (int h = 0; h < 2; ++h) {                             // h = 0: even samples, 1: odd ones
      b[4 * h] = _mm512_shuffle_f64x2(a[h], a[2 + h], 0x88);  // lanes 0, 2 of each
      b[4 * h + 1] = _mm512_shuffle_f64x2(a[h], a[2 + h], 0xDD);  // lanes 1, 3
      b[4 * h + 2] = _mm512_shuffle_f64x2(a[4 + h], a[6 + h], 0x88);
      b[4 * h + 3] = _mm512_shuffle_f64x2(a[4 + h], a[6 + h], 0xDD);
    }
    __m512d sample[8];
    for (int h = 0; h < 2; ++h) {
      sample[h] = _mm512_shuffle_f64x2(b[4 * h], b[4 * h + 2], 0x88);          // samples 0, 1
      sample[4 + h] = _mm512_shuffle_f64x2(b[4 * h], b[4 * h + 2], 0xDD);      // 4, 5
      sample[2 + h] = _mm512_shuffle_f64x2(b[4 * h + 1], b[4 * h + 3], 0x88);  // 2, 3
      sample[6 + h] = _mm512_shuffle_f64x2(b[4 * h + 1], b[4 * h + 3], 0xDD);  // 6, 7
    }
    for (int j = 0; j < 8; ++j) acc = _mm512_add_pd(acc, sample[j]);
  }
  static constexpr int W = 8;
  using V = __m512d;
  using M = __mmask8;
  static V load(const double* p) { return _mm512_loadu_pd(p); }
  static void store(double* p, V v) { _mm512_storeu_pd(p, v); }
  static V set1(double x) { return _mm512_set1_pd(x); }
  static V sqrt(V x) { return _mm512_sqrt_pd(x); }
  static M gt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static M nonzero(V a) { return _mm512_cmp_pd_mask(a, _mm512_setzero_pd(), _CMP_NEQ_UQ); }
  static M mask(const std::uint64_t* p) {
    const __m512i x = _mm512_loadu_si512(p);
    return _mm512_test_epi64_mask(x, x);
  }
  static M both(M a, M b) { return static_cast<M>(a & b); }
  static V keep(M m, V a) { return _mm512_maskz_mov_pd(m, a); }
  static V drop(M m, V a) { return _mm512_maskz_mov_pd(static_cast<M>(~m), a); }
  static void spill(V v, double* out) { _mm512_store_pd(out, v); }
  using Count = __m512i;  // eight 64-bit counts
  static Count count_zero() { return _mm512_setzero_si512(); }
  static Count count(Count c, M m) { return _mm512_mask_sub_epi64(c, m, c, _mm512_set1_epi64(-1)); }
  static int total(Count c) {
    alignas(64) long long x[8];
    _mm512_store_si512(x, c);
    long long t = 0;
    for (long long v : x) t += v;
    return static_cast<int>(t);
  }
  static M lt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static M le(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
  static M ge(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GE_OQ); }
  static M unordered(V a) { return _mm512_cmp_pd_mask(a, a, _CMP_UNORD_Q); }
  static M no() { return 0; }
  static M either(M a, M b) { return static_cast<M>(a | b); }
  // The lanes of v where m holds to out[0..), in order: each half by avx2::store_compressed (a
  // compressing store to memory is slow on some processors); the counts by popcnt, which keeps
  // the chain through the output position short.
  static int compress(V v, M m, double* out) {
    const unsigned lo = m & 15u, hi = m >> 4u;
    avx2::store_compressed(_mm512_castpd512_pd256(v), lo, out);
    avx2::store_compressed(_mm512_extractf64x4_pd(v, 1), hi, out + __builtin_popcount(lo));
    return __builtin_popcount(m);
  }
  static bool any(M m) { return m != 0; }
  static unsigned bits(M m) { return m; }
  static V max(V a, V b) { return _mm512_max_pd(a, b); }
  static V pick(M m, V a, V b) { return _mm512_mask_blend_pd(m, b, a); }
};
using Wide = Vec8;
#include "curv/estimators/robust_kernels_impl.h"
}  // namespace avx512
#pragma GCC pop_options
#pragma GCC diagnostic pop
#endif

namespace {

std::atomic<int> g_isa{static_cast<int>(KernelIsa::automatic)};

// The widest kernels the processor has: 2 AVX-512, 1 AVX2, 0 SSE2.
int widest() {
#if CURV_ROBUST_AVX2
  static const int level = [] {
    if (!__builtin_cpu_supports("avx2")) return 0;
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("popcnt") ? 2 : 1;
  }();
  return level;
#else
  return 0;
#endif
}

// The kernels in use: the widest, capped by set_kernel_isa.
int level() {
  const auto isa = static_cast<KernelIsa>(g_isa.load(std::memory_order_relaxed));
  const int cap = isa == KernelIsa::baseline ? 0 : isa == KernelIsa::avx2 ? 1 : 2;
  return std::min(cap, widest());
}

void grow(std::vector<double>& v, int n) {
  if (v.size() < static_cast<size_t>(n)) v.resize(static_cast<size_t>(n));
}

}  // namespace

void set_kernel_isa(KernelIsa isa) {
  g_isa.store(static_cast<int>(isa), std::memory_order_relaxed);
}

const char* kernel_isa_name() {
  const int l = level();
  return l == 2 ? "avx512" : l == 1 ? "avx2" : "sse2";
}

#if CURV_ROBUST_AVX2
// The level is read once a call.
#define CURV_DISPATCH(call)                                                          \
  ([&] {                                                                             \
    const int isa_level = level();                                                   \
    return isa_level == 2 ? avx512::call : isa_level == 1 ? avx2::call : base::call; \
  }())
#else
#define CURV_DISPATCH(call) (base::call)
#endif

NormalEquations accumulate(const SampleView& s, const double* w, bool scale) {
  return CURV_DISPATCH(accumulate_impl(s, w, scale));
}

double weigh(const SampleView& s, const double* r, double sigma, double cutoff, double* w,
             NormalEquations& eq) {
  return CURV_DISPATCH(weigh_impl<true>(s, r, sigma, cutoff, w, &eq));
}

void weights(const SampleView& s, const double* r, double sigma, double cutoff, double* w) {
  CURV_DISPATCH(weigh_impl<false>(s, r, sigma, cutoff, w, nullptr));
}

void residuals(const SampleView& s, double e, double f, double g, double* r) {
  CURV_DISPATCH(residuals_impl<false>(s, e, f, g, 0.0, r));
}

double residuals_cost(const SampleView& s, double e, double f, double g, double sigma, double* r) {
  return CURV_DISPATCH(residuals_impl<true>(s, e, f, g, sigma, r));
}

void model_sums(const SampleView& s, const double* w, double out[9]) {
  CURV_DISPATCH(model_sums_impl(s, w, out));
}

void divide(const double* a, const double* b, int n, double* out) {
  CURV_DISPATCH(divide_impl(a, b, n, out));
}

double median_exact(const double* x, int n, std::vector<double>& tmp) {
  tmp.assign(x, x + n);
  if (n == 0) return 0.0;
  const auto mid = tmp.begin() + n / 2;
  std::nth_element(tmp.begin(), mid, tmp.end());
  if (n % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(tmp.begin(), mid));
}

namespace {

constexpr double kMinWidth = 1.0 / 1024, kMaxWidth = 8.0;
constexpr int kCrowded = 64, kAttempts = 6, kSmall = 32, kRankSort = 24;
constexpr int kPad = 8;  // a gather writes whole registers: up to 8 values past its count

void thresholds(double hint, double width, double* t) {
  const double lo = hint * (1.0 - width), hi = hint * (1.0 + width);
  t[0] = lo;
  t[kBins] = hi;
  for (int j = 1; j < kBins; ++j)
    t[j] = std::min(hi, std::max(t[j - 1], lo + (hi - lo) * j / kBins));
}

// The m <= kRankSort values of x (no NaN) in increasing order into `out`: each value is placed by
// its rank (the number of smaller values, ties broken by position) without a branch on the
// values; a sort of ~10 values by insertion spends most of its time in mispredicted branches.
void sort_few(const double* x, int m, double* out) {
  for (int a = 0; a < m; ++a) {
    const double v = x[a];
    int rank = 0;
    for (int b = 0; b < a; ++b) rank += x[b] <= v;
    for (int b = a + 1; b < m; ++b) rank += x[b] < v;
    out[rank] = v;
  }
}

// The median of x[0..n) from the counts of its window's bins (c[j] = #(x < t[j]) for j <=
// kBins, c[kBins + 1] = #(x <= t[kBins]), no NaN) when it lies in the window: the bin holding it
// is gathered and sorted. False when it lies outside (the width then doubles).
bool median_from_counts(const double* x, int n, const double* t, const int* c, double& width,
                        std::vector<double>& tmp, double& out) {
  const int k = n / 2;
  if (c[0] > k || c[kBins + 1] <= k) {  // the middle lies outside the window
    width = std::min(kMaxWidth, 2.0 * width);
    return false;
  }
  if (c[kBins + 1] - c[0] > kCrowded) width = std::max(kMinWidth, 0.5 * width);
  int j = kBins;
  while (c[j] > k) --j;  // c[j] <= k < c[j + 1]
  const int kk = k - c[j];
  double vk, prev = -std::numeric_limits<double>::infinity();
  if (j == kBins) {  // every value in the bin equals the window's top
    vk = t[kBins];
    if (kk > 0) prev = vk;
  } else {
    const int m = c[j + 1] - c[j];
    grow(tmp, 2 * m + kPad);
    double* buf = tmp.data();
    CURV_DISPATCH(gather_impl(x, n, t[j], t[j + 1], buf));  // m values
    if (m <= kRankSort) {
      double* sorted = buf + m + kPad;
      sort_few(buf, m, sorted);
      vk = sorted[kk];
      if (kk > 0) prev = sorted[kk - 1];
    } else {  // a crowded bin: select instead of sorting
      std::nth_element(buf, buf + kk, buf + m);
      vk = buf[kk];
      if (kk > 0) prev = *std::max_element(buf, buf + kk);
    }
  }
  if (n % 2 == 1) {
    out = vk;
    return true;
  }
  if (kk == 0) prev = CURV_DISPATCH(max_below_impl(x, n, t[j]));  // below the bin
  out = 0.5 * (vk + prev);
  return true;
}

}  // namespace

double median_near(const double* x, int n, double hint, double& width, std::vector<double>& tmp) {
  // The window [lo, hi] around the hint is cut into kBins bins; one counting pass finds the bin
  // holding the middle value, a second gathers that bin's few values, which are then sorted.
  if (n < kSmall || !(hint > 0.0) || !std::isfinite(hint)) return median_exact(x, n, tmp);
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    double t[kBins + 1];
    thresholds(hint, width, t);
    int c[kBins + 2];
    if (CURV_DISPATCH(count_impl(x, n, t, c))) break;  // a NaN: as nth_element would
    double out;
    if (median_from_counts(x, n, t, c, width, tmp, out)) return out;
  }
  return median_exact(x, n, tmp);
}

}  // namespace curv::detail
