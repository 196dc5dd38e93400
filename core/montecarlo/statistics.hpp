// Statistics of a campaign's metric values, each a plain function on plain
// data so that it can be checked against known answers.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ftclab {

inline constexpr double kZ95 = 1.959963984540054;  // standard normal 97.5% quantile

struct Interval {
  double lo, hi;  // NaN, NaN when undefined
  double halfwidth() const { return 0.5 * (hi - lo); }
};

// Wilson score interval for a binomial proportion (successes out of n), at
// the two-sided level of z (default 95%). n = 0 gives NaN.
Interval wilson_interval(long long successes, long long n, double z = kZ95);

// One-sided confidence statements (a validation's success probability, a
// quantile constraint), at `confidence` (0.95 unless told otherwise).

// Clopper-Pearson one-sided lower confidence bound on a success probability
// from `successes` of `n` independent runs: the p at which
// P(Binomial(n, p) >= successes) = 1 - confidence, i.e. the
// (1 - confidence)-quantile of Beta(successes, n - successes + 1). 0 without
// successes; (1 - confidence)^(1/n) when every run succeeded; NaN for n = 0.
double clopper_pearson_lower(long long successes, long long n, double confidence = 0.95);

// Distribution-free one-sided confidence bounds on the p-quantile xi_p of a
// continuous distribution from the order statistics X_(1) <= ... <= X_(n) of
// n independent samples, as 1-based ranks:
//   upper: the smallest k with P(Binomial(n, p) <= k - 1) >= confidence, so
//          that P(X_(k) >= xi_p) >= confidence;
//   lower: the largest k with P(Binomial(n, p) >= k) >= confidence, so that
//          P(X_(k) <= xi_p) >= confidence.
// 0 when no rank of n samples gives that confidence (for the upper bound:
// n < min_samples_for_quantile_bound(p, confidence)).
long long quantile_upper_rank(long long n, double p, double confidence = 0.95);
long long quantile_lower_rank(long long n, double p, double confidence = 0.95);
// The fewest samples whose maximum bounds xi_p from above (and whose minimum
// bounds xi_{1-p} from below) at `confidence`: ceil(log(1 - confidence) / log p).
// The same count claims P(success) >= p when no run fails (p 0.95: 59).
long long min_samples_for_quantile_bound(double p, double confidence = 0.95);

// Quantile p in [0, 1] of ascending `sorted` values by linear interpolation
// between order statistics (Hyndman-Fan type 7, R's and NumPy's default):
// h = (n - 1) p, x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]).
// NaN for an empty input.
double quantile_sorted(const std::vector<double>& sorted, double p);

// Conditional value at risk of the upper tail: the mean of the largest
// k = ceil((1 - level) n) values, at least one (level 0.95: the worst 5%).
double cvar_upper_sorted(const std::vector<double>& sorted, double level = 0.95);

// Summary of one metric; NaN values are left out and counted.
struct Describe {
  std::size_t count = 0;      // finite values used
  std::size_t nan_count = 0;  // left out (undefined, e.g. a diverged run's error)
  double mean, std, min, p05, p50, p90, p95, p99, max, cvar95;  // std: sample (n - 1); NaN when undefined
};
Describe describe(const std::vector<double>& values);

// Ranks 1..n with ties given their average rank.
std::vector<double> average_ranks(const std::vector<double>& values);

// Spearman's rank correlation: Pearson's correlation of the average ranks,
// over the pairs where both values are finite. NaN for fewer than 3 pairs or
// a constant variable.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

// Mean of paired differences d_k with its 95% Student-t interval
// (mean +- t_{0.975, n-1} s / sqrt(n)); n < 2 gives a NaN interval.
struct MeanInterval {
  std::size_t n = 0;
  double mean;
  Interval ci95;
};
MeanInterval mean_with_interval(const std::vector<double>& d);

// Paired comparison of controllers a and b on the same samples.
//   error_a/b: max_error_after_settle per common sample (NaN = diverged,
//   worse than any finite value; two NaN tie).
//   success_a/b: success per common sample.
struct PairedComparison {
  std::size_t common = 0;
  double a_better_error, b_better_error, tie_error;  // fractions of common samples
  MeanInterval error_difference;                     // a - b, on samples where both are finite
  double a_only_success, b_only_success, both_success, neither_success;  // fractions
  MeanInterval success_difference;                                      // a - b (0/1 each)
};
PairedComparison compare_paired(const std::vector<double>& error_a, const std::vector<double>& error_b,
                                const std::vector<bool>& success_a, const std::vector<bool>& success_b);

// Bin index of x over `bins` equal bins of [lo, hi] (log-spaced when `log`);
// values outside go to the end bins.
int bin_index(double x, double lo, double hi, int bins, bool log);

}  // namespace ftclab
