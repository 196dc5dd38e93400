// Subset simulation and importance sampling on the closed loop
// (core/montecarlo/reliability_campaign.hpp): the spec's keys and their
// errors, and the paper scenario with one dispersed fault effectiveness whose
// failure threshold is found here by bisection, so that the failure
// probability is known from the distribution.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/reliability_campaign.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/sample_rows.hpp"
#include "core/scenario/scenario_json.hpp"
#include "montecarlo_fixtures.hpp"

namespace ftclab {
namespace {

using nlohmann::json;
using testing::spec_error;

// The paper's scenario (20 s, both actuators faulty, faults at 5 s and 8 s).
json paper_scenario() {
  return json::parse(R"({
    "controller": {"type": "aftc"},
    "faults": [
      {"actuator": 0, "start": 5.0, "effectiveness": 0.7, "kind": "step"},
      {"actuator": 1, "start": 8.0, "effectiveness": 0.8, "kind": "step"}
    ]
  })");
}

constexpr double kMean = 0.45, kStd = 0.08, kHigh = 0.5, kErrorLimit = 0.02;

json paper_campaign(const json& estimator) {
  return {{"scenario", paper_scenario()},
          {"controllers", {"aftc"}},
          {"seed", 3},
          {"dispersions",
           {{{"path", "/faults/0/effectiveness"}, {"distribution", "normal"}, {"mean", kMean}, {"std", kStd}, {"low", 0},
             {"high", kHigh}}}},
          {"estimator", estimator},
          {"limit_state", {{"metric", "max_error_after_settle"}, {"threshold", kErrorLimit}}}};
}

double max_error_at(double effectiveness) {
  json doc = paper_scenario();
  doc["faults"][0]["effectiveness"] = effectiveness;
  return simulate(scenario_from_json(doc)).metrics.max_error_after_settle;
}

// The effectiveness below which aftc's error after settling exceeds the
// limit: bisection on [0.15, 0.3], where the error falls monotonically
// (checked on a grid here), so that failure is exactly {effectiveness < e*}.
double failure_threshold() {
  double previous = max_error_at(0.0);
  for (double e = 0.02; e <= 0.2101; e += 0.02) {
    const double v = max_error_at(e);
    EXPECT_LT(v, previous) << "the error is not monotone at effectiveness " << e;
    previous = v;
  }
  double lo = 0.15, hi = 0.3;
  EXPECT_GT(max_error_at(lo), kErrorLimit);
  EXPECT_LE(max_error_at(hi), kErrorLimit);
  for (int k = 0; k < 30; ++k) {
    const double mid = 0.5 * (lo + hi);
    (max_error_at(mid) > kErrorLimit ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// P(effectiveness < e*) for the normal truncated to [0, kHigh].
double truth(double threshold) {
  const auto cdf = [](double x) { return normal_cdf((x - kMean) / kStd); };
  return (cdf(threshold) - cdf(0)) / (cdf(kHigh) - cdf(0));
}

TEST(ReliabilitySpec, KeysDefaultsAndErrorsWithTheirPointers) {
  json doc = paper_campaign({{"method", "subset"}});
  CampaignSpec spec = campaign_from_json(doc);
  EXPECT_EQ(spec.estimator.method, EstimatorMethod::subset);
  EXPECT_EQ(spec.samples, 20 * 1000);  // the budget per controller
  EXPECT_EQ(spec.samples_pointer(), std::string("/estimator/samples_per_level"));
  EXPECT_FALSE(spec.draws_noise_seed());
  const json normalised = campaign_to_json(spec);
  EXPECT_EQ(normalised["estimator"]["p0"], 0.1);
  EXPECT_TRUE(normalised["estimator"]["samples"].is_null());
  EXPECT_EQ(campaign_to_json(campaign_from_json(normalised)), normalised);

  doc["estimator"]["p0"] = 2;
  EXPECT_EQ(spec_error(doc).path(), "/estimator/p0");
  EXPECT_NE(std::string(spec_error(doc).what()).find("must be in (0, 1), got 2"), std::string::npos) << spec_error(doc).what();
  doc["estimator"] = {{"method", "subset"}, {"rho", 0.2}};
  EXPECT_EQ(spec_error(doc).path(), "/estimator/rho");
  doc["estimator"] = {{"method", "subset"}, {"cov", 0.2}};  // a target cov for subset too (docs/reliability.md)
  EXPECT_EQ(campaign_from_json(doc).estimator.cov, 0.2);
  EXPECT_EQ(campaign_to_json(campaign_from_json(doc))["estimator"]["cov"], 0.2);
  EXPECT_EQ(campaign_to_json(campaign_from_json(campaign_to_json(campaign_from_json(doc)))),
            campaign_to_json(campaign_from_json(doc)));
  doc["estimator"] = {{"method", "subset"}, {"cov", -1}};
  EXPECT_EQ(spec_error(doc).path(), "/estimator/cov");
  doc["estimator"] = {{"method", "importance"}, {"samples", 100}, {"samples_per_stage", 200}, {"max_stages", 5}};
  EXPECT_EQ(campaign_from_json(doc).samples, 1100);
  doc["samples"] = 1000;
  EXPECT_EQ(spec_error(doc).path(), "/samples");
  doc.erase("samples");
  doc["limit_state"] = {{"metric", "success"}, {"threshold", 2}};
  EXPECT_EQ(spec_error(doc).path(), "/limit_state/threshold");
  doc["limit_state"] = {{"metric", "diverged"}, {"threshold", 0}};
  EXPECT_EQ(spec_error(doc).path(), "/limit_state/metric");
  doc["limit_state"] = {{"metric", "iae"}};
  EXPECT_EQ(spec_error(doc).path(), "/limit_state/threshold");
  doc["estimator"] = {{"method", "subset"}, {"samples_per_level", 5}};  // p0 x 5 < 1 chain
  doc.erase("limit_state");
  EXPECT_EQ(spec_error(doc).path(), "/estimator/samples_per_level");
  doc["estimator"] = {{"method", "subset"}};
  doc["sampler"] = "sobol";
  EXPECT_EQ(spec_error(doc).path(), "/sampler");

  // monte_carlo (the default) writes neither key: today's documents unchanged.
  json plain = paper_campaign({{"method", "monte_carlo"}});
  plain.erase("limit_state");
  const json normalised_plain = campaign_to_json(campaign_from_json(plain));
  EXPECT_FALSE(normalised_plain.contains("estimator"));
  EXPECT_FALSE(normalised_plain.contains("limit_state"));
  plain["limit_state"] = {{"metric", "iae"}, {"threshold", 1}};
  EXPECT_EQ(spec_error(plain).path(), "/limit_state");
}

TEST(ReliabilitySpec, ShardIsRefused) {
  const CampaignSpec spec = campaign_from_json(paper_campaign({{"method", "subset"}}));
  RunOptions options;
  options.shard = Shard{0, 2};
  EXPECT_THROW(run_campaign(spec, options), std::invalid_argument);
}

TEST(ReliabilitySpec, ACancelledCampaignIsInterruptedWithoutAnEstimate) {
  const CampaignSpec spec = campaign_from_json(paper_campaign({{"method", "subset"}, {"samples_per_level", 20}}));
  std::atomic<bool> cancel{true};
  RunOptions options;
  options.cancel = &cancel;
  const CampaignResult r = run_campaign(spec, options);
  EXPECT_EQ(r.termination, Termination::interrupted);
  ASSERT_EQ(r.reliability.size(), 1u);
  EXPECT_FALSE(r.reliability[0].finished);
  EXPECT_TRUE(summary_json(r).at("reliability").empty());
}

// A short two-controller subset campaign (the service's resume and the ranks' split use it too).
CampaignSpec short_subset_campaign() {
  json doc = testing::short_campaign();
  doc.erase("samples");
  doc["estimator"] = {{"method", "subset"}, {"samples_per_level", 20}, {"max_levels", 3}};
  doc["limit_state"] = {{"metric", "max_error_after_settle"}, {"threshold", 0.5}};  // beyond level 0's largest
  return campaign_from_json(doc);
}

// Resuming from a prefix of the rows (cut inside a chain step of the first
// controller, or inside level 0 of the second after the whole first) gives
// the uninterrupted campaign's rows and estimates, running only the rows
// after the prefix.
TEST(ReliabilityResume, RowsOfAnEarlierAttemptAreServedNotRun) {
  const CampaignSpec spec = short_subset_campaign();
  RunOptions one;
  one.threads = 1;
  std::vector<std::pair<std::size_t, ReliabilityRow>> seen;
  one.on_row = [&](std::size_t c, const ReliabilityRow& row) { seen.emplace_back(c, row); };
  const CampaignResult whole = run_campaign(spec, one);
  ASSERT_EQ(whole.termination, Termination::completed);
  ASSERT_EQ(whole.reliability.size(), 2u);
  ASSERT_EQ(static_cast<long long>(seen.size()), whole.runs()) << "on_row sees every row once";
  const auto& first_rows = whole.reliability[0].rows;
  ASSERT_GT(first_rows.size(), 25u) << "the fixture needs a second level";
  for (const ControllerReliability& r : whole.reliability)
    EXPECT_LE(static_cast<long long>(r.rows.size()), spec.samples) << "rows fit the budget (the store's keys)";
  EXPECT_EQ(seen[0].second.index, 0);
  EXPECT_EQ(seen.back().first, 1u);

  for (const auto& where : {std::pair<std::size_t, std::size_t>{0, 23}, std::pair<std::size_t, std::size_t>{1, 7}}) {
    const std::size_t c_cut = where.first, cut = where.second;  // not a structured binding: clang 14's lambdas cannot capture one
    SCOPED_TRACE("cut after row " + std::to_string(cut) + " of controller " + std::to_string(c_cut));
    std::vector<std::vector<ReliabilityRow>> prior(2);
    for (std::size_t c = 0; c < c_cut; ++c) prior[c] = whole.reliability[c].rows;
    prior[c_cut].assign(whole.reliability[c_cut].rows.begin(), whole.reliability[c_cut].rows.begin() + static_cast<long>(cut));
    long long stored = 0;
    for (const auto& rows : prior) stored += static_cast<long long>(rows.size());
    RunOptions resumed;
    resumed.threads = 1;
    resumed.resume_rows = &prior;
    std::atomic<long long> runs{0};
    resumed.count_runs = [&](long long n) { runs += n; };
    long long new_rows = 0;
    resumed.on_row = [&](std::size_t c, const ReliabilityRow& row) {
      EXPECT_GE(c, c_cut);
      if (c == c_cut) {
        EXPECT_GE(row.index, static_cast<long long>(cut));
      }
      ++new_rows;
    };
    const CampaignResult again = run_campaign(spec, resumed);
    EXPECT_EQ(samples_csv(again), samples_csv(whole));
    EXPECT_EQ(summary_json(again).at("reliability"), summary_json(whole).at("reliability"));
    EXPECT_EQ(new_rows, whole.runs() - stored);
    EXPECT_EQ(runs.load(), whole.runs() - stored);
    EXPECT_EQ(again.resumed_rows, stored);
    EXPECT_EQ(again.runs_this_attempt(), whole.runs() - stored);

    // A row that does not fit (other draws) is refused, not trusted.
    prior[c_cut][5].codes[0] += 0.01;
    EXPECT_THROW(run_campaign(spec, resumed), std::invalid_argument);
  }
}

TEST(ReliabilityLimitState, SuccessMarginIsSuccessNegated) {
  CampaignSpec spec;
  EvaluationParams evaluation;
  evaluation.tolerance = 0.01;
  RunRecord run;
  run.metrics.success = true;
  run.metrics.max_error_after_settle = 0.005;
  EXPECT_DOUBLE_EQ(limit_state_response(spec, evaluation, run), 0.5);
  run.metrics.success = false;  // e.g. no sample after settling, or a velocity limit
  EXPECT_GT(limit_state_response(spec, evaluation, run), 1.0);
  run.metrics.max_error_after_settle = 0.03;
  EXPECT_DOUBLE_EQ(limit_state_response(spec, evaluation, run), 3.0);
  evaluation.within_velocity_limits = true;
  run.metrics.max_velocity_ratio = 4.0;
  EXPECT_DOUBLE_EQ(limit_state_response(spec, evaluation, run), 4.0);
  run.metrics.diverged = true;
  EXPECT_TRUE(std::isinf(limit_state_response(spec, evaluation, run)));
  run.metrics.diverged = false;
  run.error = "boom";
  EXPECT_TRUE(std::isinf(limit_state_response(spec, evaluation, run)));
}

// The closed loop: the estimate's interval holds the probability known from
// the bisected threshold, the rows replay, and 1 or 2 threads give the same bits.
TEST(ReliabilityClosedLoop, SubsetFindsTheKnownProbabilityOnEveryThreadCount) {
  const double p = truth(failure_threshold());
  ASSERT_GT(p, 1e-4);
  ASSERT_LT(p, 1e-2);
  const CampaignSpec spec =
      campaign_from_json(paper_campaign({{"method", "subset"}, {"samples_per_level", 300}, {"max_levels", 6}}));
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const CampaignResult a = run_campaign(spec, two);
  ASSERT_EQ(a.reliability.size(), 1u);
  const ReliabilityEstimate& e = a.reliability[0].estimate;
  EXPECT_EQ(e.termination, EstimatorTermination::converged);
  EXPECT_LE(e.ci95.lo, p) << "estimate " << e.failure_probability << " truth " << p;
  EXPECT_GE(e.ci95.hi, p) << "estimate " << e.failure_probability << " truth " << p;
  EXPECT_GE(e.levels.size(), 2u);
  EXPECT_EQ(a.runs(), e.simulations);
  EXPECT_EQ(a.samples.size(), 300u);  // level 0, for the plain statistics

  const json summary = summary_json(a);
  const json& r = summary.at("reliability").at("aftc");
  EXPECT_EQ(r.at("method"), "subset");
  EXPECT_EQ(r.at("failure_probability"), e.failure_probability);
  EXPECT_EQ(r.at("levels").size(), e.levels.size());
  EXPECT_EQ(r.at("simulations"), e.simulations);
  for (const char* key : {"threshold", "samples", "failures", "acceptance_rate"})
    EXPECT_TRUE(r.at("levels").at(1).contains(key)) << key;

  const CampaignResult b = run_campaign(spec, one);
  EXPECT_EQ(samples_csv(a), samples_csv(b));
  EXPECT_EQ(summary_json(b).at("reliability"), summary.at("reliability"));

  // A row of the last level, found in samples.csv and run alone, gives its metrics again.
  const std::string csv = samples_csv(a);
  const ReliabilityRow& last = a.reliability[0].rows.back();
  const SampleRow found = find_sample_row(spec, csv, last.index, "aftc");
  EXPECT_EQ(found.level, last.level);
  EXPECT_EQ(found.codes, last.codes);
  const SimResult again = simulate(campaign_scenario_for(sample_scenario(spec, found.codes.data(), 0), spec.controllers[0]));
  EXPECT_EQ(again.metrics.max_error_after_settle, last.run.metrics.max_error_after_settle);
  EXPECT_EQ(again.metrics.iae, last.run.metrics.iae);
}

TEST(ReliabilityClosedLoop, ImportanceSamplingFindsTheKnownProbability) {
  const double p = truth(failure_threshold());
  const CampaignSpec spec = campaign_from_json(
      paper_campaign({{"method", "importance"}, {"samples_per_stage", 200}, {"max_stages", 5}, {"samples", 400}}));
  const CampaignResult a = run_campaign(spec, {});
  const ReliabilityEstimate& e = a.reliability[0].estimate;
  EXPECT_EQ(e.termination, EstimatorTermination::converged);
  EXPECT_LE(e.ci95.lo, p) << "estimate " << e.failure_probability << " truth " << p;
  EXPECT_GE(e.ci95.hi, p) << "estimate " << e.failure_probability << " truth " << p;
  const json r = summary_json(a).at("reliability").at("aftc");
  EXPECT_EQ(r.at("method"), "importance");
  EXPECT_GT(r.at("effective_sample_size").get<double>(), 10);
  EXPECT_TRUE(r.at("design_point").contains("/faults/0/effectiveness"));
}

}  // namespace
}  // namespace ftclab
