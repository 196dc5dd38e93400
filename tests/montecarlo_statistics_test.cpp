// Statistics on synthetic data with known answers: published Wilson
// intervals, R's type-7 quantiles, CVaR by hand, Spearman as scipy computes
// it (average ranks for ties), Student-t intervals, paired comparisons.
#include "core/montecarlo/statistics.hpp"

#include <cmath>
#include <limits>
#include <numeric>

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
