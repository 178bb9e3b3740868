// Private to robust_kernels.cpp, which includes this file three times (no include guard): in
// namespace `base` with the SSE2 traits (x86-64's baseline), in namespace `avx2` compiled for AVX2
// and in namespace `avx512` compiled for AVX-512F. `Wide` names the vector traits of the
// inclusion; `Scalar` (one sample) serves the tails.
//
// Every kernel performs, per sample, the operations of the straightforward scalar loop on the same
// operands (IEEE additions, multiplications, divisions and square roots round the same in every
// lane as in a scalar register; no fused multiply-add is enabled), and adds each sum's terms in
// sample order into one accumulator, so the results do not depend on the vector width.

// The normal-equation terms of W samples with least-squares weights lw (zero terms where lw = 0:
// such a sample is skipped, and adding +0 to a sum that started at +0 changes nothing), and the
// cost terms ct, added sample after sample into the accumulators (T::add keeps that order).
// Unmasked (SampleView::finite): a zero weight times finite values already gives terms of +0 or
// -0, and adding either to a sum leaves its bits unchanged (a sum that starts at +0 never becomes
// -0 under round-to-nearest), so the mask that zeroes them can be left out.
template <class T, bool masked = true>
inline void add_terms(const SampleView& s, int i, typename T::V lw, typename T::V ct,
                      typename T::Acc& acc) {
  using V = typename T::V;
  const V u = T::load(s.dpu + i), v = T::load(s.dpv + i);
  const V du = T::load(s.dnu + i), dv = T::load(s.dnv + i);
  const V wu = lw * u, wv = lw * v;
  const V wuu = wu * u, wuv = wu * v, wvv = wv * v;
  if (masked) {
    const typename T::M k = T::nonzero(lw);
    const V t[8] = {T::keep(k, wuu),       T::keep(k, wuv),
                    T::keep(k, wuu + wvv), T::keep(k, wvv),
                    T::keep(k, wu * du),   T::keep(k, wv * du + wu * dv),
                    T::keep(k, wv * dv),   ct};
    T::add(acc, t);
  } else {
    const V t[8] = {wuu, wuv, wuu + wvv, wvv, wu * du, wv * du + wu * dv, wv * dv, ct};
    T::add(acc, t);
  }
}

template <class T>
inline void accumulate_block(const SampleView& s, int i, const double* w, bool scale,
                             typename T::Acc& acc) {
  typename T::V lw = T::load(w + i);
  if (scale && s.lscale) lw = lw * T::load(s.lscale + i);
  add_terms<T>(s, i, lw, T::set1(0.0), acc);
}

inline NormalEquations equations_of(const Sums& a) {
  return {a.a00, a.a01, a.a11, a.a22, a.b0, a.b1, a.b2};
}

inline NormalEquations accumulate_impl(const SampleView& sv, const double* w, bool scale) {
  const SampleView s = sv;
  typename Wide::Acc wacc = Wide::zero();
  int i = 0;
  for (; i + Wide::W <= s.n; i += Wide::W) accumulate_block<Wide>(s, i, w, scale, wacc);
  Scalar::Acc acc = Wide::sums(wacc);
  for (; i < s.n; ++i) accumulate_block<Scalar>(s, i, w, scale, acc);
  return equations_of(acc);
}

// Weights w = prior2 q^2 with q = sigma^2 / (sigma^2 + r^2) (0 beyond the cutoff), and when
// `sums` is given, the cost and the normal equations of w x lscale.
template <class T, bool with_sums, bool masked = true>
inline void weigh_block(const SampleView& s, int i, const double* r, typename T::V S2,
                        typename T::V LIM, bool cut, double* w, typename T::Acc& acc) {
  using V = typename T::V;
  const V ri = T::load(r + i);
  const V r2 = ri * ri;
  const V d = S2 + r2;
  const V q = S2 / d;
  V wi = T::load(s.prior2 + i) * q * q;
  if (cut) wi = T::drop(T::both(T::gt(ri, LIM), T::mask(s.cutmask + i)), wi);
  T::store(w + i, wi);
  if (with_sums) {
    const V ct = T::load(s.prior + i) * (r2 / d);
    V lw = wi;
    if (s.lscale) lw = lw * T::load(s.lscale + i);
    add_terms<T, masked>(s, i, lw, ct, acc);
  }
}

template <bool with_sums>
inline double weigh_impl(const SampleView& sv, const double* r, double sigma, double cutoff,
                         double* w, NormalEquations* eq) {
  const SampleView s = sv;
  const double s2 = sigma * sigma, lim = cutoff * sigma;
  const bool cut = cutoff > 0.0;
  int i = 0;
  typename Wide::Acc wacc = Wide::zero();
  {
    const typename Wide::V S2 = Wide::set1(s2), LIM = Wide::set1(lim);
    if (s.finite)
      for (; i + Wide::W <= s.n; i += Wide::W)
        weigh_block<Wide, with_sums, false>(s, i, r, S2, LIM, cut, w, wacc);
    else
      for (; i + Wide::W <= s.n; i += Wide::W)
        weigh_block<Wide, with_sums>(s, i, r, S2, LIM, cut, w, wacc);
  }
  Scalar::Acc acc = Wide::sums(wacc);
  for (; i < s.n; ++i) weigh_block<Scalar, with_sums>(s, i, r, s2, lim, cut, w, acc);
  if (eq) *eq = equations_of(acc);
  return acc.c;
}

// Residuals r = sqrt(|S dp - dn|^2 lscale), and when `with_cost` their cost at scale sigma.
template <class T, bool with_cost>
inline void residual_block(const SampleView& s, int i, typename T::V E, typename T::V F,
                           typename T::V G, typename T::V S2, double* r, double& c) {
  using V = typename T::V;
  const V u = T::load(s.dpu + i), v = T::load(s.dpv + i);
  const V ru = E * u + F * v - T::load(s.dnu + i);
  const V rv = F * u + G * v - T::load(s.dnv + i);
  V x = ru * ru + rv * rv;
  if (s.lscale) x = x * T::load(s.lscale + i);
  const V ri = T::sqrt(x);
  T::store(r + i, ri);
  if (with_cost) {
    const V r2 = ri * ri;
    alignas(64) double t[T::W];
    T::spill(T::load(s.prior + i) * (r2 / (S2 + r2)), t);
    for (int j = 0; j < T::W; ++j) c += t[j];
  }
}

template <bool with_cost>
inline double residuals_impl(const SampleView& sv, double e, double f, double g, double sigma,
                             double* r) {
  const SampleView s = sv;
  const double s2 = sigma * sigma;
  double c = 0.0;
  int i = 0;
  {
    const typename Wide::V E = Wide::set1(e), F = Wide::set1(f), G = Wide::set1(g),
                           S2 = Wide::set1(s2);
    for (; i + Wide::W <= s.n; i += Wide::W)
      residual_block<Wide, with_cost>(s, i, E, F, G, S2, r, c);
  }
  for (; i < s.n; ++i) residual_block<Scalar, with_cost>(s, i, e, f, g, s2, r, c);
  return c;
}

// One branch-free pass over x[0..n): counts[j] = the number of values below t[j] (j <= kBins, t
// increasing) and counts[kBins + 1] = the number of values <= t[kBins]; returns whether a NaN
// occurs.
inline bool count_impl(const double* x, int n, const double* t, int* counts) {
  using C = typename Wide::Count;
  C c[kBins + 2];
  for (auto& q : c) q = Wide::count_zero();
  typename Wide::M un = Wide::no();
  int i = 0;
  for (; i + Wide::W <= n; i += Wide::W) {
    const typename Wide::V v = Wide::load(x + i);
    for (int j = 0; j <= kBins; ++j) c[j] = Wide::count(c[j], Wide::lt(v, Wide::set1(t[j])));
    c[kBins + 1] = Wide::count(c[kBins + 1], Wide::le(v, Wide::set1(t[kBins])));
    un = Wide::either(un, Wide::unordered(v));
  }
  for (int j = 0; j < kBins + 2; ++j) counts[j] = Wide::total(c[j]);
  bool nan = Wide::any(un);
  for (; i < n; ++i) {
    const double v = x[i];
    for (int j = 0; j <= kBins; ++j) counts[j] += v < t[j];
    counts[kBins + 1] += v <= t[kBins];
    nan |= v != v;
  }
  return nan;
}

// The values of x[0..n) in [lo, hi) into `out`, in order, without a branch on them (out has room
// for their number + Wide::W values: a block writes a whole register); returns their number.
inline int gather_impl(const double* x, int n, double lo, double hi, double* out) {
  int m = 0, i = 0;
  const typename Wide::V LO = Wide::set1(lo), HI = Wide::set1(hi);
  for (; i + Wide::W <= n; i += Wide::W) {
    const typename Wide::V v = Wide::load(x + i);
    m += Wide::compress(v, Wide::both(Wide::ge(v, LO), Wide::lt(v, HI)), out + m);
  }
  for (; i < n; ++i) m += Scalar::compress(x[i], x[i] >= lo && x[i] < hi, out + m);
  return m;
}

// The section 3 model sums (robust_kernels.h, model_sums): the terms in the order the scalar loop
// forms them, (w dx) dx, (w dx) dy, (w dy) dy, (w dn) dx, (w dn) dy; the ninth sum rides alone.
template <class T>
inline void model_block(const SampleView& s, int i, const double* w, typename T::Acc& acc,
                        double& last) {
  using V = typename T::V;
  V lw = T::load(w + i);
  if (s.lscale) lw = lw * T::load(s.lscale + i);
  const typename T::M k = T::nonzero(lw);
  const V x = T::load(s.dpu + i), y = T::load(s.dpv + i);
  const V wx = lw * x, wy = lw * y;
  const V cu = lw * T::load(s.dnu + i), cv = lw * T::load(s.dnv + i), cw = lw * T::load(s.dnw + i);
  const V t[8] = {T::keep(k, wx * x), T::keep(k, wx * y), T::keep(k, wy * y), T::keep(k, cu * x),
                  T::keep(k, cu * y), T::keep(k, cv * x), T::keep(k, cv * y), T::keep(k, cw * x)};
  T::add(acc, t);
  alignas(64) double l[T::W];
  T::spill(T::keep(k, cw * y), l);
  for (int j = 0; j < T::W; ++j) last += l[j];
}

inline void model_sums_impl(const SampleView& sv, const double* w, double* out) {
  const SampleView s = sv;
  typename Wide::Acc wacc = Wide::zero();
  double last = 0.0;
  int i = 0;
  for (; i + Wide::W <= s.n; i += Wide::W) model_block<Wide>(s, i, w, wacc, last);
  Scalar::Acc acc = Wide::sums(wacc);
  for (; i < s.n; ++i) model_block<Scalar>(s, i, w, acc, last);
  const double r[9] = {acc.a00, acc.a01, acc.a11, acc.a22, acc.b0, acc.b1, acc.b2, acc.c, last};
  for (int j = 0; j < 9; ++j) out[j] = r[j];
}

inline void divide_impl(const double* a, const double* b, int n, double* out) {
  int i = 0;
  for (; i + Wide::W <= n; i += Wide::W)
    Wide::store(out + i, Wide::load(a + i) / Wide::load(b + i));
  for (; i < n; ++i) out[i] = a[i] / b[i];
}

// The largest value of x[0..n) below `limit` (-inf when none); x holds no NaN.
inline double max_below_impl(const double* x, int n, double limit) {
  const double none = -std::numeric_limits<double>::infinity();
  typename Wide::V best = Wide::set1(none);
  const typename Wide::V L = Wide::set1(limit), NONE = Wide::set1(none);
  int i = 0;
  for (; i + Wide::W <= n; i += Wide::W) {
    const typename Wide::V v = Wide::load(x + i);
    best = Wide::max(best, Wide::pick(Wide::lt(v, L), v, NONE));
  }
  alignas(64) double b[Wide::W];
  Wide::spill(best, b);
  double m = none;
  for (int j = 0; j < Wide::W; ++j) m = std::max(m, b[j]);
  for (; i < n; ++i)
    if (x[i] < limit) m = std::max(m, x[i]);
  return m;
}
