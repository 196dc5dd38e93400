// Worst-case search: a planted narrow worst case in a small box is found by
// the global search and beats random sampling on the same budget; the real
// simulator's worst case replays from its scenario; cancellation.
#include "optimizer/falsify.hpp"

#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// The planted worst case: in the box's unit coordinates (u, v) the error is
// a narrow peak of height 1 at (0.37, 0.81) on a gentle slope towards it.
SimResult planted(const Scenario& s, const SimOptions&) {
  const double u = (s.faults[0].effectiveness - 0.2) / 0.8;
  const double v = (s.faults[0].start - 1.0) / 14.0;
  const double d2 = (u - 0.37) * (u - 0.37) + (v - 0.81) * (v - 0.81);
  SimResult r;
  r.metrics.max_error_after_settle = 0.8 * std::exp(-d2 / (2 * 0.03 * 0.03)) + 0.2 * std::exp(-d2 / (2 * 0.3 * 0.3));
  return r;
}

json planted_spec() {
  return json::parse(R"({
    "scenario": {"simulation": {"duration": 0.01}, "evaluation": {"settle_time": 0.0},
                 "faults": [{"actuator": 0, "start": 5.0, "effectiveness": 0.6}]},
    "box": [{"path": "/faults/0/effectiveness", "low": 0.2, "high": 1.0},
            {"path": "/faults/0/start", "low": 1.0, "high": 15.0}],
    "metric": "max_error_after_settle",
    "algorithm": "GN_DIRECT_L",
    "max_evaluations": 150,
    "random_seed": 4
  })");
}

TEST(Falsify, FindsAPlantedWorstCaseBetterThanRandomSampling) {
  FalsifyOptions o;
  o.simulator = planted;
  const FalsifyResult r = falsify(falsify_from_json(planted_spec()), o);
  ASSERT_TRUE(r.worst.found);
  EXPECT_GT(r.worst.value, 0.99);  // the peak's top is 1
  EXPECT_NEAR(r.worst.values[0], 0.2 + 0.8 * 0.37, 0.8 * 0.01);
  EXPECT_NEAR(r.worst.values[1], 1.0 + 14 * 0.81, 14 * 0.01);
  ASSERT_TRUE(r.random_done);
  EXPECT_EQ(r.random_samples, r.search.evaluations());  // the same budget
  EXPECT_LT(r.random_worst.value, 0.9);
  EXPECT_TRUE(r.search_beat_sampling());
  EXPECT_TRUE(r.replay_matches);
  const json doc = falsify_result_json(r);
  EXPECT_EQ(doc["search_beat_sampling"], true);
  EXPECT_GT(doc["margin"].get<double>(), 0.09);
  EXPECT_EQ(doc["worst"]["values"]["/faults/0/start"], r.worst.values[1]);
  EXPECT_EQ(scenario_from_json(r.worst_scenario).faults[0].effectiveness, r.worst.values[0]);
}

TEST(Falsify, OtherGlobalAlgorithmsAlsoBeatSamplingOnThePlantedCase) {
  for (const char* algorithm : {"GN_CRS2_LM", "G_MLSL_LDS"}) {
    json doc = planted_spec();
    doc["algorithm"] = algorithm;
    if (std::string(algorithm) == "G_MLSL_LDS") doc["local_algorithm"] = "LN_BOBYQA";
    doc["max_evaluations"] = 300;
    FalsifyOptions o;
    o.simulator = planted;
    const FalsifyResult r = falsify(falsify_from_json(doc), o);
    EXPECT_EQ(r.search.evaluations(), 300) << algorithm;
    EXPECT_TRUE(r.search_beat_sampling()) << algorithm << ": " << r.brief();
  }
}

TEST(Falsify, TheWorstCaseOfTheRealSimulatorReplaysFromItsScenario) {
  const json doc = json::parse(R"({
    "scenario": {"simulation": {"duration": 2.0, "dt": 0.002}, "evaluation": {"settle_time": 1.0},
                 "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.8}],
                 "controller": {"type": "ctc"}},
    "box": [{"path": "/faults/0/effectiveness", "low": 0.1, "high": 1.0}],
    "metric": "max_error_after_settle",
    "max_evaluations": 12
  })");
  const FalsifySpec spec = falsify_from_json(doc);
  const FalsifyResult r = falsify(spec);
  ASSERT_TRUE(r.worst.found);
  EXPECT_EQ(r.search.evaluations(), 12);
  EXPECT_GE(r.worst.value, r.nominal.value);
  EXPECT_TRUE(r.replay_matches);
  EXPECT_GT(r.worst_run.trace.rows(), 0u);
  // `ftclab simulate` of the saved scenario gives the same metric.
  const SimResult again = simulate(scenario_from_json(r.worst_scenario));
  EXPECT_EQ(again.metrics.max_error_after_settle, r.worst.metrics.max_error_after_settle);
  EXPECT_EQ(r.random_errors, 0);
}

TEST(Falsify, InvalidCombinationsAreNeverTheWorstCase) {
  // A link's mass centre must lie on the link: com <= length holds at every
  // corner checked alone, not for every combination.
  const json doc = json::parse(R"({
    "scenario": {"simulation": {"duration": 0.01}, "evaluation": {"settle_time": 0.0}},
    "box": [{"path": "/robot/links/0/length", "low": 1.6, "high": 3.0},
            {"path": "/robot/links/0/com", "low": 0.5, "high": 2.5}],
    "max_evaluations": 40
  })");
  FalsifyOptions o;
  o.simulator = [](const Scenario& s, const SimOptions&) {
    SimResult r;
    r.metrics.max_error_after_settle = s.robot.links[0].com;  // worst: the largest valid com
    return r;
  };
  const FalsifyResult r = falsify(falsify_from_json(doc), o);
  ASSERT_TRUE(r.worst.found);
  EXPECT_LE(r.worst.values[1], r.worst.values[0]);  // valid: com <= length
  EXPECT_GT(r.worst.value, 2.0);
  bool some_invalid = false;
  for (const SearchRecord& rec : r.search.history) some_invalid |= !rec.value.details["error"].get<std::string>().empty();
  EXPECT_TRUE(some_invalid);
}

TEST(Falsify, CancellationStopsTheSearchAndSkipsTheBaseline) {
  std::atomic<bool> cancel{false};
  FalsifyOptions o;
  o.simulator = planted;
  o.cancel = &cancel;
  o.progress = [&](const SearchProgress& p) {
    if (p.evaluations == 10) cancel = true;
  };
  const FalsifyResult r = falsify(falsify_from_json(planted_spec()), o);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.search.evaluations(), 10);
  EXPECT_FALSE(r.random_done);
  EXPECT_TRUE(r.worst.found);
  EXPECT_EQ(falsify_result_json(r)["termination"]["reason"], "cancelled");
}

}  // namespace
}  // namespace ftclab
