// Adversarial tuning rounds: a synthetic plant whose worst case lies outside
// the sampled range, so that plain tuning leaves it and the rounds find it,
// add it, and tune it away; the added cases are the reported ones and run in
// the next round's training set; stop_below, cancellation, thread counts, the
// spec's checks and defaults, and the result documents.
#include <atomic>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "optimizer/compare.hpp"
#include "optimizer/tune.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// The error is (log(k1 / 0.8) + 2 a)^2, a the disturbance amplitude. The
// samples draw a in [0, 0.1] and the box spans [0, 1]: tuned on the samples
// alone, log(k1 / 0.8) is about -0.1 and a = 1 leaves (1.9)^2 = 3.61; the
// minimax over the box is log(k1 / 0.8) = -1 with 1 left.
SimResult synthetic(const Scenario& s, const SimOptions&) {
  SimResult r;
  const double x = std::log(s.controller.gain("k1")[0] / 0.8) + 2 * s.disturbance.amplitude[0];
  r.metrics.max_error_after_settle = x * x;
  r.metrics.success = r.metrics.max_error_after_settle <= s.evaluation.tolerance;
  return r;
}

json robust_spec() {
  return json::parse(R"({
    "campaign": {
      "scenario": {"simulation": {"duration": 0.01}, "evaluation": {"settle_time": 0.0}},
      "seed": 5,
      "dispersions": [{"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.1}]
    },
    "controller": "aftc",
    "parameters": [{"name": "k1", "low": 0.01, "high": 5, "scale": "log"}],
    "objective": {"metric": "max_error_after_settle", "aggregate": "max"},
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 40,
    "xtol_abs": 1e-7,
    "train_samples": 8,
    "validation_samples": 16,
    "robust": {
      "rounds": 2,
      "add_worst": 1,
      "falsify": {"box": [{"path": "/disturbance/amplitude/0", "low": 0, "high": 1}], "max_evaluations": 30}
    }
  })");
}

TuneOptions synthetic_options() {
  TuneOptions o;
  o.simulator = synthetic;
  return o;
}

TEST(RobustTune, PlainTuningLeavesTheWorstCaseAndTheRoundsTuneItAway) {
  json plain = robust_spec();
  plain["robust"]["rounds"] = 0;  // round 0 only: plain tuning, then the search reports what it leaves
  const TuneResult p = tune(tune_from_json(plain), synthetic_options());
  ASSERT_EQ(p.rounds.size(), 1u);
  EXPECT_EQ(p.robust_stop, "rounds");
  EXPECT_TRUE(p.rounds[0].added.empty());
  ASSERT_TRUE(p.rounds[0].worst.found);
  EXPECT_GT(p.rounds[0].worst.value, 3.3);  // about 3.61 at a = 1
  EXPECT_GT(p.rounds[0].worst.values[0], 0.95);

  const TuneResult r = tune(tune_from_json(robust_spec()), synthetic_options());
  ASSERT_EQ(r.rounds.size(), 3u);
  EXPECT_EQ(r.robust_stop, "rounds");
  EXPECT_NEAR(r.rounds[0].worst.value, p.rounds[0].worst.value, 1e-12);  // round 0 is the plain tuning
  EXPECT_LT(r.rounds.back().worst.value, 1.2);  // the minimax leaves 1
  EXPECT_NEAR(std::log(r.best.gains[0] / 0.8), -1.0, 0.05);
  EXPECT_EQ(r.best.gains, r.rounds.back().gains);
  // The training objective of the last round includes the added case.
  EXPECT_GT(r.rounds.back().train_objective, 0.8);
  ASSERT_TRUE(r.validated);
}

TEST(RobustTune, AddedCasesAreTheReportedOnesAndRunInTheNextRound) {
  std::mutex m;
  std::set<std::pair<int, double>> seen;  // (round of the evaluation, amplitude) of every training simulation
  std::atomic<int> round{-1};
  std::atomic<long long> calls{0};  // every simulation the tuning ran
  TuneOptions o;
  o.threads = 2;
  o.progress = [&](const TuneProgress& p) { round = p.phase == TuneProgress::Phase::search ? p.round : -1; };
  o.simulator = [&](const Scenario& s, const SimOptions& so) {
    ++calls;
    {
      const std::lock_guard<std::mutex> lock(m);
      seen.insert({round.load(), s.disturbance.amplitude[0]});
    }
    return synthetic(s, so);
  };
  json doc = robust_spec();
  doc["robust"]["add_worst"] = 2;
  const TuneSpec spec = tune_from_json(doc);
  const TuneResult r = tune(spec, o);
  ASSERT_EQ(r.rounds.size(), 3u);
  long long expected = 0, fixed = 0;
  for (std::size_t i = 0; i < r.rounds.size(); ++i) {
    const RobustRound& round_i = r.rounds[i];
    EXPECT_EQ(round_i.round, static_cast<int>(i));
    EXPECT_EQ(round_i.train_cases, 8 + fixed);
    expected += round_i.evaluations * round_i.train_cases + round_i.worst_case_evaluations;
    if (i + 1 < r.rounds.size()) {
      ASSERT_EQ(round_i.added.size(), 2u) << i;
      EXPECT_EQ(round_i.added[0], round_i.worst.values);  // the worst found comes first
      EXPECT_GE(std::abs(round_i.added[0][0] - round_i.added[1][0]), kDistinctCases);
      // The next round's evaluations ran each added case. (Progress reports a round's evaluation after it
      // ran: the first evaluation of a round is labelled -1, the later ones with the round.)
      for (const std::vector<double>& a : round_i.added)
        EXPECT_TRUE(seen.count({static_cast<int>(i) + 1, a[0]})) << "round " << i + 1 << " did not run a = " << a[0];
      fixed += 2;
    } else {
      EXPECT_TRUE(round_i.added.empty());
    }
    // A round never runs the cases added after it.
    for (std::size_t later = i; later < r.rounds.size(); ++later)
      for (const std::vector<double>& a : r.rounds[later].added)
        EXPECT_FALSE(seen.count({static_cast<int>(i), a[0]})) << "round " << i << " ran a later case a = " << a[0];
  }
  EXPECT_EQ(r.simulations, expected + 2 * 16);
  EXPECT_EQ(calls.load(), expected + 2 * 16);  // each evaluation really ran its samples and every fixed case so far
  EXPECT_EQ(r.worst_case_simulations, r.rounds[0].worst_case_evaluations + r.rounds[1].worst_case_evaluations +
                                          r.rounds[2].worst_case_evaluations);

  // The history is numbered across the rounds and says each evaluation's round.
  long long evaluations = 0;
  for (const RobustRound& round_i : r.rounds) evaluations += round_i.evaluations;
  ASSERT_EQ(r.search.evaluations(), evaluations);
  int last_round = 0;
  for (std::size_t k = 0; k < r.search.history.size(); ++k) {
    EXPECT_EQ(r.search.history[k].evaluation, static_cast<long long>(k));
    const int rk = r.search.history[k].value.details.at("round").get<int>();
    EXPECT_GE(rk, last_round);
    last_round = rk;
  }
  EXPECT_EQ(r.search.history[static_cast<std::size_t>(r.rounds[0].evaluations)].value.details.at("round"), 1);
  // Each round starts from the previous round's best gains.
  EXPECT_EQ(r.search.history[static_cast<std::size_t>(r.rounds[0].evaluations)].values, r.rounds[0].gains);

  const json result = tune_result_json(r);
  const json& rounds = result["robust"]["rounds"];
  ASSERT_EQ(rounds.size(), 3u);
  EXPECT_EQ(rounds[0]["added"][0]["/disturbance/amplitude/0"], r.rounds[0].added[0][0]);
  EXPECT_EQ(rounds[1]["train_cases"], 10);
  EXPECT_EQ(rounds[2]["worst_found"], r.rounds[2].worst.value);
  EXPECT_EQ(result["robust"]["worst_left"]["value"], r.rounds[2].worst.value);
  EXPECT_EQ(result["robust"]["stop"], "rounds");
  EXPECT_EQ(result["history"][static_cast<std::size_t>(r.rounds[0].evaluations)]["round"], 1);

  std::istringstream csv(tune_history_csv(r));
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "evaluation,round,k1,objective,success_rate,feasible,gradient_probe,seconds");
  EXPECT_EQ(first.substr(0, 4), "0,0,");

  // One thread gives the same result to the last bit.
  TuneOptions one = synthetic_options();
  one.threads = 1;
  const TuneResult s = tune(spec, one);
  ASSERT_EQ(s.search.evaluations(), r.search.evaluations());
  for (std::size_t k = 0; k < s.search.history.size(); ++k)
    EXPECT_EQ(s.search.history[k].value.objective, r.search.history[k].value.objective);
  EXPECT_EQ(s.best.gains, r.best.gains);
}

TEST(RobustTune, StopBelowEndsTheRoundsEarly) {
  json doc = robust_spec();
  doc["robust"]["stop_below"] = 100.0;  // the first worst case found is below: no adversarial round
  const TuneResult r = tune(tune_from_json(doc), synthetic_options());
  ASSERT_EQ(r.rounds.size(), 1u);
  EXPECT_EQ(r.robust_stop, "stop_below");
  EXPECT_TRUE(r.rounds[0].added.empty());
  EXPECT_TRUE(r.validated);
}

TEST(RobustTune, ACancelInTheWorstCaseSearchKeepsTheRoundsSoFar) {
  std::atomic<bool> cancel{false};
  TuneOptions o = synthetic_options();
  o.cancel = &cancel;
  o.progress = [&](const TuneProgress& p) {
    if (p.phase == TuneProgress::Phase::worst_case && p.round == 1 && p.search.evaluations == 5) cancel = true;
  };
  const TuneResult r = tune(tune_from_json(robust_spec()), o);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.robust_stop, "cancelled");
  ASSERT_EQ(r.rounds.size(), 2u);
  EXPECT_EQ(r.rounds[0].added.size(), 1u);
  EXPECT_TRUE(r.rounds[1].added.empty());
  EXPECT_FALSE(r.validated);
  EXPECT_EQ(tune_result_json(r)["robust"]["stop"], "cancelled");
  EXPECT_FALSE(r.rounds[1].searched);
  EXPECT_TRUE(tune_result_json(r)["robust"]["worst_left"].is_null());  // the final gains' search did not finish
}

TEST(RobustTune, SpecChecksDefaultsAndRoundTrip) {
  const TuneSpec spec = tune_from_json(robust_spec());
  ASSERT_TRUE(spec.robust);
  EXPECT_EQ(spec.tuning_rounds(), 3);
  EXPECT_EQ(spec.evaluation_budget(), 120);
  EXPECT_EQ(spec.robust->search.algorithm, NLOPT_GN_DIRECT_L);
  const json normalised = tune_to_json(spec);
  EXPECT_TRUE(normalised["robust"]["stop_below"].is_null());
  EXPECT_EQ(tune_to_json(tune_from_json(normalised)), normalised);
  // Without a robust block: null in the normalised document, read back as none.
  json plain = robust_spec();
  plain.erase("robust");
  const json p = tune_to_json(tune_from_json(plain));
  EXPECT_TRUE(p["robust"].is_null());
  EXPECT_FALSE(tune_from_json(p).robust);
  EXPECT_EQ(tune_from_json(p).evaluation_budget(), 40);

  // The default box: uniform and loguniform over their support, a normal
  // within mean +- 3 std (and its truncation), no choice or constant.
  json d = robust_spec();
  d["robust"]["falsify"].erase("box");
  d["campaign"]["dispersions"] = json::parse(R"([
    {"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.1},
    {"path": "/plant/base_mass_scale", "distribution": "normal", "mean": 1, "std": 0.05, "low": 0.9},
    {"path": "/plant/base_inertia_scale", "distribution": "loguniform", "low": 0.5, "high": 2},
    {"path": "/disturbance/amplitude/1", "distribution": "choice", "values": [0, 0.2]},
    {"path": "/evaluation/tolerance", "distribution": "constant", "value": 0.01}
  ])");
  const TuneSpec def = tune_from_json(d);
  ASSERT_EQ(def.robust->box.size(), 3u);
  EXPECT_EQ(def.robust->box[0].high, 0.1);
  EXPECT_EQ(def.robust->box[1].low, 0.9);
  EXPECT_DOUBLE_EQ(def.robust->box[1].high, 1.15);
  EXPECT_TRUE(def.robust->box[2].log);

  const auto error_at = [](const json& doc) {
    try {
      tune_from_json(doc);
    } catch (const SpecError& e) {
      return e.path();
    }
    return std::string("(accepted)");
  };
  json e = robust_spec();
  e["robust"]["rounds"] = -1;
  EXPECT_EQ(error_at(e), "/robust/rounds");
  e = robust_spec();
  e["robust"]["rounds"] = kMaxRobustRounds + 1;
  EXPECT_EQ(error_at(e), "/robust/rounds");
  e = robust_spec();
  e["robust"]["add_worst"] = 0;
  EXPECT_EQ(error_at(e), "/robust/add_worst");
  e = robust_spec();
  e["robust"]["stop_below"] = "low";
  EXPECT_EQ(error_at(e), "/robust/stop_below");
  e = robust_spec();
  e["robust"]["falsify"]["algorithm"] = "LN_BOBYQA";
  EXPECT_EQ(error_at(e), "/robust/falsify/algorithm");
  e = robust_spec();
  e["robust"]["falsify"]["max_evaluations"] = 0;
  EXPECT_EQ(error_at(e), "/robust/falsify/max_evaluations");
  e = robust_spec();
  e["robust"]["falsify"]["box"][0]["path"] = "/controller/gains/k1";
  EXPECT_EQ(error_at(e), "/robust/falsify/box/0/path");
  e = robust_spec();
  e["robust"]["falsify"]["box"][0]["high"] = -1;
  EXPECT_EQ(error_at(e), "/robust/falsify/box/0/high");
  e = robust_spec();
  e["robust"]["falsify"]["box"][0]["path"] = "/no/such";
  EXPECT_EQ(error_at(e), "/robust/falsify/box/0/path");
  e = robust_spec();
  e["robust"]["extra"] = 1;
  EXPECT_EQ(error_at(e), "/robust/extra");
  e = robust_spec();
  e["robust"]["falsify"]["rounds"] = 1;
  EXPECT_EQ(error_at(e), "/robust/falsify/rounds");
  e = robust_spec();
  e["robust"] = 3;
  EXPECT_EQ(error_at(e), "/robust");
  e = robust_spec();
  e["robust"]["falsify"].erase("box");
  e["campaign"]["dispersions"] = json::array();
  EXPECT_EQ(error_at(e), "/robust/falsify/box");
}

TEST(RobustTune, CompareRunsTheRoundsForEveryContender) {
  json doc = robust_spec();
  doc.erase("controller");
  const json params = doc["parameters"];
  doc.erase("parameters");
  doc["max_evaluations"] = 10;
  doc["robust"]["rounds"] = 1;
  doc["contenders"] = json::array({json{{"controller", "aftc"}, {"parameters", params}},
                                   json{{"controller", "ctc"}, {"parameters", json::parse(R"([{"name": "kp", "low": 0.1, "high": 4}])")}}});
  const CompareSpec spec = compare_from_json(doc);
  CompareOptions o;
  o.simulator = [](const Scenario& s, const SimOptions& so) {
    if (s.controller.type == "aftc") return synthetic(s, so);
    SimResult r;
    r.metrics.max_error_after_settle = 1.0 + s.disturbance.amplitude[0];
    return r;
  };
  const CompareResult r = compare(spec, o);
  ASSERT_EQ(r.contenders.size(), 2u);
  for (const TuneResult& t : r.contenders) EXPECT_EQ(t.rounds.size(), 2u) << t.spec.controller;
  const json doc_out = compare_result_json(r);
  EXPECT_EQ(doc_out["contenders"][1]["robust"]["rounds"].size(), 2u);
  std::istringstream csv(compare_history_csv(r));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "contender,evaluation,round,objective,feasible,success_rate,seconds");
}

}  // namespace
}  // namespace ftclab
