#include "curv/eval/compare.h"

#include "curv/core/error.h"
#include "curv/io/write.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace curv {

namespace {

double percentile_sorted(const std::vector<double>& sorted, double pct) {
  if (sorted.empty()) return 0.0;
  const double pos = pct / 100.0 * static_cast<double>(sorted.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(sorted.size() - 1, i + 1);
  const double t = pos - static_cast<double>(i);
  return (1 - t) * sorted[i] + t * sorted[j];
}

Distribution distribution(std::vector<double> x) {
  Distribution d;
  std::sort(x.begin(), x.end());
  for (size_t k = 0; k < kComparePercentiles.size(); ++k)
    d.percentile[k] = percentile_sorted(x, kComparePercentiles[k]);
  if (!x.empty()) d.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  return d;
}

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<int> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
  std::vector<double> r(x.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + j);
    for (size_t k = i; k <= j; ++k) r[order[k]] = avg;
    i = j + 1;
  }
  return r;
}

}  // namespace

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return 0.0;
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n;
  const double mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  if (saa <= 0 || sbb <= 0) return 0.0;
  return sab / std::sqrt(saa * sbb);
}

Comparison compare_fields(const std::vector<std::string>& names,
                          const std::vector<CurvatureField>& fields,
                          const std::vector<double>& seconds, const ComparisonOptions& options) {
  if (fields.empty() || names.size() != fields.size() || seconds.size() != fields.size())
    throw UsageError("compare_fields: one name, field and time per method are required");
  const int nv = fields.front().size();
  for (const auto& f : fields)
    if (f.size() != nv) throw UsageError("compare_fields: fields of different sizes");
  if (options.reference < 0 || options.reference >= static_cast<int>(fields.size()))
    throw UsageError("compare_fields: reference index out of range");

  Comparison c;
  const CurvatureField& ref = fields[options.reference];
  {
    std::vector<double> mag;
    for (const auto& v : ref.vertices)
      if (status_has_estimate(v.status)) mag.push_back(std::max(std::abs(v.k1), std::abs(v.k2)));
    std::sort(mag.begin(), mag.end());
    c.threshold_value = options.threshold * percentile_sorted(mag, 95);
  }
  for (size_t m = 0; m < fields.size(); ++m) {
    MethodSummary s;
    s.method = names[m];
    s.seconds = seconds[m];
    std::vector<double> k1, k2, h;
    int both = 0, differ = 0;
    for (int i = 0; i < nv; ++i) {
      const auto& v = fields[m].vertices[i];
      if (!status_has_estimate(v.status)) continue;
      ++s.estimated;
      k1.push_back(v.k1);
      k2.push_back(v.k2);
      h.push_back(v.mean());
      const auto& r = ref.vertices[i];
      if (!status_has_estimate(r.status)) continue;
      ++both;
      if (std::abs(v.k1 - r.k1) > c.threshold_value || std::abs(v.k2 - r.k2) > c.threshold_value ||
          std::abs(v.mean() - r.mean()) > c.threshold_value)
        ++differ;
    }
    s.k1 = distribution(std::move(k1));
    s.k2 = distribution(std::move(k2));
    s.mean = distribution(std::move(h));
    s.differs_fraction = both ? static_cast<double>(differ) / both : 0.0;
    c.methods.push_back(std::move(s));
  }
  const size_t n = fields.size();
  c.rank_correlation.assign(n, std::vector<double>(n, 1.0));
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b) {
      std::vector<double> x, y;
      for (int i = 0; i < nv; ++i) {
        const auto& va = fields[a].vertices[i];
        const auto& vb = fields[b].vertices[i];
        if (status_has_estimate(va.status) && status_has_estimate(vb.status)) {
          x.push_back(va.mean());
          y.push_back(vb.mean());
        }
      }
      c.rank_correlation[a][b] = c.rank_correlation[b][a] = spearman(x, y);
    }
  return c;
}

std::string comparison_csv(const Comparison& c, bool seconds,
                           const std::vector<AccuracyStats>* accuracy) {
  if (accuracy && accuracy->size() != c.methods.size())
    throw UsageError("comparison_csv: one accuracy entry per method is needed");
  std::string s =
      seconds ? "method,seconds,estimated,differs_fraction" : "method,estimated,differs_fraction";
  for (const char* q : {"k1", "k2", "mean"}) {
    for (double p : kComparePercentiles)
      s += std::string(",") + q + "_p" + std::to_string(static_cast<int>(p));
    s += std::string(",") + q + "_mean";
  }
  for (const auto& m : c.methods) s += ",spearman_" + m.method;
  if (accuracy) s += ",rms_k1,rms_k2,rms_mean,gross_fraction,failed,normal_error_mean_deg";
  s += "\n";
  auto add = [&s](double x) {
    s += ',';
    append_number(s, x);
  };
  for (size_t i = 0; i < c.methods.size(); ++i) {
    const MethodSummary& m = c.methods[i];
    s += m.method;
    if (seconds) add(m.seconds);
    s += "," + std::to_string(m.estimated);
    add(m.differs_fraction);
    for (const Distribution* d : {&m.k1, &m.k2, &m.mean}) {
      for (double v : d->percentile) add(v);
      add(d->mean);
    }
    for (double r : c.rank_correlation[i]) add(r);
    if (accuracy) {
      const AccuracyStats& a = (*accuracy)[i];
      for (double x : {a.rms_k1, a.rms_k2, a.rms_mean, a.gross_fraction}) add(x);
      s += "," + std::to_string(a.failed);
      add(a.normal_error_mean_deg);
    }
    s += "\n";
  }
  return s;
}

}  // namespace curv
