// Named contenders in one campaign (docs/montecarlo.md, "Controllers and
// gains"): contender objects run exactly their own gains, also two of one
// type, with their names as the keys of rows, summaries and pairs; a plain
// name keeps the scenario's gains; bad contenders are refused at their paths.
#include <cstring>

#include <gtest/gtest.h>

#include "core/controllers/registry.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/scenario/scenario_json.hpp"
#include "tests/montecarlo_fixtures.hpp"

namespace ftclab {
namespace {

using nlohmann::json;
using testing::short_campaign;
using testing::spec_error;

bool same_bits(const Metrics& a, const Metrics& b) {
  for (std::size_t m = 0; m < metric_names().size(); ++m) {
    const double x = metric_value(a, m), y = metric_value(b, m);
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

const json kFastGains = {{"epsilon", 3.0}, {"k1", 0.3}};
const json kSlowGains = {{"epsilon", 0.2}};  // the others at AFTC's defaults

// The scenario's own block is a tuned AFTC (epsilon 5): only the plain name
// "aftc" runs it; the two AFTC contenders run theirs.
json two_aftc_campaign(int samples) {
  json doc = short_campaign(samples);
  doc["scenario"]["controller"] = {{"type", "aftc"}, {"gains", {{"epsilon", 5.0}}}};
  doc["controllers"] = {{{"name", "aftc_fast"}, {"type", "aftc"}, {"gains", kFastGains}},
                        {{"name", "aftc_slow"}, {"type", "aftc"}, {"gains", kSlowGains}},
                        "aftc",
                        {{"name", "ctc_default"}, {"type", "ctc"}}};
  return doc;
}

// Sample s of the campaign as a lone scenario built from its drawn values
// (not by the runner): the controller block as given.
Scenario lone_scenario(const CampaignSpec& spec, const SampleOutcome& s, const json& controller) {
  json scenario = spec.scenario;
  const json values = sample_values_json(spec, s);
  for (const auto& [path, value] : values.items()) set_by_pointer(scenario, path, value);
  scenario["controller"] = controller;
  return scenario_from_json(scenario);
}

TEST(Contenders, TwoOfOneTypeRunExactlyTheirOwnGains) {
  const json doc = two_aftc_campaign(4);
  const CampaignSpec spec = campaign_from_json(doc);
  ASSERT_EQ(spec.controllers.size(), 4u);
  // Partial gains: the rest at the type's defaults, not the scenario's epsilon.
  const ControllerDescription& aftc = controller_description("aftc");
  EXPECT_EQ(spec.controllers[1].gains->gain("epsilon")[0], 0.2);
  EXPECT_EQ(spec.controllers[1].gains->gain("k1")[0], aftc.find_gain("k1")->default_value);
  EXPECT_TRUE(spec.controllers[2].is_plain_name());

  const CampaignResult r = run_campaign(spec, RunOptions{});
  ASSERT_EQ(r.errors(), 0);
  for (const SampleOutcome& s : r.samples) {
    SCOPED_TRACE("sample " + std::to_string(s.index));
    const Metrics fast = simulate(lone_scenario(spec, s, {{"type", "aftc"}, {"gains", kFastGains}})).metrics;
    const Metrics slow = simulate(lone_scenario(spec, s, {{"type", "aftc"}, {"gains", kSlowGains}})).metrics;
    const Metrics scenario_block = simulate(lone_scenario(spec, s, doc["scenario"]["controller"])).metrics;
    const Metrics ctc = simulate(lone_scenario(spec, s, {{"type", "ctc"}})).metrics;
    EXPECT_TRUE(same_bits(s.runs[0].metrics, fast));
    EXPECT_TRUE(same_bits(s.runs[1].metrics, slow));
    EXPECT_TRUE(same_bits(s.runs[2].metrics, scenario_block));  // a plain name: the scenario's gains, as before
    EXPECT_TRUE(same_bits(s.runs[3].metrics, ctc));
    EXPECT_NE(s.runs[0].metrics.max_error_after_settle, s.runs[1].metrics.max_error_after_settle);
    EXPECT_NE(s.runs[1].metrics.max_error_after_settle, s.runs[2].metrics.max_error_after_settle);
  }

  // The names are the keys: rows, summary, pairs between any two contenders.
  const std::string csv = samples_csv(r);
  EXPECT_NE(csv.find("\n0,aftc_fast,"), std::string::npos);
  EXPECT_NE(csv.find("\n3,aftc_slow,"), std::string::npos);
  const json summary = summary_json(r);
  for (const char* name : {"aftc_fast", "aftc_slow", "aftc", "ctc_default"}) EXPECT_TRUE(summary["controllers"].contains(name)) << name;
  EXPECT_TRUE(summary["controllers"]["aftc_fast"]["metrics"].contains("b_hat_final"));  // AFTC's estimates by type
  ASSERT_EQ(summary["paired"].size(), 6u);
  const json& pair = summary["paired"][0];
  EXPECT_EQ(pair["a"], "aftc_fast");
  EXPECT_EQ(pair["b"], "aftc_slow");
  EXPECT_EQ(pair["common_samples"], 4);
  const json& e = pair["max_error_after_settle"];
  EXPECT_DOUBLE_EQ(e["a_better"].get<double>() + e["b_better"].get<double>() + e["ties"].get<double>(), 1.0);
  double difference = 0;
  for (const SampleOutcome& s : r.samples)
    difference += s.runs[0].metrics.max_error_after_settle - s.runs[1].metrics.max_error_after_settle;
  EXPECT_NEAR(e["mean_difference"].get<double>(), difference / 4, 1e-15);
  EXPECT_NE(summary_table(summary).find("aftc_slow"), std::string::npos);
}

TEST(Contenders, TheNormalisedSpecWritesObjectsWithEveryGainAndReadsBackTheSame) {
  const CampaignSpec spec = campaign_from_json(two_aftc_campaign(2));
  const json normalised = campaign_to_json(spec);
  const json& c = normalised["controllers"];
  EXPECT_EQ(c[2], "aftc");
  EXPECT_EQ(c[1]["name"], "aftc_slow");
  EXPECT_EQ(c[1]["gains"].size(), controller_description("aftc").gains.size());
  EXPECT_EQ(c[3]["gains"]["kp"], controller_description("ctc").find_gain("kp")->default_value);
  EXPECT_EQ(campaign_to_json(campaign_from_json(normalised)), normalised);
}

TEST(Contenders, OneAndTwoThreadsGiveTheSameRows) {
  const CampaignSpec spec = campaign_from_json(two_aftc_campaign(12));
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const CampaignResult a = run_campaign(spec, one), b = run_campaign(spec, two);
  EXPECT_EQ(samples_csv(a), samples_csv(b));
  json sa = summary_json(a), sb = summary_json(b);
  for (json* s : {&sa, &sb})
    for (const char* how : {"wall_time_s", "sims_per_second", "threads"}) s->erase(how);
  EXPECT_EQ(sa, sb);
}

TEST(Contenders, ReplayOfOneContenderIsItsRow) {
  const CampaignSpec spec = campaign_from_json(two_aftc_campaign(3));
  const CampaignResult r = run_campaign(spec, RunOptions{});
  CampaignSpec only = spec;
  only.controllers = {spec.controllers[*spec.find_contender("aftc_slow")]};  // `mc --replay 2 --controller aftc_slow`
  const Sampler sampler(spec.sampler, spec.seed, spec.samples, static_cast<int>(spec.dispersions.size()));
  const SampleOutcome replay = run_sample(only, sampler, 2);
  EXPECT_TRUE(same_bits(replay.runs[0].metrics, r.samples[2].runs[1].metrics));
  EXPECT_EQ(sample_json(only, replay)["runs"][0]["controller"], "aftc_slow");
  EXPECT_FALSE(spec.find_contender("aftc_medium"));
}

// The error of a campaign whose /controllers is `controllers`.
SpecError error_of(const json& controllers) {
  json doc = short_campaign(2);
  doc["controllers"] = controllers;
  return spec_error(doc);
}

void expect_error(const json& controllers, const std::string& path, const std::string& part) {
  const SpecError e = error_of(controllers);
  EXPECT_EQ(e.path(), path) << controllers.dump() << ": " << e.what();
  EXPECT_NE(e.message().find(part), std::string::npos) << controllers.dump() << ": " << e.what();
}

TEST(Contenders, BadContendersAreRefusedAtTheirPaths) {
  const json ok = {{"name", "a1"}, {"type", "aftc"}};
  expect_error({ok, {{"name", "a1"}, {"type", "ctc"}}}, "/controllers/1/name", "listed twice");
  expect_error({"ctc", {{"name", "ctc"}, {"type", "ctc"}, {"gains", {{"kp", 2}}}}}, "/controllers/1/name", "listed twice");
  expect_error({{{"name", "ctc"}, {"type", "ctc"}}, "ctc"}, "/controllers/1", "listed twice");
  expect_error({ok, {{"name", "x"}, {"type", "lqr"}}}, "/controllers/1/type", R"(got "lqr")");
  expect_error({{{"name", "x"}, {"type", "ctc"}, {"gains", {{"epsilon", 1}}}}}, "/controllers/0/gains/epsilon", "unknown key");
  // The scenario's gain rules: a range, a per-joint size, a type.
  expect_error({{{"name", "x"}, {"type", "ctc"}, {"gains", {{"kp", -1}}}}}, "/controllers/0/gains/kp", "must be >= 0, got -1");
  expect_error({{{"name", "x"}, {"type", "aftc"}, {"gains", {{"b_max", 1.0}}}}}, "/controllers/0/gains/b_max", "got 1");
  expect_error({{{"name", "x"}, {"type", "aftc"}, {"gains", {{"chi0", {0.1}}}}}}, "/controllers/0/gains/chi0", "one per link");
  expect_error({{{"name", "x"}, {"type", "ctc"}, {"gains", {{"kp", "high"}}}}}, "/controllers/0/gains/kp", "expected a number");
  expect_error({{{"name", "x"}, {"type", "ctc"}, {"gains", {1, 2}}}}, "/controllers/0/gains", "expected an object");
  expect_error({{{"type", "ctc"}}}, "/controllers/0/name", "required");
  expect_error({{{"name", "x"}}}, "/controllers/0/type", "required");
  expect_error({{{"name", "x"}, {"type", "ctc"}, {"label", "y"}}}, "/controllers/0/label", "unknown key");
  expect_error({{{"name", "two words"}, {"type", "ctc"}}}, "/controllers/0/name", "letters, digits");
  expect_error({{{"name", ""}, {"type", "ctc"}}}, "/controllers/0/name", "letters, digits");
  expect_error({{{"name", std::string(65, 'a')}, {"type", "ctc"}}}, "/controllers/0/name", "letters, digits");
  expect_error({{{"name", "pd"}, {"type", "ctc"}}}, "/controllers/0/name", "registered controller");
  expect_error({ok, 3}, "/controllers/1", "expected a controller name or a");
  {  // each contender runs on every sample: their count is bounded
    json many = json::array();
    for (int k = 0; k <= kMaxContenders; ++k) many.push_back({{"name", "c" + std::to_string(k)}, {"type", "ctc"}});
    expect_error(many, "/controllers", "at most 100 contenders");
  }
  // The scenario's check of the gains is the same one: the same message.
  json scenario = testing::short_scenario();
  scenario["controller"] = {{"type", "ctc"}, {"gains", {{"kp", -1}}}};
  try {
    scenario_from_json(scenario);
    ADD_FAILURE() << "kp = -1 accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.message(), error_of({{{"name", "x"}, {"type", "ctc"}, {"gains", {{"kp", -1}}}}}).message());
  }
}

TEST(Contenders, AGainDispersionNeedsThePlainNameContenderItReaches) {
  json doc = short_campaign(2);
  doc["dispersions"] = {{{"path", "/controller/gains/epsilon"}, {"distribution", "uniform"}, {"low", 0.5}, {"high", 2.0}}};
  doc["controllers"] = {{{"name", "a1"}, {"type", "aftc"}}, "ctc"};
  const SpecError e = spec_error(doc);
  EXPECT_EQ(e.path(), "/dispersions/0/path");
  EXPECT_NE(e.message().find("plain-name contender \"aftc\""), std::string::npos) << e.what();
  doc["controllers"].push_back("aftc");
  EXPECT_NO_THROW(campaign_from_json(doc));
}

}  // namespace
}  // namespace ftclab
