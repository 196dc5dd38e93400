// Tuning end to end: a synthetic plant with a known optimum injected through
// the runner's simulator (the same path as the real one), a deliberately bad
// AFTC gain set improved on validation with the real simulator, identical
// histories for a seed and any thread count, cancellation with the best so
// far, the disjoint validation stream, and the result documents.
#include "optimizer/tune.hpp"

#include <atomic>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// The synthetic plant: the error is a bowl in (log k1, lambda) with its
// minimum at k1 = 0.8, lambda = 2.5, plus a sample-dependent offset from the
// dispersed disturbance amplitude; "max_torque" is k1 * 100.
SimResult synthetic(const Scenario& s, const SimOptions&) {
  SimResult r;
  const double k1 = s.controller.gain("k1")[0], lambda = s.controller.gain("lambda")[0];
  const double a = std::log(k1 / 0.8), b = lambda - 2.5;
  r.metrics.max_error_after_settle = a * a + 0.1 * b * b + 0.01 * s.disturbance.amplitude[0];
  r.metrics.max_torque = 100 * k1;
  r.metrics.diverged = lambda > 9.5;  // a region where the plant "diverges"
  r.metrics.success = !r.metrics.diverged && r.metrics.max_error_after_settle <= s.evaluation.tolerance;
  return r;
}

json synthetic_spec() {
  return json::parse(R"({
    "campaign": {
      "scenario": {"simulation": {"duration": 0.01}, "evaluation": {"settle_time": 0.0}},
      "seed": 5,
      "dispersions": [{"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}]
    },
    "controller": "aftc",
    "parameters": [
      {"name": "k1", "low": 0.01, "high": 5, "scale": "log"},
      {"name": "lambda", "low": 0.5, "high": 10},
      {"name": "mu", "low": 0.5, "high": 0.5}
    ],
    "objective": {"metric": "max_error_after_settle", "aggregate": "cvar", "alpha": 0.75, "divergence_penalty": 10},
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 150,
    "xtol_abs": 1e-7,
    "train_samples": 16,
    "validation_samples": 64
  })");
}

TuneOptions synthetic_options() {
  TuneOptions o;
  o.simulator = synthetic;
  return o;
}

// Deliberately bad AFTC gains (slow sliding surface, weak switching) on a
// short faulty run: the real simulator, a small batch.
json bad_aftc_spec() {
  return json::parse(R"({
    "campaign": {
      "scenario": {
        "simulation": {"duration": 3.0, "dt": 0.002},
        "evaluation": {"settle_time": 1.5},
        "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.6}, {"actuator": 1, "start": 0.8, "effectiveness": 0.7}],
        "controller": {"type": "aftc", "gains": {"k1": 0.02, "lambda": 0.6}}
      },
      "seed": 3,
      "dispersions": [
        {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0},
        {"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}
      ]
    },
    "parameters": [
      {"name": "k1", "low": 0.01, "high": 5, "scale": "log"},
      {"name": "lambda", "low": 0.3, "high": 10, "scale": "log"}
    ],
    "objective": {"metric": "max_error_after_settle", "aggregate": "mean"},
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 12,
    "train_samples": 4,
    "validation_samples": 8
  })");
}

TEST(Tune, FindsTheKnownOptimumOfASyntheticPlant) {
  const TuneSpec spec = tune_from_json(synthetic_spec());
  const TuneResult r = tune(spec, synthetic_options());
  ASSERT_TRUE(r.validated) << r.validation_note;
  EXPECT_NEAR(r.best.gains[0], 0.8, 1e-3);
  EXPECT_NEAR(r.best.gains[1], 2.5, 1e-2);
  EXPECT_EQ(r.best.gains[2], 0.5);  // fixed
  // At the optimum only the sample offset remains: cvar_0.75 of 0.01 * amplitude < 0.005.
  EXPECT_LT(r.best.train.objective, 0.005);
  EXPECT_GT(r.initial.train.objective, 0.5);  // k1 = 0.15, lambda = 3: log(0.15/0.8)^2 = 2.8
  EXPECT_TRUE(r.improved_on_validation());
  EXPECT_GT(r.validation_improvement(), 0.99);
  EXPECT_EQ(r.validation_duplicates, 0);
  EXPECT_EQ(r.paired.samples, 64);
  EXPECT_EQ(r.paired.best_better, 1.0);  // every validation sample better
  EXPECT_LT(r.paired.difference.ci95.hi, 0.0);
  EXPECT_EQ(r.simulations, r.search.evaluations() * 16 + 2 * 64);
}

TEST(Tune, ADivergedSampleCountsAsThePenalty) {
  json doc = synthetic_spec();
  doc["parameters"][1] = {{"name", "lambda"}, {"low", 9.6}, {"high", 9.9}, {"initial", 9.7}};  // always "diverged"
  doc["max_evaluations"] = 3;
  const TuneResult r = tune(tune_from_json(doc), synthetic_options());
  EXPECT_EQ(r.initial.train.objective, 10.0);
  EXPECT_EQ(r.initial.train.diverged, 16);
  EXPECT_EQ(r.initial.train.success_rate, 0.0);
}

TEST(Tune, AConstraintBindsTheSolution) {
  // max_torque = 100 k1 <= 50 cuts the bowl's optimum k1 = 0.8 to k1 = 0.5;
  // the search aims 1% inside the bound (the default margin), so the best
  // feasible point lies between k1 = 0.495 and 0.5.
  json doc = synthetic_spec();
  doc["algorithm"] = "LN_COBYLA";
  doc["constraints"] = json::parse(R"([{"metric": "max_torque", "aggregate": "max", "max": 50}])");
  const TuneResult r = tune(tune_from_json(doc), synthetic_options());
  EXPECT_GE(r.best.gains[0], 0.495 - 1e-4);
  EXPECT_LE(r.best.gains[0], 0.5);
  EXPECT_NEAR(r.best.gains[1], 2.5, 0.05);
  EXPECT_TRUE(r.best.train.feasible());
  EXPECT_LE(r.best.train.constraints[0].estimate, 50.0);
  EXPECT_TRUE(r.best.validation.feasible());
}

// A batch whose max_torque values are 1..n (shuffled) and whose first
// `successes` samples succeed.
std::vector<SampleOutcome> torque_batch(int n, int successes) {
  std::vector<SampleOutcome> samples(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    RunRecord r;
    r.metrics.max_torque = static_cast<double>((i * 37) % n + 1);  // 37 is prime to the n used: a permutation
    r.metrics.max_error_after_settle = 0.01;
    r.metrics.success = i < successes;
    samples[static_cast<std::size_t>(i)].runs = {r};
  }
  return samples;
}

TEST(Tune, QuantileConstraintsCarryTheirConfidenceBound) {
  json doc = synthetic_spec();
  doc["algorithm"] = "LN_COBYLA";
  doc["constraints"] = json::parse(R"([{"metric": "max_torque", "aggregate": "quantile", "alpha": 0.9, "max": 95},
                                      {"metric": "max_torque", "aggregate": "quantile", "alpha": 0.99, "max": 95},
                                      {"metric": "max_torque", "aggregate": "quantile", "alpha": 0.1, "min": 5},
                                      {"metric": "max_torque", "aggregate": "max", "max": 95}])");
  const TuneSpec spec = tune_from_json(doc);
  EXPECT_EQ(spec.constraints[0].margin, 0.0);   // quantiles: the bound replaces the margin
  EXPECT_DOUBLE_EQ(spec.constraints[3].margin, 0.95);  // others: 1% of the bound

  const BatchFigures f = batch_figures(spec, torque_batch(100, 90));
  EXPECT_EQ(f.successes, 90);
  EXPECT_DOUBLE_EQ(f.success_lower_95, clopper_pearson_lower(90, 100));
  EXPECT_LT(f.success_lower_95, 0.9);
  // 0.9-quantile of 1..100: the estimate 90.1 is within 95, but its upper
  // bound X_(k) = k is not.
  const long long k = quantile_upper_rank(100, 0.9);
  ASSERT_GT(k, 95);
  EXPECT_DOUBLE_EQ(f.constraints[0].estimate, 90.1);
  EXPECT_TRUE(f.constraints[0].satisfied);
  EXPECT_EQ(f.constraints[0].bound_95, static_cast<double>(k));
  EXPECT_FALSE(f.constraints[0].holds_with_confidence);
  EXPECT_EQ(f.constraints[0].searched, static_cast<double>(k));
  // 100 samples cannot bound the 0.99-quantile: no bound, the search takes the max.
  EXPECT_TRUE(std::isnan(f.constraints[1].bound_95));
  EXPECT_FALSE(f.constraints[1].holds_with_confidence);
  EXPECT_EQ(f.constraints[1].searched, 100.0);
  // A lower bound on the 0.1-quantile: X_(j), j = quantile_lower_rank.
  const long long j = quantile_lower_rank(100, 0.1);
  ASSERT_GT(j, 0);
  EXPECT_EQ(f.constraints[2].bound_95, static_cast<double>(j));
  EXPECT_EQ(f.constraints[2].holds_with_confidence, j >= 5);
  // Not a quantile: the point value decides.
  EXPECT_TRUE(std::isnan(f.constraints[3].bound_95));
  EXPECT_FALSE(f.constraints[3].satisfied);
  EXPECT_EQ(f.constraints[3].holds_with_confidence, f.constraints[3].satisfied);
  EXPECT_FALSE(f.feasible());
  EXPECT_FALSE(f.feasible_with_confidence());

  const json j_doc = batch_figures_json(spec, f);
  EXPECT_EQ(j_doc["runs"], 100);
  EXPECT_EQ(j_doc["successes"], 90);
  EXPECT_EQ(j_doc["constraints"][0]["upper_95"], static_cast<double>(k));
  EXPECT_DOUBLE_EQ(j_doc["constraints"][0]["estimate"].get<double>(), 90.1);
  EXPECT_TRUE(j_doc["constraints"][1]["upper_95"].is_null());
  EXPECT_EQ(j_doc["constraints"][2]["lower_95"], static_cast<double>(j));
  EXPECT_FALSE(j_doc["constraints"][3].contains("upper_95"));
}

TEST(Tune, ImprovesADeliberatelyBadAftcGainSetOnValidation) {
  const TuneSpec spec = tune_from_json(bad_aftc_spec());
  const TuneResult r = tune(spec);
  ASSERT_TRUE(r.validated);
  EXPECT_EQ(r.search.evaluations(), 12);
  EXPECT_EQ(r.search.stop, SearchStop::max_evaluations);
  EXPECT_LT(r.best.train.objective, 0.5 * r.initial.train.objective);
  EXPECT_LT(r.best.validation.objective, 0.5 * r.initial.validation.objective);
  EXPECT_TRUE(r.improved_on_validation());
  EXPECT_GT(r.paired.best_better, 0.99);
  // The tuned scenario replays: its nominal run uses the tuned gains.
  const Scenario tuned = scenario_from_json(tuned_scenario_json(r));
  EXPECT_EQ(tuned.controller.gain("k1")[0], r.best.gains[0]);
  EXPECT_EQ(tuned.controller.gain("lambda")[0], r.best.gains[1]);
}

TEST(Tune, ASeedGivesOneHistoryForAnyThreadCount) {
  json doc = bad_aftc_spec();
  doc["algorithm"] = "GN_ISRES";
  doc["max_evaluations"] = 6;
  doc["validation_samples"] = 0;
  const TuneSpec spec = tune_from_json(doc);
  TuneOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const TuneResult a = tune(spec, one), b = tune(spec, two);
  ASSERT_EQ(a.search.evaluations(), 6);
  ASSERT_EQ(b.search.evaluations(), 6);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(a.search.history[k].values, b.search.history[k].values);
    EXPECT_EQ(a.search.history[k].value.objective, b.search.history[k].value.objective);
  }
  // Without validation no improvement is claimed.
  EXPECT_FALSE(a.validated);
  EXPECT_FALSE(a.improved_on_validation());
  EXPECT_TRUE(std::isnan(a.validation_improvement()));
}

TEST(Tune, CancellationKeepsTheBestSoFarAndSkipsTheValidation) {
  const TuneSpec spec = tune_from_json(synthetic_spec());
  std::atomic<bool> cancel{false};
  TuneOptions o = synthetic_options();
  o.cancel = &cancel;
  o.progress = [&](const TuneProgress& p) {
    if (p.phase == TuneProgress::Phase::search && p.search.evaluations == 4) cancel = true;
  };
  const TuneResult r = tune(spec, o);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.search.stop, SearchStop::cancelled);
  EXPECT_EQ(r.search.evaluations(), 4);
  EXPECT_FALSE(r.validated);
  EXPECT_EQ(r.validation_note, "cancelled during the search");
  EXPECT_EQ(r.best.evaluation, best_index(r.search.history));
  EXPECT_LE(r.best.train.objective, r.initial.train.objective);
  const json doc = tune_result_json(r);
  EXPECT_EQ(doc["termination"]["reason"], "cancelled");
  EXPECT_TRUE(doc["best"]["validation"].is_null());

  // A cancel in the middle of an evaluation's campaign: that evaluation is dropped.
  std::atomic<bool> cancel2{false};
  std::atomic<int> sims{0};
  TuneOptions o2;
  o2.threads = 1;
  o2.cancel = &cancel2;
  o2.simulator = [&](const Scenario& s, const SimOptions& so) {
    if (++sims == 16 + 5) cancel2 = true;  // the 6th sample of the second evaluation
    return synthetic(s, so);
  };
  const TuneResult r2 = tune(spec, o2);
  EXPECT_TRUE(r2.cancelled);
  EXPECT_EQ(r2.search.evaluations(), 1);
  EXPECT_EQ(r2.best.evaluation, 0);
}

TEST(Tune, ValidationSamplesComeFromADisjointStream) {
  const TuneSpec spec = tune_from_json(synthetic_spec());
  const CampaignSpec v = validation_campaign(spec);
  EXPECT_NE(v.seed, spec.campaign.seed);
  EXPECT_EQ(duplicate_samples(spec.campaign, v), 0);
  EXPECT_EQ(duplicate_samples(spec.campaign, spec.campaign), spec.campaign.samples);  // the check can see duplicates
  // A campaign without dispersions has nothing to vary: every validation draw repeats.
  json doc = synthetic_spec();
  doc["campaign"]["dispersions"] = json::array();
  const TuneSpec flat = tune_from_json(doc);
  EXPECT_EQ(duplicate_samples(flat.campaign, validation_campaign(flat)), 64);
}

TEST(Tune, ResultDocumentAndHistory) {
  json docin = synthetic_spec();
  docin["max_evaluations"] = 9;
  const TuneResult r = tune(tune_from_json(docin), synthetic_options());
  const json doc = tune_result_json(r);
  for (const char* key : {"spec", "initial", "best", "improvement", "validation", "termination", "evaluations", "wall_s", "history"})
    EXPECT_TRUE(doc.contains(key)) << key;
  for (const char* point : {"initial", "best"})
    for (const char* key : {"gains", "train", "validation"}) EXPECT_FALSE(doc[point][key].is_null()) << point << key;
  EXPECT_EQ(doc["initial"]["gains"]["k1"], 0.15);
  EXPECT_EQ(doc["initial"]["train"]["samples"], 16);
  EXPECT_EQ(doc["best"]["validation"]["samples"], 64);
  EXPECT_TRUE(doc["initial"]["train"].contains("success_rate"));
  EXPECT_EQ(doc["termination"]["reason"], "max_evaluations");
  EXPECT_EQ(doc["termination"]["message"], "evaluation budget used (9 evaluations)");
  EXPECT_EQ(doc["termination"]["nlopt_result"], "NLOPT_FORCED_STOP");
  EXPECT_EQ(doc["evaluations"], 9);
  EXPECT_EQ(doc["history"].size(), 9u);
  EXPECT_EQ(doc["improvement"]["improved_on_validation"], true);
  EXPECT_EQ(doc["spec"], tune_to_json(r.spec));

  const std::string csv = tune_history_csv(r);
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "evaluation,k1,lambda,mu,objective,success_rate,feasible,gradient_probe,seconds");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 9);
  EXPECT_EQ(csv.substr(header.size() + 1, 15), "0,0.15,3,0.5,2.");  // the initial point, exactly
}

}  // namespace
}  // namespace ftclab
