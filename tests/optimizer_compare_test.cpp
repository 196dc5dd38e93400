// ftclab compare: spec errors with their paths, the contenders tuned on the
// same training samples and validated on the same validation samples (seen
// by the simulator), the pairwise statistics against a hand computation,
// thread-count independence and cancellation.
#include "optimizer/compare.hpp"

#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include <gtest/gtest.h>

#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// A synthetic plant for two laws: aftc's error is a bowl in k1 with its
// minimum at 0.8, ctc's a bowl in kp with its minimum at 2; both add a
// sample-dependent offset from the dispersed disturbance amplitude, which
// also records the draws each controller saw.
std::mutex seen_mutex;
std::map<std::string, std::multiset<double>> seen;

SimResult synthetic(const Scenario& s, const SimOptions&) {
  const double amplitude = s.disturbance.amplitude[0];
  {
    const std::lock_guard<std::mutex> lock(seen_mutex);
    seen[s.controller.type].insert(amplitude);
  }
  SimResult r;
  double bowl = 0;
  if (s.controller.type == "aftc") bowl = std::pow(std::log(s.controller.gain("k1")[0] / 0.8), 2);
  else bowl = 0.05 + std::pow(std::log(s.controller.gain("kp")[0] / 2.0), 2);  // never as good as aftc
  r.metrics.max_error_after_settle = bowl + 0.01 * amplitude;
  r.metrics.max_torque = 10;
  r.metrics.success = r.metrics.max_error_after_settle <= 0.0735;
  return r;
}

json spec_doc() {
  return json::parse(R"({
    "campaign": {
      "scenario": {"simulation": {"duration": 0.01}, "evaluation": {"settle_time": 0.0}},
      "seed": 11,
      "dispersions": [{"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}]
    },
    "contenders": [
      {"controller": "aftc", "parameters": [{"name": "k1", "low": 0.01, "high": 5, "scale": "log"}]},
      {"controller": "ctc", "parameters": [{"name": "kp", "low": 0.05, "high": 50, "scale": "log"}]}
    ],
    "objective": {"metric": "max_error_after_settle", "aggregate": "mean"},
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 30,
    "train_samples": 12,
    "validation_samples": 40
  })");
}

std::string error_path(const json& doc) {
  try {
    compare_from_json(doc);
  } catch (const SpecError& e) {
    return e.path();
  }
  return "<no error>";
}

CompareOptions synthetic_options(int threads = 1) {
  CompareOptions o;
  o.simulator = synthetic;
  o.threads = threads;
  return o;
}

TEST(CompareSpec, ErrorsNameTheField) {
  json d = spec_doc();
  d.erase("contenders");
  EXPECT_EQ(error_path(d), "/contenders");
  d = spec_doc();
  d["contenders"].erase(1);
  EXPECT_EQ(error_path(d), "/contenders");  // at least two
  d = spec_doc();
  d["contenders"][1]["controller"] = "aftc";
  d["contenders"][1]["parameters"] = d["contenders"][0]["parameters"];
  EXPECT_EQ(error_path(d), "/contenders/1/controller");  // twice
  d = spec_doc();
  d["contenders"][1]["parameters"][0]["name"] = "k1";  // not a ctc gain
  EXPECT_EQ(error_path(d), "/contenders/1/parameters/0/name");
  d = spec_doc();
  d["contenders"][0]["controller"] = "nope";
  EXPECT_EQ(error_path(d), "/contenders/0/controller");
  d = spec_doc();
  d["contenders"][0]["extra"] = 1;
  EXPECT_EQ(error_path(d), "/contenders/0/extra");
  d = spec_doc();
  d["controller"] = "aftc";
  EXPECT_EQ(error_path(d), "/controller");  // per contender only
  d = spec_doc();
  d["max_evaluations"] = -3;
  EXPECT_EQ(error_path(d), "/max_evaluations");  // a shared field keeps its own path
  // The scenario's controller block belongs to the contender of its type; the
  // others start from their defaults.
  d = spec_doc();
  d["campaign"]["scenario"]["controller"] = {{"type", "aftc"}, {"gains", {{"k2", 0.7}}}};
  const CompareSpec with_gains = compare_from_json(d);
  EXPECT_EQ(scenario_from_json(with_gains.contenders[0].campaign.scenario).controller.gain("k2")[0], 0.7);
  EXPECT_EQ(scenario_from_json(with_gains.contenders[1].campaign.scenario).controller.type, "ctc");
  EXPECT_EQ(compare_to_json(compare_from_json(compare_to_json(with_gains))), compare_to_json(with_gains));
  // The normalised document reads back as the same spec.
  const CompareSpec s = compare_from_json(spec_doc());
  EXPECT_EQ(compare_to_json(compare_from_json(compare_to_json(s))), compare_to_json(s));
}

TEST(Compare, EveryContenderSeesTheSameSamplesAndTheStatisticsAreTheirs) {
  seen.clear();
  const CompareSpec spec = compare_from_json(spec_doc());
  const CompareResult r = compare(spec, synthetic_options());
  ASSERT_EQ(r.contenders.size(), 2u);
  ASSERT_TRUE(r.contenders[0].validated && r.contenders[1].validated);
  // Same budget and samples: each controller saw the same multiset of draws
  // per evaluation (training) and per validation pass.
  const TuneResult &a = r.contenders[0], &c = r.contenders[1];
  EXPECT_EQ(a.spec.campaign.seed, c.spec.campaign.seed);
  EXPECT_EQ(a.spec.validation_seed, c.spec.validation_seed);
  const auto distinct = [](const std::multiset<double>& m) { return std::set<double>(m.begin(), m.end()); };
  EXPECT_EQ(distinct(seen["aftc"]), distinct(seen["ctc"]));
  EXPECT_EQ(distinct(seen["aftc"]).size(), 12u + 40u);  // the training draws and the validation draws, nothing else
  // aftc's tuned error is lower on every validation sample (its bowl has no 0.05 floor).
  EXPECT_NEAR(a.best.gains[0], 0.8, 1e-2);
  EXPECT_NEAR(c.best.gains[0], 2.0, 1e-2);
  ASSERT_EQ(r.paired.size(), 2u);  // initial, then tuned
  const ComparePair& tuned = r.paired[1];
  EXPECT_TRUE(tuned.tuned);
  EXPECT_EQ(tuned.samples, 40);
  double mean = 0;
  for (std::size_t i = 0; i < 40; ++i)
    mean += a.best.validation.objective_values[i] - c.best.validation.objective_values[i];
  EXPECT_NEAR(tuned.difference.mean, mean / 40, 1e-15);
  EXPECT_EQ(tuned.a_lower_share, 1.0);
  EXPECT_TRUE(tuned.significant());
  const std::vector<std::string> verdicts = r.verdicts();
  ASSERT_EQ(verdicts.size(), 1u);
  EXPECT_EQ(verdicts[0].rfind("aftc is better than ctc, both tuned", 0), 0u) << verdicts[0];

  const json doc = compare_result_json(r);
  EXPECT_EQ(doc["contenders"].size(), 2u);
  EXPECT_EQ(doc["contenders"][1]["controller"], "ctc");
  EXPECT_TRUE(doc["contenders"][0]["tuned"]["validation"].contains("success_lower_95"));
  EXPECT_EQ(doc["paired"][1]["gains"], "tuned");
  EXPECT_EQ(doc["paired"][1]["a_lower_share"], 1.0);
  EXPECT_EQ(doc["verdict"].size(), 1u);
}

TEST(Compare, OneAndTwoThreadsGiveTheSameResult) {
  const CompareSpec spec = compare_from_json(spec_doc());
  json one = compare_result_json(compare(spec, synthetic_options(1)));
  json two = compare_result_json(compare(spec, synthetic_options(2)));
  for (json* d : {&one, &two}) {
    d->erase("wall_s");
    for (json& c : (*d)["contenders"]) c.erase("wall_s");
  }
  EXPECT_EQ(one.dump(), two.dump());
}

TEST(Compare, ACancelKeepsTheContendersThatFinished) {
  const CompareSpec spec = compare_from_json(spec_doc());
  std::atomic<bool> cancel{false};
  CompareOptions o = synthetic_options();
  o.cancel = &cancel;
  o.on_evaluation = [&](std::size_t contender, const SearchRecord& rec) {
    if (contender == 1 && rec.evaluation >= 2) cancel = true;
  };
  const CompareResult r = compare(spec, o);
  EXPECT_TRUE(r.cancelled);
  ASSERT_EQ(r.contenders.size(), 2u);
  EXPECT_TRUE(r.contenders[0].validated);
  EXPECT_FALSE(r.contenders[1].validated);
  EXPECT_TRUE(r.paired.empty());
  EXPECT_TRUE(r.verdicts().empty());
}

}  // namespace
}  // namespace ftclab
