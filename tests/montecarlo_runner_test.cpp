// The campaign runner: bit-identical results for any thread count and order,
// replay of one sample, per-sample failures recorded on their rows, the
// deterministic early stop, cancellation, and the per-controller gains rule.
#include "core/montecarlo/runner.hpp"

#include <algorithm>
#include <cstring>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/controllers/registry.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/statistics.hpp"
#include "core/scenario/scenario_json.hpp"
#include "tests/montecarlo_fixtures.hpp"

namespace ftclab {
namespace {
RunOptions threads(int n) {
  RunOptions o;
  o.threads = n;
  return o;
}
}  // namespace
}  // namespace ftclab

namespace ftclab {
namespace {

using nlohmann::json;
using testing::short_campaign;

bool same_bits(const Metrics& a, const Metrics& b) {
  for (std::size_t m = 0; m < metric_names().size(); ++m) {
    const double x = metric_value(a, m), y = metric_value(b, m);
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

TEST(Runner, IdenticalForOneAndTwoThreads) {
  const CampaignSpec spec = campaign_from_json(short_campaign(24));
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const CampaignResult a = run_campaign(spec, one), b = run_campaign(spec, two);
  EXPECT_EQ(a.threads, 1);
  EXPECT_EQ(b.threads, 2);
  ASSERT_EQ(a.samples.size(), 24u);
  ASSERT_EQ(b.samples.size(), 24u);
  EXPECT_EQ(a.termination, Termination::completed);
  EXPECT_EQ(a.errors(), 0);
  EXPECT_EQ(samples_csv(a), samples_csv(b));
  json sa = summary_json(a), sb = summary_json(b);
  for (json* s : {&sa, &sb})
    for (const char* volatile_key : {"wall_time_s", "sims_per_second", "threads"}) s->erase(volatile_key);
  EXPECT_EQ(sa, sb);
  // The runs are real and differ between samples and controllers.
  std::set<double> errors;
  for (const SampleOutcome& s : a.samples)
    for (const RunRecord& r : s.runs) errors.insert(r.metrics.max_error_after_settle);
  EXPECT_EQ(errors.size(), 48u);
}

TEST(Runner, AnySampleAloneInAnyOrderEqualsItsCampaignRow) {
  const CampaignSpec spec = campaign_from_json(short_campaign(12));
  const CampaignResult campaign = run_campaign(spec, threads(2));
  const Sampler sampler(spec.sampler, spec.seed, spec.samples, static_cast<int>(spec.dispersions.size()));
  for (long long i = spec.samples - 1; i >= 0; --i) {
    const SampleOutcome alone = run_sample(spec, sampler, i);
    const SampleOutcome& row = campaign.samples[i];
    EXPECT_EQ(alone.codes, row.codes);
    EXPECT_EQ(alone.noise_seed, row.noise_seed);
    for (std::size_t c = 0; c < spec.controllers.size(); ++c) EXPECT_TRUE(same_bits(alone.runs[c].metrics, row.runs[c].metrics));
    EXPECT_EQ(sample_csv_rows(spec, alone), sample_csv_rows(spec, row));
  }
  // Replay of one controller (what `ftclab mc --replay I --controller ctc` does) with a trace.
  CampaignSpec only_ctc = spec;
  only_ctc.controllers = {Contender::plain("ctc")};
  std::vector<SimResult> results;
  SimOptions with_trace;
  with_trace.record_trace = true;
  const SampleOutcome replay = run_sample(only_ctc, sampler, 5, with_trace, {}, &results);
  EXPECT_TRUE(same_bits(replay.runs[0].metrics, campaign.samples[5].runs[1].metrics));
  ASSERT_EQ(results.size(), 1u);
  EXPECT_GT(results[0].trace.rows(), 100u);
  // And the metrics JSON it prints is the row's.
  EXPECT_EQ(sample_json(only_ctc, replay)["runs"][0]["metrics"], metrics_to_json(campaign.samples[5].runs[1].metrics));
}

TEST(Runner, SampleScenarioCarriesTheDrawsAndTheNoiseSeed) {
  const CampaignSpec spec = campaign_from_json(short_campaign(4));
  const Sampler sampler(spec.sampler, spec.seed, spec.samples, 4);
  double codes[4];
  draw_sample(spec, sampler, 2, codes);
  const Scenario s = sample_scenario(spec, codes, 12345);
  EXPECT_EQ(s.faults[0].effectiveness, codes[0]);
  EXPECT_EQ(s.faults[1].start, codes[1]);
  EXPECT_EQ(s.disturbance.amplitude[0], codes[2]);
  EXPECT_EQ(s.plant.base_mass_scale, codes[3]);
  EXPECT_EQ(s.faults[1].effectiveness, 0.8);  // not dispersed: the scenario's value
  EXPECT_EQ(s.simulation.seed, 12345u);
  // Each sample has its own noise seed; with noise_seed "scenario" all keep the scenario's.
  const CampaignResult r = run_campaign(spec, threads(1));
  EXPECT_NE(r.samples[0].noise_seed, r.samples[1].noise_seed);
  json fixed = short_campaign(4);
  fixed["noise_seed"] = "scenario";
  const CampaignSpec fixed_spec = campaign_from_json(fixed);
  EXPECT_EQ(sample_scenario(fixed_spec, codes, 12345).simulation.seed, 1u);
  EXPECT_EQ(samples_csv_header(fixed_spec).find("/simulation/seed"), std::string::npos);
  EXPECT_NE(samples_csv_header(spec).find("/simulation/seed"), std::string::npos);
}

// Two dispersions valid alone but not together (settle 1.8 s with a 1.5-s
// run), a gain that makes CTC diverge, and a simulator that throws for one sample.
TEST(Runner, DivergedAndFailingSamplesAreRowsNotErrors) {
  json doc = {{"samples", 40}, {"seed", 3}, {"controllers", {"ctc"}}};
  doc["scenario"] = json::parse(R"({
    "controller": {"type": "ctc", "gains": {"kp": 0.4}},
    "simulation": {"duration": 2.0, "dt": 0.01}, "evaluation": {"settle_time": 1.0}})");
  doc["dispersions"] = json::parse(R"([
    {"path": "/controller/gains/kp", "distribution": "choice", "values": [0.4, 1e7]},
    {"path": "/simulation/duration", "distribution": "choice", "values": [2.0, 1.5]},
    {"path": "/evaluation/settle_time", "distribution": "choice", "values": [1.0, 1.8]}])");
  const CampaignSpec spec = campaign_from_json(doc);
  // Poison the first sample whose scenario is valid.
  const Sampler sampler(spec.sampler, spec.seed, spec.samples, 3);
  long long poisoned = 0;
  for (double c[3];; ++poisoned) {
    draw_sample(spec, sampler, poisoned, c);
    if (!(c[1] == 1 && c[2] == 1)) break;
  }
  const std::uint64_t poisoned_seed = sample_noise_seed(spec.seed, poisoned);
  RunOptions options;
  options.threads = 2;
  options.simulator = [poisoned_seed](const Scenario& s, const SimOptions& o) {
    if (s.simulation.seed == poisoned_seed) throw std::runtime_error("injected failure, with \"quotes\", and commas");
    return simulate(s, o);
  };
  const CampaignResult r = run_campaign(spec, options);
  ASSERT_EQ(r.samples.size(), 40u);
  EXPECT_EQ(r.termination, Termination::completed);
  long long invalid = 0, diverged = 0, injected = 0;
  for (const SampleOutcome& s : r.samples) {
    const RunRecord& run = s.runs[0];
    const bool bad_combination = s.codes[1] == 1 && s.codes[2] == 1;  // duration 1.5, settle 1.8
    if (bad_combination) {
      ++invalid;
      EXPECT_NE(run.error.find("/evaluation/settle_time: must be < duration = 1.5, got 1.8"), std::string::npos) << run.error;
    } else if (s.index == poisoned) {
      ++injected;
      EXPECT_EQ(run.error, "injected failure, with \"quotes\", and commas");
    } else {
      EXPECT_TRUE(run.ok()) << run.error;
      const bool stiff = s.codes[0] == 1;  // kp = 1e7 at dt = 0.01 blows up
      EXPECT_EQ(run.metrics.diverged, stiff) << s.index;
      if (stiff) {
        ++diverged;
        EXPECT_TRUE(std::isnan(run.metrics.max_error_after_settle));
        EXPECT_FALSE(run.metrics.success);
      }
    }
  }
  EXPECT_GT(invalid, 0);
  EXPECT_GT(diverged, 0);
  EXPECT_EQ(injected, 1);
  EXPECT_EQ(r.errors(), invalid + injected);
  const json summary = summary_json(r);
  const json& ctc = summary["controllers"]["ctc"];
  EXPECT_EQ(ctc["errors"], invalid + injected);
  EXPECT_EQ(ctc["diverged"], diverged);
  EXPECT_EQ(ctc["metrics"]["max_error_after_settle"]["nan"], diverged);
  EXPECT_EQ(ctc["metrics"]["max_error_after_settle"]["count"], 40 - invalid - injected - diverged);
  // The worst samples are the diverged ones.
  EXPECT_EQ(ctc["worst"][0]["diverged"], true);
  EXPECT_EQ(ctc["worst"][0]["max_error_after_settle"], nullptr);
}

TEST(Runner, NothingEscapesWhenEveryRunThrows) {
  const CampaignSpec spec = campaign_from_json(short_campaign(10));
  RunOptions options;
  options.threads = 2;
  options.simulator = [](const Scenario&, const SimOptions&) -> SimResult { throw std::logic_error(""); };
  const CampaignResult r = run_campaign(spec, options);
  EXPECT_EQ(r.samples.size(), 10u);
  EXPECT_EQ(r.errors(), 20);
  EXPECT_EQ(r.samples[3].runs[1].error, "exception without a message");
  const json summary = summary_json(r);
  // A run with an error is no success: 0 of 10, with the interval of 0 of 10 (not "- [-, -]").
  EXPECT_EQ(summary["controllers"]["aftc"]["errors"], 10);
  EXPECT_EQ(summary["controllers"]["aftc"]["success_rate"], 0.0);
  const Interval none = wilson_interval(0, 10);
  EXPECT_EQ(summary["controllers"]["aftc"]["success_ci95"], json({none.lo, none.hi}));
  EXPECT_GT(none.hi, 0.2);
  EXPECT_EQ(summary_table(summary).find("- [-, -]"), std::string::npos) << summary_table(summary);
}

// A synthetic simulator whose success depends on the sample's noise seed,
// so that the stop point can be computed independently.
SimResult coin_run(const Scenario& s, const SimOptions&) {
  SimResult r;
  r.metrics.success = s.simulation.seed % 10 != 0;  // ~90% success
  r.metrics.max_error_after_settle = static_cast<double>(s.simulation.seed % 1000) * 1e-5;
  return r;
}

TEST(Runner, EarlyStopAtADeterministicCheckpoint) {
  json doc = short_campaign(2000);
  doc["controllers"] = {"aftc"};
  doc["stop"] = {{"ci_halfwidth", 0.05}, {"check_every", 64}};
  const CampaignSpec spec = campaign_from_json(doc);
  // Expected: the first multiple of 64 at which the Wilson half-width is <= 0.05.
  long long expected = -1, successes = 0;
  for (long long i = 0; i < spec.samples; ++i) {
    successes += sample_noise_seed(spec.seed, i) % 10 != 0;
    if ((i + 1) % 64 == 0 && wilson_interval(successes, i + 1).halfwidth() <= 0.05) {
      expected = i + 1;
      break;
    }
  }
  ASSERT_GT(expected, 64);
  ASSERT_LT(expected, 2000);
  for (int threads : {1, 2}) {
    RunOptions options;
    options.threads = threads;
    options.simulator = coin_run;
    const CampaignResult r = run_campaign(spec, options);
    EXPECT_EQ(r.termination, Termination::stopped_early);
    EXPECT_FALSE(r.partial());
    EXPECT_EQ(static_cast<long long>(r.samples.size()), expected) << threads << " threads";
    EXPECT_EQ(summary_json(r)["samples_run"], expected);
  }
  // Every controller must be narrow enough: a second, coin-flip controller keeps it going.
  doc["controllers"] = {"aftc", "ctc"};
  const CampaignSpec two = campaign_from_json(doc);
  RunOptions options;
  options.simulator = [](const Scenario& s, const SimOptions& o) {
    SimResult r = coin_run(s, o);
    if (s.controller.type == "ctc") r.metrics.success = s.simulation.seed % 2 == 0;
    return r;
  };
  const CampaignResult r = run_campaign(two, options);
  EXPECT_GT(static_cast<long long>(r.samples.size()), expected);
  EXPECT_EQ(r.samples.size() % 64, 0u);
}

TEST(Runner, CancelKeepsTheFinishedSamplesConsistent) {
  const CampaignSpec spec = campaign_from_json(short_campaign(400));
  std::atomic<bool> cancel{false};
  RunOptions options;
  options.threads = 2;
  options.cancel = &cancel;
  long long calls = 0;
  bool saw_finished = false;
  options.progress = [&](const CampaignProgress& p) {
    ++calls;
    EXPECT_EQ(p.samples_total, 400);
    EXPECT_EQ(p.runs_done, 2 * p.samples_done);
    if (p.samples_done >= 6) cancel = true;
    saw_finished = p.finished;
  };
  const CampaignResult r = run_campaign(spec, options);
  EXPECT_EQ(r.termination, Termination::interrupted);
  EXPECT_TRUE(r.partial());
  EXPECT_GE(r.samples.size(), 6u);
  EXPECT_LT(r.samples.size(), 20u);  // at most the samples in flight finish after the request
  EXPECT_TRUE(saw_finished);
  EXPECT_GT(calls, 1);
  const Sampler sampler(spec.sampler, spec.seed, spec.samples, 4);
  long long last = -1;
  for (const SampleOutcome& s : r.samples) {
    EXPECT_GT(s.index, last);  // in order, each once
    last = s.index;
    EXPECT_EQ(sample_csv_rows(spec, s), sample_csv_rows(spec, run_sample(spec, sampler, s.index)));
  }
  const json summary = summary_json(r);
  EXPECT_EQ(summary["partial"], true);
  EXPECT_EQ(summary["termination"], "interrupted");
  EXPECT_EQ(summary["samples_run"], r.samples.size());
  EXPECT_EQ(summary["samples_requested"], 400);
}

TEST(Runner, EachControllerUsesItsOwnGains) {
  // The scenario's block is CTC with kp = 0.5: the CTC run uses it, AFTC its defaults.
  json doc = {{"samples", 2}, {"controllers", {"ctc", "aftc"}}, {"noise_seed", "scenario"}};
  doc["scenario"] = testing::short_scenario();
  doc["scenario"]["controller"] = {{"type", "ctc"}, {"gains", {{"kp", 0.5}}}};
  const CampaignSpec spec = campaign_from_json(doc);
  const CampaignResult r = run_campaign(spec, threads(1));
  Scenario ctc = scenario_from_json(doc["scenario"]);
  Scenario aftc = scenario_from_json(testing::short_scenario());  // the default block is AFTC's
  EXPECT_TRUE(same_bits(r.samples[0].runs[0].metrics, simulate(ctc).metrics));
  EXPECT_TRUE(same_bits(r.samples[0].runs[1].metrics, simulate(aftc).metrics));
  ctc.controller.set_gain("kp", controller_description("ctc").find_gain("kp")->default_value);
  EXPECT_FALSE(same_bits(r.samples[0].runs[0].metrics, simulate(ctc).metrics));
}

TEST(Runner, BriefNamesTheOutcome) {
  const CampaignSpec spec = campaign_from_json(short_campaign(2));
  RunOptions options;
  options.simulator = coin_run;
  const std::string b = run_campaign(spec, options).brief();
  EXPECT_EQ(b.rfind("completed: 2 of 2 samples x 2 controllers = 4 runs", 0), 0u) << b;
}

}  // namespace
}  // namespace ftclab
