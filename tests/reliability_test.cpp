// The failure-probability estimators (core/montecarlo/reliability.hpp) on
// analytic limit states in standard normal space whose probability is known:
// over 100 repetitions (seeds 1..100) the mean estimate lies within its
// spread of the truth and the reported 95 % interval covers the truth in 90
// to 98 % of them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/reliability.hpp"

#include <nlohmann/json.hpp>

namespace ftclab {
namespace {

constexpr int kRepetitions = 100;

// A pointwise response y(z) over D coordinates, failure y > threshold.
struct Case {
  std::string name;
  int dims;
  double threshold;
  double truth;
  std::function<double(const double*)> y;
};

LimitStateBatch batch(const Case& c) {
  return [&c](int, const double* z, std::size_t n, double* y) {
    for (std::size_t k = 0; k < n; ++k) y[k] = c.y(z + k * static_cast<std::size_t>(c.dims));
  };
}

// Linear: y = sum z_i / sqrt(D) is standard normal, p = Phi(-beta).
Case linear(int dims, double beta) {
  return {"linear D=" + std::to_string(dims) + " beta=" + std::to_string(beta), dims, beta, normal_cdf(-beta),
          [dims](const double* z) {
            double s = 0;
            for (int i = 0; i < dims; ++i) s += z[i];
            return s / std::sqrt(static_cast<double>(dims));
          }};
}

// Parabolic: y = z_D - kappa/2 z_1^2, p = int phi(x) Phi(-(beta + kappa/2 x^2)) dx (Simpson, here).
Case parabolic(int dims, double beta, double kappa) {
  double p = 0;
  const int m = 4000;
  const double a = -10, h = 20.0 / m;
  for (int k = 0; k <= m; ++k) {
    const double x = a + k * h, w = (k == 0 || k == m) ? 1 : (k % 2 ? 4 : 2);
    p += w * std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI) * normal_cdf(-(beta + 0.5 * kappa * x * x));
  }
  p *= h / 3;
  return {"parabolic D=" + std::to_string(dims), dims, beta, p,
          [dims, kappa](const double* z) { return z[dims - 1] - 0.5 * kappa * z[0] * z[0]; }};
}

// Series system of two linear components on orthogonal directions (two
// disjoint failure regions): p = 1 - (1 - Phi(-beta))^2.
Case series(int dims, double beta) {
  const double q = normal_cdf(-beta);
  return {"series D=" + std::to_string(dims), dims, beta, 1 - (1 - q) * (1 - q),
          [dims](const double* z) { return std::max(z[0], z[dims - 1]); }};
}

struct Spread {
  double mean = 0, sd = 0, coverage = 0, mean_cov = 0;
  long long simulations = 0;
};

template <class Run>
Spread repeat(const Case& c, Run run) {
  std::vector<double> p;
  Spread s;
  int covered = 0;
  for (int r = 0; r < kRepetitions; ++r) {
    const ReliabilityEstimate e = run(static_cast<std::uint64_t>(r + 1));
    p.push_back(e.failure_probability);
    covered += e.ci95.lo <= c.truth && c.truth <= e.ci95.hi ? 1 : 0;
    s.mean_cov += e.cov / kRepetitions;
    s.simulations += e.simulations;
  }
  for (double v : p) s.mean += v / kRepetitions;
  for (double v : p) s.sd += (v - s.mean) * (v - s.mean) / (kRepetitions - 1);
  s.sd = std::sqrt(s.sd);
  s.coverage = static_cast<double>(covered) / kRepetitions;
  s.simulations /= kRepetitions;
  return s;
}

void expect_calibrated(const Case& c, const Spread& s) {
  SCOPED_TRACE(c.name);
  std::printf("%-28s truth %.4e mean %.4e  cov: spread %.3f reported %.3f  coverage %.2f  sims %lld\n", c.name.c_str(),
              c.truth, s.mean, s.sd / s.mean, s.mean_cov, s.coverage, s.simulations);
  // The mean of 100 estimates: within 3.5 standard errors of the truth.
  EXPECT_NEAR(s.mean, c.truth, 3.5 * s.sd / std::sqrt(kRepetitions))
      << "truth " << c.truth << " sd " << s.sd << " mean cov " << s.mean_cov;
  EXPECT_GE(s.coverage, 0.90) << "truth " << c.truth << " mean " << s.mean;
  EXPECT_LE(s.coverage, 0.98) << "truth " << c.truth << " mean " << s.mean;
  // The reported cov is the estimates' own spread (within a factor of 1.6 either way).
  EXPECT_GT(s.mean_cov, s.sd / s.mean / 1.6);
  EXPECT_LT(s.mean_cov, s.sd / s.mean * 1.6);
}

Spread subset(const Case& c, long long n = 1000) {
  SubsetOptions o;
  o.samples_per_level = n;
  return repeat(c, [&](std::uint64_t seed) { return subset_simulation(c.dims, c.threshold, o, seed, 0, batch(c)); });
}

Spread importance(const Case& c) {
  ImportanceOptions o;
  o.samples_per_stage = 500;
  o.samples = 1000;
  return repeat(c, [&](std::uint64_t seed) { return importance_sampling(c.dims, c.threshold, o, seed, 0, batch(c)); });
}

class SubsetLinear : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(SubsetLinear, CalibratedOverRepetitions) {
  const Case c = linear(std::get<0>(GetParam()), std::get<1>(GetParam()));
  expect_calibrated(c, subset(c));
}

INSTANTIATE_TEST_SUITE_P(Beta, SubsetLinear,
                         ::testing::Combine(::testing::Values(2, 20), ::testing::Values(3.0, 4.75, 5.2)));

// One dimension at p ~ 1e-6, as the closed-loop case of docs/reliability.md.
// (At beta = 5.2 in 1 D the chains' correlation is underestimated more:
// coverage 0.89, spread 0.64 against a reported 0.39; docs/reliability.md.)
TEST(Subset, OneDimensionAtAMillionth) {
  const Case c = linear(1, 4.75);
  expect_calibrated(c, subset(c));
}

TEST(Subset, ParabolicIn2And20Dimensions) {
  for (int dims : {2, 20}) {
    const Case c = parabolic(dims, 3.5, 0.5);
    expect_calibrated(c, subset(c));
  }
}

TEST(Subset, SeriesSystemIn2And20Dimensions) {
  for (int dims : {2, 20}) {
    const Case c = series(dims, 3.5);
    expect_calibrated(c, subset(c));
  }
}

TEST(Subset, LevelsRecordTheirThresholdsAndCounts) {
  const Case c = linear(2, 4.75);
  const ReliabilityEstimate e = subset_simulation(2, c.threshold, {}, 7, 0, batch(c));
  ASSERT_GE(e.levels.size(), 5u);
  EXPECT_EQ(e.termination, EstimatorTermination::converged);
  long long sims = 1000;
  for (std::size_t j = 0; j + 1 < e.levels.size(); ++j) {
    // The level's seeds: the 100 largest responses, and their repeats (a chain that stays).
    EXPECT_GE(e.levels[j].failures, 100);
    EXPECT_LT(e.levels[j].failures, 110);
    EXPECT_LT(e.levels[j].threshold, e.levels[j + 1].threshold);
    sims += 1000 - e.levels[j].failures;  // the seeds are not simulated again
  }
  EXPECT_EQ(e.simulations, sims);
  EXPECT_EQ(e.levels.back().threshold, c.threshold);
  for (std::size_t j = 1; j < e.levels.size(); ++j) {
    EXPECT_GT(e.levels[j].acceptance_rate, 0.2);
    EXPECT_LT(e.levels[j].acceptance_rate, 0.8);
  }
}

TEST(Subset, SameSeedSameEstimateAndLevelZeroSharedAcrossKeys) {
  const Case c = linear(3, 3.0);
  std::vector<std::vector<double>> level0(2);
  const auto recording = [&](int key) {
    return [&, key](int level, const double* z, std::size_t n, double* y) {
      if (level == 0) level0[static_cast<std::size_t>(key)].assign(z, z + n * 3);
      batch(c)(level, z, n, y);
    };
  };
  const ReliabilityEstimate a = subset_simulation(3, 3.0, {}, 5, 0, recording(0));
  const ReliabilityEstimate b = subset_simulation(3, 3.0, {}, 5, 1, recording(1));
  const ReliabilityEstimate a2 = subset_simulation(3, 3.0, {}, 5, 0, batch(c));
  EXPECT_EQ(level0[0], level0[1]);
  EXPECT_EQ(a.failure_probability, a2.failure_probability);
  EXPECT_NE(a.failure_probability, b.failure_probability);  // later levels: the key's own chains
}

TEST(Subset, DivergedResponsesAreFailuresAndMaxLevelsStops) {
  // NaN: no response (a diverged run) counts as +inf.
  const LimitStateBatch nan_half = [](int, const double* z, std::size_t n, double* y) {
    for (std::size_t k = 0; k < n; ++k) y[k] = z[k] > 0 ? std::nan("") : z[k];
  };
  const ReliabilityEstimate e = subset_simulation(1, 10.0, {}, 3, 0, nan_half);
  EXPECT_NEAR(e.failure_probability, 0.5, 0.05);
  SubsetOptions few;
  few.max_levels = 2;
  const Case c = linear(2, 5.2);
  const ReliabilityEstimate m = subset_simulation(2, c.threshold, few, 3, 0, batch(c));
  EXPECT_EQ(m.termination, EstimatorTermination::max_levels);
  EXPECT_EQ(m.levels.size(), 2u);
  EXPECT_THROW(subset_simulation(2, 1.0, SubsetOptions{0.0005, 1000, 20}, 1, 0, batch(c)), std::invalid_argument);  // no chain
  EXPECT_THROW(subset_simulation(2, 1.0, SubsetOptions{1.0, 1000, 20}, 1, 0, batch(c)), std::invalid_argument);
}

// A target cov: the first run is the run without one; further independent
// runs, numbered on from its levels, until their mean's cov meets the target.
TEST(Subset, TargetCovRepeatsIndependentRunsUntilTheMeanMeetsIt) {
  const Case c = linear(2, 4.75);
  SubsetOptions o;
  o.max_levels = 40;
  const ReliabilityEstimate plain = subset_simulation(2, c.threshold, o, 9, 0, batch(c));
  ASSERT_EQ(plain.termination, EstimatorTermination::converged);
  ASSERT_GT(plain.cov, 0.2) << "the fixture needs more than one run to meet the target";
  EXPECT_EQ(plain.repetitions, 1);

  o.target_cov = 0.2;
  int highest_level = -1;
  const LimitStateBatch counting = [&](int level, const double* z, std::size_t n, double* y) {
    EXPECT_GE(level, highest_level) << "levels are numbered on across the runs";
    highest_level = std::max(highest_level, level);
    batch(c)(level, z, n, y);
  };
  const ReliabilityEstimate e = subset_simulation(2, c.threshold, o, 9, 0, counting);
  EXPECT_EQ(e.termination, EstimatorTermination::target_cov);
  EXPECT_LE(e.cov, 0.2);
  EXPECT_GE(e.repetitions, 2);
  EXPECT_LE(e.simulations, o.samples_per_level * o.max_levels);
  EXPECT_EQ(highest_level + 1, static_cast<int>(e.levels.size()));
  for (std::size_t j = 0; j < plain.levels.size(); ++j) {  // the first run is the run without a target
    EXPECT_EQ(e.levels[j].repetition, 0);
    EXPECT_EQ(e.levels[j].threshold, plain.levels[j].threshold);
    EXPECT_EQ(e.levels[j].failures, plain.levels[j].failures);
  }
  // Every run ends in the failure domain: its last level's threshold is the limit state's.
  for (std::size_t j = 0; j < e.levels.size(); ++j) {
    const bool last_of_run = j + 1 == e.levels.size() || e.levels[j + 1].repetition != e.levels[j].repetition;
    if (last_of_run) {
      EXPECT_EQ(e.levels[j].threshold, c.threshold) << "level " << j;
    }
    if (j > 0) {
      EXPECT_GE(e.levels[j].repetition, e.levels[j - 1].repetition);
    }
  }
  EXPECT_EQ(e.levels.back().repetition + 1, e.repetitions);
  EXPECT_LE(e.ci95.lo, e.failure_probability);
  EXPECT_GE(e.ci95.hi, e.failure_probability);

  // A target the first run meets: its estimate, ended by the target.
  o.target_cov = 1.0;
  const ReliabilityEstimate loose = subset_simulation(2, c.threshold, o, 9, 0, batch(c));
  EXPECT_EQ(loose.termination, EstimatorTermination::target_cov);
  EXPECT_EQ(loose.failure_probability, plain.failure_probability);
  EXPECT_EQ(loose.cov, plain.cov);
  EXPECT_EQ(loose.ci95.lo, plain.ci95.lo);
  EXPECT_EQ(loose.ci95.hi, plain.ci95.hi);
  EXPECT_EQ(loose.simulations, plain.simulations);

  // A budget too small for the target: the runs that fit, then max_levels.
  o.target_cov = 0.01;
  o.max_levels = 14;
  const ReliabilityEstimate spent = subset_simulation(2, c.threshold, o, 9, 0, batch(c));
  EXPECT_EQ(spent.termination, EstimatorTermination::max_levels);
  EXPECT_GT(spent.cov, 0.01);
  EXPECT_GE(spent.repetitions, 1);
  EXPECT_LE(spent.simulations, o.samples_per_level * o.max_levels);
  EXPECT_GT(spent.failure_probability, 0);
}

// The mean of the runs that a target cov asks for: calibrated as one run is,
// with the reported cov at most the target. (Each run's O(1/N) bias stays in
// the mean while its spread shrinks: the cases are those where one run of
// N = 1000 has a bias well below the mean's standard error, docs/reliability.md.)
TEST(Subset, TargetCovCalibratedOverRepetitions) {
  for (const auto& cased : {std::pair{linear(2, 3.0), 0.1}, std::pair{linear(20, 3.0), 0.1},
                            std::pair{linear(2, 4.75), 0.2}}) {
    const Case& c = cased.first;  // not a structured binding: clang 14's lambdas cannot capture one
    SubsetOptions o;
    o.max_levels = 40;
    o.target_cov = cased.second;
    double worst_cov = 0;
    const Spread s = repeat(c, [&](std::uint64_t seed) {
      const ReliabilityEstimate e = subset_simulation(c.dims, c.threshold, o, seed, 0, batch(c));
      EXPECT_EQ(e.termination, EstimatorTermination::target_cov) << "seed " << seed;
      worst_cov = std::max(worst_cov, e.cov);
      return e;
    });
    expect_calibrated(c, s);
    EXPECT_LE(worst_cov, cased.second);
  }
}

class ImportanceLinear : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(ImportanceLinear, CalibratedOverRepetitions) {
  const Case c = linear(std::get<0>(GetParam()), std::get<1>(GetParam()));
  expect_calibrated(c, importance(c));
}

INSTANTIATE_TEST_SUITE_P(Beta, ImportanceLinear,
                         ::testing::Combine(::testing::Values(2, 20), ::testing::Values(3.0, 4.75, 5.2)));

TEST(Importance, Parabolic2D) {
  const Case c = parabolic(2, 3.5, 0.5);
  expect_calibrated(c, importance(c));
}

TEST(Importance, StagesMoveTowardsTheDesignPointAndTargetCovStops) {
  const Case c = linear(2, 4.75);
  ImportanceOptions o;
  o.samples = 20000;
  o.target_cov = 0.05;
  const ReliabilityEstimate e = importance_sampling(2, c.threshold, o, 11, 0, batch(c));
  ASSERT_GE(e.stages.size(), 2u);
  EXPECT_EQ(e.stages.back().threshold, c.threshold);
  EXPECT_NEAR(e.design_point[0], 4.75 / std::sqrt(2.0), 0.6);
  EXPECT_EQ(e.termination, EstimatorTermination::target_cov);
  EXPECT_LT(e.final_samples, 20000);
  EXPECT_LE(e.cov, 0.05);
  EXPECT_GT(e.effective_sample_size, 100);
}

TEST(Importance, AnEverywhereFailingLimitStateGivesAProbabilityOfAtMostOne) {
  // Every point fails: the final stage's estimate is the mean of the
  // likelihood ratios, whose expectation is 1, so about half the seeds drew a
  // mean above 1 (1.019 was reported for a law that fails in every run).
  ImportanceOptions o;
  o.samples_per_stage = 200;
  o.samples = 400;
  const LimitStateBatch everywhere = [](int, const double*, std::size_t n, double* y) { std::fill(y, y + n, 1.0); };
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const ReliabilityEstimate e = importance_sampling(3, 0.0, o, seed, 0, everywhere);
    EXPECT_LE(e.failure_probability, 1.0) << "seed " << seed;
    EXPECT_GT(e.failure_probability, 0.8) << "seed " << seed;
    EXPECT_LE(e.ci95.hi, 1.0) << "seed " << seed;
  }
}

}  // namespace
}  // namespace ftclab

namespace ftclab {
namespace {

// For tests/reference/reliability_reference_test.sh: with
// FTCLAB_RELIABILITY_EXPORT=FILE, writes ftclab's subset estimates of three
// analytic cases over 100 seeds, which reliability_reference.py compares with
// OpenTURNS' SubsetSampling on the same limit states.
TEST(ReliabilityReferenceExport, SubsetOnAnalyticCases) {
  const char* path = std::getenv("FTCLAB_RELIABILITY_EXPORT");
  if (!path) GTEST_SKIP() << "set FTCLAB_RELIABILITY_EXPORT=FILE to export";
  nlohmann::json out = nlohmann::json::object();
  const std::vector<std::pair<std::string, Case>> cases = {
      {"linear2", linear(2, 4.75)}, {"linear20", linear(20, 3.0)}, {"parabolic2", parabolic(2, 3.5, 0.5)}};
  for (const auto& [key, c] : cases) {
    nlohmann::json runs = nlohmann::json::array();
    for (int r = 0; r < kRepetitions; ++r) {
      const ReliabilityEstimate e = subset_simulation(c.dims, c.threshold, {}, static_cast<std::uint64_t>(r + 1), 0, batch(c));
      runs.push_back({{"p", e.failure_probability}, {"cov", e.cov}, {"ci95", {e.ci95.lo, e.ci95.hi}}, {"simulations", e.simulations}});
    }
    out[key] = {{"dims", c.dims}, {"threshold", c.threshold}, {"truth", c.truth}, {"runs", runs}};
  }
  std::ofstream(path) << out.dump(1) << "\n";
}

}  // namespace
}  // namespace ftclab
