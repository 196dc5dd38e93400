#include "core/montecarlo/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/beta.hpp>

namespace ftclab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_of(const std::vector<double>& v) {
  // Sum in index order: the same inputs give the same bits whatever the threads.
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

void check_confidence(long long n, double p, double confidence) {
  if (n < 0 || !(p >= 0 && p <= 1) || !(confidence > 0 && confidence < 1))
    throw std::invalid_argument("confidence bound: needs n >= 0, p in [0, 1], confidence in (0, 1)");
}

}  // namespace

double clopper_pearson_lower(long long successes, long long n, double confidence) {
  check_confidence(n, 0.5, confidence);
  if (successes < 0 || successes > n) throw std::invalid_argument("clopper_pearson_lower: successes outside [0, n]");
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  if (successes == 0) return 0.0;
  if (successes == n) return std::pow(1 - confidence, 1.0 / static_cast<double>(n));  // exact, and Beta(n, 1)'s quantile
  return boost::math::ibeta_inv(static_cast<double>(successes), static_cast<double>(n - successes + 1), 1 - confidence);
}

long long quantile_upper_rank(long long n, double p, double confidence) {
  check_confidence(n, p, confidence);
  if (n == 0 || p >= 1) return 0;
  const boost::math::binomial_distribution<double> b(static_cast<double>(n), p);
  // P(B <= k - 1) grows with k: start below the mean and walk up.
  long long k = std::max<long long>(1, static_cast<long long>(std::floor(static_cast<double>(n) * p)) - 1);
  while (k > 1 && boost::math::cdf(b, static_cast<double>(k - 2)) >= confidence) --k;
  for (; k <= n; ++k)
    if (boost::math::cdf(b, static_cast<double>(k - 1)) >= confidence) return k;
  return 0;
}

long long quantile_lower_rank(long long n, double p, double confidence) {
  check_confidence(n, p, confidence);
  if (n == 0 || p <= 0) return 0;
  // By symmetry: X_(k) <= xi_p with P(B(n, p) >= k) = P(B(n, 1 - p) <= n - k),
  // the upper bound of xi_{1-p} of -X read from the other end.
  const long long k_up = quantile_upper_rank(n, 1 - p, confidence);
  return k_up == 0 ? 0 : n + 1 - k_up;
}

long long min_samples_for_quantile_bound(double p, double confidence) {
  check_confidence(1, p, confidence);
  if (p <= 0) return 1;
  if (p >= 1) return std::numeric_limits<long long>::max();
  // The smallest n with p^n <= 1 - confidence; the guard keeps rounding honest.
  auto n = static_cast<long long>(std::ceil(std::log(1 - confidence) / std::log(p)));
  while (n > 1 && std::pow(p, static_cast<double>(n - 1)) <= 1 - confidence) --n;
  while (std::pow(p, static_cast<double>(n)) > 1 - confidence) ++n;
  return n;
}

Interval wilson_interval(long long successes, long long n, double z) {
  if (n <= 0) return {kNaN, kNaN};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  // The ends are exact at 0 and n successes (rounding would leave 1 - 1 ulp).
  return {successes <= 0 ? 0.0 : std::max(0.0, centre - half), successes >= n ? 1.0 : std::min(1.0, centre + half)};
}

double quantile_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double h = static_cast<double>(sorted.size() - 1) * std::clamp(p, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

double cvar_upper_sorted(const std::vector<double>& sorted, double level) {
  if (sorted.empty()) return kNaN;
  const std::size_t n = sorted.size();
  // ceil((1 - level) n) with a guard against 0.05 * 100 = 5.000000000000001.
  auto k = static_cast<std::size_t>(std::ceil((1.0 - level) * static_cast<double>(n) - 1e-9));
  k = std::clamp<std::size_t>(k, 1, n);
  double s = 0.0;
  for (std::size_t i = n - k; i < n; ++i) s += sorted[i];
  return s / static_cast<double>(k);
}

Describe describe(const std::vector<double>& values) {
  Describe d;
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values) {
    if (std::isnan(x)) ++d.nan_count;
    else v.push_back(x);
  }
  d.count = v.size();
  if (v.empty()) {
    d.mean = d.std = d.min = d.p05 = d.p50 = d.p90 = d.p95 = d.p99 = d.max = d.cvar95 = kNaN;
    return d;
  }
  d.mean = mean_of(v);
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - d.mean) * (x - d.mean);
    d.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  } else {
    d.std = kNaN;
  }
  std::sort(v.begin(), v.end());
  d.min = v.front();
  d.max = v.back();
  d.p05 = quantile_sorted(v, 0.05);
  d.p50 = quantile_sorted(v, 0.50);
  d.p90 = quantile_sorted(v, 0.90);
  d.p95 = quantile_sorted(v, 0.95);
  d.p99 = quantile_sorted(v, 0.99);
  d.cvar95 = cvar_upper_sorted(v, 0.95);
  return d;
}

std::vector<double> average_ranks(const std::vector<double>& values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && values[order[j + 1]] == values[order[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + j) + 1.0;  // mean of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = r;
    i = j + 1;
  }
  return ranks;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("spearman: x and y differ in length");
  std::vector<double> a, b;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      a.push_back(x[i]);
      b.push_back(y[i]);
    }
  }
  if (a.size() < 3) return kNaN;
  const std::vector<double> ra = average_ranks(a), rb = average_ranks(b);
  const double ma = mean_of(ra), mb = mean_of(rb);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  if (saa == 0.0 || sbb == 0.0) return kNaN;
  return sab / std::sqrt(saa * sbb);
}

MeanInterval mean_with_interval(const std::vector<double>& d) {
  MeanInterval m;
  m.n = d.size();
  m.mean = d.empty() ? kNaN : mean_of(d);
  m.ci95 = {kNaN, kNaN};
  if (d.size() < 2) return m;
  double ss = 0.0;
  for (double x : d) ss += (x - m.mean) * (x - m.mean);
  const double s = std::sqrt(ss / static_cast<double>(d.size() - 1));
  const boost::math::students_t t(static_cast<double>(d.size() - 1));
  const double half = boost::math::quantile(t, 0.975) * s / std::sqrt(static_cast<double>(d.size()));
  m.ci95 = {m.mean - half, m.mean + half};
  return m;
}

PairedComparison compare_paired(const std::vector<double>& error_a, const std::vector<double>& error_b,
                                const std::vector<bool>& success_a, const std::vector<bool>& success_b) {
  const std::size_t n = error_a.size();
  if (error_b.size() != n || success_a.size() != n || success_b.size() != n)
    throw std::invalid_argument("compare_paired: inputs differ in length");
  PairedComparison c;
  c.common = n;
  std::size_t a_err = 0, b_err = 0, tie = 0, a_only = 0, b_only = 0, both = 0, neither = 0;
  std::vector<double> err_diff, succ_diff;
  succ_diff.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double ea = error_a[i], eb = error_b[i];
    const bool na = std::isnan(ea), nb = std::isnan(eb);
    if (na && nb) ++tie;
    else if (na) ++b_err;
    else if (nb) ++a_err;
    else {
      if (ea < eb) ++a_err;
      else if (eb < ea) ++b_err;
      else ++tie;
      err_diff.push_back(ea - eb);
    }
    const bool sa = success_a[i], sb = success_b[i];
    if (sa && sb) ++both;
    else if (sa) ++a_only;
    else if (sb) ++b_only;
    else ++neither;
    succ_diff.push_back((sa ? 1.0 : 0.0) - (sb ? 1.0 : 0.0));
  }
  const auto frac = [n](std::size_t k) { return n == 0 ? kNaN : static_cast<double>(k) / static_cast<double>(n); };
  c.a_better_error = frac(a_err);
  c.b_better_error = frac(b_err);
  c.tie_error = frac(tie);
  c.error_difference = mean_with_interval(err_diff);
  c.a_only_success = frac(a_only);
  c.b_only_success = frac(b_only);
  c.both_success = frac(both);
  c.neither_success = frac(neither);
  c.success_difference = mean_with_interval(succ_diff);
  return c;
}

int bin_index(double x, double lo, double hi, int bins, bool log) {
  double t;
  if (log) t = (std::log(x) - std::log(lo)) / (std::log(hi) - std::log(lo));
  else t = (x - lo) / (hi - lo);
  if (!(hi > lo) || std::isnan(t)) return 0;
  const double k = std::floor(t * bins);
  return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(bins - 1)));
}

}  // namespace ftclab
