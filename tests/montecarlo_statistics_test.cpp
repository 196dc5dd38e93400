// Statistics on synthetic data with known answers: published Wilson
// intervals, R's type-7 quantiles, CVaR by hand, Spearman as scipy computes
// it (average ranks for ties), Student-t intervals, paired comparisons.
#include "core/montecarlo/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace ftclab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Wilson, PublishedIntervals) {
  // Newcombe (1998), Statistics in Medicine 17:857, table I, method 3.
  Interval i = wilson_interval(81, 263);
  EXPECT_NEAR(i.lo, 0.2553, 5e-5);
  EXPECT_NEAR(i.hi, 0.3662, 5e-5);
  i = wilson_interval(15, 148);
  EXPECT_NEAR(i.lo, 0.0624, 5e-5);
  EXPECT_NEAR(i.hi, 0.1605, 5e-5);
  i = wilson_interval(0, 20);
  EXPECT_EQ(i.lo, 0.0);
  EXPECT_NEAR(i.hi, 0.1611, 5e-5);
  i = wilson_interval(1, 29);
  EXPECT_NEAR(i.lo, 0.0061, 5e-5);
  EXPECT_NEAR(i.hi, 0.1718, 5e-5);
}

TEST(Wilson, ClosedFormsAndEdges) {
  // All successes: [n / (n + z^2), 1].
  const Interval all = wilson_interval(10, 10);
  EXPECT_NEAR(all.lo, 10 / (10 + kZ95 * kZ95), 1e-12);
  EXPECT_EQ(all.hi, 1.0);
  // Half: symmetric about 0.5.
  const Interval half = wilson_interval(50, 100);
  EXPECT_NEAR(half.lo + half.hi, 1.0, 1e-12);
  EXPECT_NEAR(half.halfwidth(), kZ95 / (1 + kZ95 * kZ95 / 100) * std::sqrt(0.25 / 100 + kZ95 * kZ95 / 40000), 1e-12);
  const Interval none = wilson_interval(0, 0);
  EXPECT_TRUE(std::isnan(none.lo) && std::isnan(none.hi));
  EXPECT_FALSE(none.halfwidth() <= 0.5);  // an undefined interval never satisfies a stop rule
}

TEST(Quantile, Type7AsInR) {
  std::vector<double> x(10);
  std::iota(x.begin(), x.end(), 1.0);  // R: quantile(1:10, c(0, .05, .5, .9, .99, 1))
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.05), 1.45);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.9), 9.1);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.99), 9.91);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(quantile_sorted({3.0}, 0.37), 3.0);
  EXPECT_TRUE(std::isnan(quantile_sorted({}, 0.5)));
  // Uneven spacing: quantile(c(0, 1, 10, 100), .5) = 5.5, .75 -> 32.5
  EXPECT_DOUBLE_EQ(quantile_sorted({0, 1, 10, 100}, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(quantile_sorted({0, 1, 10, 100}, 0.75), 32.5);
}

TEST(Cvar, MeanOfTheWorstFivePercent) {
  std::vector<double> x(100);
  std::iota(x.begin(), x.end(), 1.0);
  EXPECT_DOUBLE_EQ(cvar_upper_sorted(x), 98.0);  // mean of 96..100
  x.resize(20);
  EXPECT_DOUBLE_EQ(cvar_upper_sorted(x), 20.0);  // 5% of 20 is one sample
  x.resize(21);
  x[20] = 21;
  EXPECT_DOUBLE_EQ(cvar_upper_sorted(x), 20.5);  // ceil(1.05) = 2 samples
  EXPECT_DOUBLE_EQ(cvar_upper_sorted({7.0}), 7.0);
  EXPECT_DOUBLE_EQ(cvar_upper_sorted({1, 2, 3, 4}, 0.5), 3.5);
}

TEST(Describe, LeavesOutAndCountsNaN) {
  const Describe d = describe({4, kNaN, 1, 3, 2, kNaN});
  EXPECT_EQ(d.count, 4u);
  EXPECT_EQ(d.nan_count, 2u);
  EXPECT_DOUBLE_EQ(d.mean, 2.5);
  EXPECT_DOUBLE_EQ(d.std, std::sqrt(5.0 / 3.0));
  EXPECT_EQ(d.min, 1);
  EXPECT_EQ(d.max, 4);
  EXPECT_DOUBLE_EQ(d.p50, 2.5);
  EXPECT_DOUBLE_EQ(d.p05, 1.15);
  EXPECT_DOUBLE_EQ(d.cvar95, 4.0);
  const Describe e = describe({kNaN});
  EXPECT_EQ(e.count, 0u);
  EXPECT_TRUE(std::isnan(e.mean) && std::isnan(e.p50) && std::isnan(e.cvar95));
  EXPECT_TRUE(std::isnan(describe({1.0}).std));
}

TEST(Spearman, AverageRanksAndKnownCorrelations) {
  EXPECT_EQ(average_ranks({10, 20, 20, 30}), (std::vector<double>{1, 2.5, 2.5, 4}));
  EXPECT_EQ(average_ranks({3, 1, 3, 3}), (std::vector<double>{3, 1, 3, 3}));
  // Monotone but nonlinear: exactly +-1.
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4, 5}, {1, 8, 27, 64, 125}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4, 5}, {5, 3, 2, 1, -9}), -1.0);
  // scipy.stats.spearmanr([1,2,3,4,5], [5,6,7,8,7]) = 0.8207826816681233 (ties in y).
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 0.8207826816681233, 1e-15);
  // Pairs with a NaN are left out.
  EXPECT_NEAR(spearman({1, 2, kNaN, 3, 4, 5}, {5, 6, 1, 7, 8, 7}), 0.8207826816681233, 1e-15);
  EXPECT_TRUE(std::isnan(spearman({1, 2, 3}, {4, 4, 4})));  // constant
  EXPECT_TRUE(std::isnan(spearman({1, 2}, {1, 2})));        // too few
  EXPECT_THROW(spearman({1, 2, 3}, {1, 2}), std::invalid_argument);
}

TEST(MeanInterval, StudentT) {
  // mean 3, s = sqrt(2.5), t(0.975, 4) = 2.7764451051977987
  const MeanInterval m = mean_with_interval({1, 2, 3, 4, 5});
  EXPECT_EQ(m.n, 5u);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  const double half = 2.7764451051977987 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_NEAR(m.ci95.lo, 3.0 - half, 1e-12);
  EXPECT_NEAR(m.ci95.hi, 3.0 + half, 1e-12);
  const MeanInterval one = mean_with_interval({2.0});
  EXPECT_EQ(one.mean, 2.0);
  EXPECT_TRUE(std::isnan(one.ci95.lo));
}

TEST(Paired, CountsWinsAndDifferencesOnCommonSamples) {
  // a diverged on sample 2 (worse), b on sample 3; both finite on 0 and 1.
  const PairedComparison p = compare_paired({0.1, 0.2, kNaN, 0.5, kNaN}, {0.2, 0.1, 0.3, kNaN, kNaN},
                                            {true, false, false, true, false}, {true, true, false, false, false});
  EXPECT_EQ(p.common, 5u);
  EXPECT_DOUBLE_EQ(p.a_better_error, 2.0 / 5);  // samples 0 and 3
  EXPECT_DOUBLE_EQ(p.b_better_error, 2.0 / 5);  // samples 1 and 2
  EXPECT_DOUBLE_EQ(p.tie_error, 1.0 / 5);       // both diverged
  EXPECT_EQ(p.error_difference.n, 2u);
  EXPECT_NEAR(p.error_difference.mean, 0.0, 1e-17);
  EXPECT_DOUBLE_EQ(p.both_success, 0.2);
  EXPECT_DOUBLE_EQ(p.a_only_success, 0.2);
  EXPECT_DOUBLE_EQ(p.b_only_success, 0.2);
  EXPECT_DOUBLE_EQ(p.neither_success, 0.4);
  EXPECT_EQ(p.success_difference.n, 5u);
  EXPECT_DOUBLE_EQ(p.success_difference.mean, 0.0);

  // A constant offset: a is better everywhere by exactly 0.25, a zero-width interval.
  const PairedComparison q = compare_paired({0.25, 0.5, 0.75}, {0.5, 0.75, 1.0}, {true, true, true}, {true, true, false});
  EXPECT_DOUBLE_EQ(q.a_better_error, 1.0);
  EXPECT_DOUBLE_EQ(q.error_difference.mean, -0.25);
  EXPECT_DOUBLE_EQ(q.error_difference.ci95.lo, -0.25);
  EXPECT_DOUBLE_EQ(q.error_difference.ci95.hi, -0.25);
  EXPECT_NEAR(q.success_difference.mean, 1.0 / 3, 1e-15);
  EXPECT_THROW(compare_paired({1}, {1, 2}, {true}, {true}), std::invalid_argument);
}

// P(Binomial(n, p) <= k) by a direct sum of the probabilities in long double
// (log-gamma coefficients): an independent check of Boost's cdf and beta inverse.
long double binomial_cdf(long long n, double p, long long k) {
  if (k < 0) return 0;
  long double sum = 0;
  for (long long i = 0; i <= std::min(k, n); ++i) {
    const long double log_term = std::lgamma(static_cast<long double>(n) + 1) - std::lgamma(static_cast<long double>(i) + 1) -
                                 std::lgamma(static_cast<long double>(n - i) + 1) + i * std::log(static_cast<long double>(p)) +
                                 (n - i) * std::log1p(-static_cast<long double>(p));
    sum += std::exp(log_term);
  }
  return sum;
}

// The Clopper-Pearson lower bound by bisection on P(B(n, p) >= k) = 1 - confidence.
double clopper_pearson_by_bisection(long long k, long long n, double confidence) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (1 - binomial_cdf(n, mid, k - 1) < 1 - confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(ClopperPearson, AgreesWithTheBinomialTail) {
  for (const auto& [k, n] : std::vector<std::pair<long long, long long>>{{1, 1}, {3, 10}, {5, 10}, {9, 10}, {10, 10}, {57, 59},
                                                                         {90, 100}, {950, 1000}, {999, 1000}, {1, 1000}}) {
    for (double confidence : {0.9, 0.95, 0.99}) {
      const double lower = clopper_pearson_lower(k, n, confidence);
      EXPECT_NEAR(lower, clopper_pearson_by_bisection(k, n, confidence), 1e-9) << k << " of " << n << " at " << confidence;
      // The defining property: at the bound, k or more successes have probability 1 - confidence.
      EXPECT_NEAR(static_cast<double>(1 - binomial_cdf(n, lower, k - 1)), 1 - confidence, 1e-9);
    }
  }
}

TEST(ClopperPearson, ClosedFormsAndTheRuleOf59) {
  EXPECT_EQ(clopper_pearson_lower(0, 10), 0.0);
  EXPECT_TRUE(std::isnan(clopper_pearson_lower(0, 0)));
  // Every run succeeded: (1 - confidence)^(1/n); 59 runs are the fewest that claim 0.95.
  EXPECT_DOUBLE_EQ(clopper_pearson_lower(20, 20), std::pow(0.05, 1.0 / 20));
  EXPECT_GE(clopper_pearson_lower(59, 59), 0.95);
  EXPECT_LT(clopper_pearson_lower(58, 58), 0.95);
  EXPECT_EQ(min_samples_for_quantile_bound(0.95), 59);
  EXPECT_EQ(min_samples_for_quantile_bound(0.99), 299);
  EXPECT_EQ(min_samples_for_quantile_bound(0.9), 29);
  EXPECT_EQ(min_samples_for_quantile_bound(0.99, 0.99), 459);
  // Published: R's binom.test(5, 10, alternative = "greater") gives 0.2224411.
  EXPECT_NEAR(clopper_pearson_lower(5, 10), 0.2224411, 1e-7);
  EXPECT_THROW(clopper_pearson_lower(11, 10), std::invalid_argument);
  EXPECT_THROW(clopper_pearson_lower(1, 10, 1.0), std::invalid_argument);
}

TEST(QuantileBounds, RanksFromTheBinomialDistribution) {
  // n = 20, median: P(B <= 13) = 0.9423, P(B <= 14) = 0.9793, so X_(15) bounds
  // it from above; P(B >= 7) = 0.9423, P(B >= 6) = 0.9793, so X_(6) from below.
  EXPECT_EQ(quantile_upper_rank(20, 0.5), 15);
  EXPECT_EQ(quantile_lower_rank(20, 0.5), 6);
  // The 0.99-quantile needs 299 samples for the maximum to bound it.
  EXPECT_EQ(quantile_upper_rank(298, 0.99), 0);
  EXPECT_EQ(quantile_upper_rank(299, 0.99), 299);
  EXPECT_EQ(quantile_upper_rank(64, 0.99), 0);
  EXPECT_EQ(quantile_lower_rank(299, 0.01), 1);
  EXPECT_EQ(quantile_lower_rank(298, 0.01), 0);
  for (long long n : {10LL, 59LL, 64LL, 200LL, 1000LL, 5000LL})
    for (double p : {0.05, 0.5, 0.9, 0.95, 0.99})
      for (double confidence : {0.9, 0.95}) {
        const long long k = quantile_upper_rank(n, p, confidence);
        if (k == 0) {
          EXPECT_LT(binomial_cdf(n, p, n - 1), confidence) << n << " " << p;  // not even X_(n)
          continue;
        }
        EXPECT_GE(binomial_cdf(n, p, k - 1), confidence) << n << " " << p;  // X_(k) covers
        EXPECT_LT(binomial_cdf(n, p, k - 2), confidence) << n << " " << p;  // X_(k-1) does not: the smallest
        const long long j = quantile_lower_rank(n, p, confidence);
        if (j > 0) {
          EXPECT_GE(1 - binomial_cdf(n, p, j - 1), confidence) << n << " " << p;
          EXPECT_LT(1 - binomial_cdf(n, p, j), confidence) << n << " " << p;  // the largest
        }
      }
}

TEST(QuantileBounds, CoverTheTrueQuantileAsOftenAsClaimed) {
  // Exponential samples: xi_0.9 = ln 10. Over 4000 batches of 100 the upper
  // bound must lie above it in at least 95% of them (up to sampling error).
  std::mt19937_64 rng(7);
  std::exponential_distribution<double> exp1(1.0);
  const long long n = 100, k = quantile_upper_rank(n, 0.9);
  const double xi = std::log(10.0);
  int covered = 0;
  const int batches = 4000;
  std::vector<double> x(n);
  for (int b = 0; b < batches; ++b) {
    for (double& v : x) v = exp1(rng);
    std::sort(x.begin(), x.end());
    covered += x[static_cast<std::size_t>(k - 1)] >= xi ? 1 : 0;
  }
  const double exact = static_cast<double>(binomial_cdf(n, 0.9, k - 1));  // the coverage of X_(k)
  EXPECT_GE(exact, 0.95);
  EXPECT_NEAR(static_cast<double>(covered) / batches, exact, 4 * std::sqrt(exact * (1 - exact) / batches));
}

TEST(Bins, LinearAndLogEdges) {
  EXPECT_EQ(bin_index(0.0, 0, 1, 12, false), 0);
  EXPECT_EQ(bin_index(1.0, 0, 1, 12, false), 11);  // the upper edge closes the last bin
  EXPECT_EQ(bin_index(0.5, 0, 1, 12, false), 6);
  EXPECT_EQ(bin_index(1.0 / 12 - 1e-12, 0, 1, 12, false), 0);
  EXPECT_EQ(bin_index(-3, 0, 1, 12, false), 0);
  EXPECT_EQ(bin_index(7, 0, 1, 12, false), 11);
  EXPECT_EQ(bin_index(0.05, 0.01, 100, 4, true), 0);
  EXPECT_EQ(bin_index(0.5, 0.01, 100, 4, true), 1);
  EXPECT_EQ(bin_index(5, 0.01, 100, 4, true), 2);
  EXPECT_EQ(bin_index(50, 0.01, 100, 4, true), 3);
}

}  // namespace
}  // namespace ftclab
