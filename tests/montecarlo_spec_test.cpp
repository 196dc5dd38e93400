// Campaign spec: defaults, normalisation, scenario_file, and every class of
// spec error with the JSON Pointer it names.
#include "core/montecarlo/campaign_spec.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/controllers/registry.hpp"
#include "core/scenario/scenario_json.hpp"
#include "tests/montecarlo_fixtures.hpp"

namespace ftclab {
namespace {

using nlohmann::json;
using testing::short_campaign;
using testing::spec_error;

json with_dispersion(const json& dispersion, json scenario = testing::short_scenario()) {
  return {{"scenario", std::move(scenario)}, {"dispersions", json::array({dispersion})}};
}

void expect_error(const json& doc, const std::string& path, const std::string& message_part) {
  const SpecError e = spec_error(doc);
  EXPECT_EQ(e.path(), path) << e.what();
  EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos) << e.what();
}

TEST(CampaignSpec, EmptyDocumentTakesTheDefaults) {
  const CampaignSpec s = campaign_from_json(json::object());
  EXPECT_EQ(s.scenario, scenario_to_json(Scenario{}));
  ASSERT_EQ(s.controllers.size(), 1u);
  EXPECT_EQ(s.controllers[0].name, "aftc");
  EXPECT_EQ(s.samples, 1000);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.sampler, SamplerKind::random);
  EXPECT_TRUE(s.dispersions.empty());
  EXPECT_EQ(s.threads, 0);
  EXPECT_EQ(s.stop.ci_halfwidth, 0.0);
  EXPECT_EQ(s.stop.check_every, 64);
  EXPECT_EQ(s.noise_seed, NoiseSeed::per_sample);
  EXPECT_TRUE(s.draws_noise_seed());
  EXPECT_TRUE(s.robustness_map.x.empty());
}

TEST(CampaignSpec, DefaultControllerIsTheScenarios) {
  const CampaignSpec s = campaign_from_json({{"scenario", {{"controller", {{"type", "ntsmc"}}}}}});
  ASSERT_EQ(s.controllers.size(), 1u);
  EXPECT_EQ(s.controllers[0].name, "ntsmc");
}

TEST(CampaignSpec, ReadsEveryField) {
  json doc = short_campaign(100);
  doc["sampler"] = "sobol";
  doc["threads"] = 2;
  doc["stop"] = {{"ci_halfwidth", 0.02}, {"check_every", 32}};
  doc["noise_seed"] = "scenario";
  doc["robustness_map"] = {{"x", "/disturbance/amplitude/0"}, {"y", "/faults/0/effectiveness"}, {"bins", 6}};
  doc["seed"] = 18446744073709551615ULL;
  const CampaignSpec s = campaign_from_json(doc);
  EXPECT_EQ(s.samples, 100);
  EXPECT_EQ(s.seed, 18446744073709551615ULL);
  EXPECT_EQ(s.sampler, SamplerKind::sobol);
  EXPECT_EQ(s.threads, 2);
  EXPECT_EQ(s.stop.ci_halfwidth, 0.02);
  EXPECT_EQ(s.stop.check_every, 32);
  EXPECT_EQ(s.noise_seed, NoiseSeed::scenario);
  EXPECT_FALSE(s.draws_noise_seed());
  EXPECT_EQ(s.robustness_map.x, "/disturbance/amplitude/0");
  EXPECT_EQ(s.robustness_map.y, "/faults/0/effectiveness");
  EXPECT_EQ(s.robustness_map.bins, 6);
  ASSERT_EQ(s.dispersions.size(), 4u);
  const Dispersion& n = s.dispersions[3];
  EXPECT_EQ(n.path, "/plant/base_mass_scale");
  EXPECT_EQ(n.distribution, Distribution::normal);
  EXPECT_EQ(n.mean, 1.0);
  EXPECT_EQ(n.std, 0.05);
  EXPECT_EQ(n.low, 0.8);
  EXPECT_EQ(n.high, 1.2);
  ASSERT_EQ(s.controllers.size(), 2u);
  EXPECT_EQ(s.controllers[1].name, "ctc");
}

TEST(CampaignSpec, NormalisedDocumentIsExplicitAndStable) {
  json doc = short_campaign();
  doc["dispersions"].push_back({{"path", "/initial/base_angle"}, {"distribution", "normal"}, {"mean", 0}, {"std", 0.01}});
  doc["dispersions"].push_back({{"path", "/faults/0/kind"}, {"distribution", "choice"}, {"values", {"step", "intermittent"}}});
  doc["dispersions"].push_back({{"path", "/reference/offset/0"}, {"distribution", "constant"}, {"value", 0.1}});
  const json norm = campaign_to_json(campaign_from_json(doc));
  for (const char* key : {"scenario", "controllers", "samples", "seed", "sampler", "dispersions", "threads", "stop",
                          "noise_seed", "robustness_map"})
    EXPECT_TRUE(norm.contains(key)) << key;
  EXPECT_EQ(norm["dispersions"][4]["low"], nullptr);  // an untruncated normal
  EXPECT_EQ(norm["dispersions"][4]["high"], nullptr);
  EXPECT_EQ(norm["dispersions"][5]["values"], json({"step", "intermittent"}));
  EXPECT_EQ(norm["dispersions"][6]["value"], 0.1);
  EXPECT_EQ(norm["stop"]["ci_halfwidth"], nullptr);
  EXPECT_EQ(norm["robustness_map"]["x"], "/faults/0/effectiveness");  // default: the first two that vary
  EXPECT_EQ(norm["robustness_map"]["y"], "/faults/1/start");
  EXPECT_EQ(campaign_to_json(campaign_from_json(norm)), norm);
}

// A campaign without a map (fewer than two varying dispersions) is written
// with null axes, and must read back: the service re-reads every stored spec
// (its montecarlo jobs with one dispersion failed; found by tests/fuzz).
TEST(CampaignSpec, NormalisedDocumentWithoutAMapReadsBack) {
  for (int varying = 0; varying < 2; ++varying) {
    json doc = short_campaign();
    doc["dispersions"] = json::array();
    if (varying == 1)
      doc["dispersions"].push_back({{"path", "/faults/0/effectiveness"}, {"distribution", "uniform"}, {"low", 0.2}, {"high", 0.9}});
    const json norm = campaign_to_json(campaign_from_json(doc));
    EXPECT_EQ(norm["robustness_map"]["x"], nullptr);
    EXPECT_EQ(norm["robustness_map"]["y"], nullptr);
    EXPECT_EQ(campaign_to_json(campaign_from_json(norm)), norm);
  }
}

TEST(CampaignSpec, DefaultMapAxesSkipConstants) {
  json doc = with_dispersion({{"path", "/faults/0/start"}, {"distribution", "constant"}, {"value", 1.0}});
  doc["dispersions"].push_back({{"path", "/faults/0/effectiveness"}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}});
  EXPECT_TRUE(campaign_from_json(doc).robustness_map.x.empty());  // only one varies: no map
  doc["dispersions"].push_back({{"path", "/faults/1/effectiveness"}, {"distribution", "loguniform"}, {"low", 0.1}, {"high", 1}});
  const CampaignSpec s = campaign_from_json(doc);
  EXPECT_EQ(s.robustness_map.x, "/faults/0/effectiveness");
  EXPECT_EQ(s.robustness_map.y, "/faults/1/effectiveness");
}

TEST(CampaignSpec, ScenarioErrorsAreUnderScenario) {
  expect_error({{"scenario", {{"faults", {{{"effectiveness", 1.3}}}}}}}, "/scenario/faults/0/effectiveness",
               "must be in [0, 1], got 1.3");
  expect_error({{"scenario", {{"simulation", {{"dtt", 1}}}}}}, "/scenario/simulation/dtt", "unknown key");
}

TEST(CampaignSpec, ShapeErrorsNameTheirPath) {
  expect_error(json::array(), "", "expected an object");
  expect_error({{"sample", 10}}, "/sample", "unknown key");
  // RFC 6901: "~" and "/" in an unknown key are escaped (found by fuzz_campaign).
  expect_error({{"si~mulation", 1}}, "/si~0mulation", "unknown key");
  expect_error({{"stop", {{"a/b", 1}}}}, "/stop/a~1b", "unknown key");
  expect_error({{"samples", 0}}, "/samples", "must be in [1, 10000000], got 0");
  expect_error({{"samples", 2.5}}, "/samples", "expected an integer, got 2.5");
  expect_error({{"samples", "many"}}, "/samples", "expected an integer, got string");
  expect_error({{"seed", -1}}, "/seed", "non-negative");
  expect_error({{"sampler", "halton"}}, "/sampler", R"(must be one of "random", "lhs", "sobol", got "halton")");
  expect_error({{"threads", -1}}, "/threads", "must be in [0, 1024]");
  expect_error({{"controllers", json::array()}}, "/controllers", "at least one");
  expect_error({{"controllers", {"aftc", "pid"}}}, "/controllers/1", R"(got "pid")");
  expect_error({{"controllers", {"ctc", "ctc"}}}, "/controllers/1", "listed twice");
  expect_error({{"controllers", "aftc"}}, "/controllers", "expected an array");
  expect_error({{"stop", {{"ci_halfwidth", 0}}}}, "/stop/ci_halfwidth", "must be in (0, 0.5], got 0");
  expect_error({{"stop", {{"check_every", 0}}}}, "/stop/check_every", "must be in [1,");
  expect_error({{"stop", {{"halfwidth", 0.1}}}}, "/stop/halfwidth", "unknown key");
  expect_error({{"noise_seed", "fixed"}}, "/noise_seed", R"(must be one of "per_sample", "scenario")");
  expect_error({{"dispersions", {{"path", "/faults"}}}}, "/dispersions", "expected an array");
  expect_error({{"dispersions", {1}}}, "/dispersions/0", "expected an object, got number");
}

TEST(CampaignSpec, DispersionShapeErrors) {
  expect_error(with_dispersion({{"distribution", "uniform"}, {"low", 0}, {"high", 1}}), "/dispersions/0/path", "required");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"low", 0}, {"high", 1}}), "/dispersions/0/distribution",
               "required");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "beta"}}), "/dispersions/0/distribution",
               R"(got "beta")");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "uniform"}, {"low", 1}}),
               "/dispersions/0/high", "required");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "uniform"}, {"low", 2}, {"high", 1}}),
               "/dispersions/0/high", "must be > low = 2, got 1");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "uniform"}, {"low", 1}, {"high", 1}}),
               "/dispersions/0/high", "constant");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "uniform"}, {"low", 0}, {"high", 1},
                                {"mean", 0.5}}),
               "/dispersions/0/mean", "unknown key");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "loguniform"}, {"low", 0}, {"high", 1}}),
               "/dispersions/0/low", "must be > 0 for a loguniform");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "normal"}, {"std", 1}}),
               "/dispersions/0/mean", "required");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "normal"}, {"mean", 1}, {"std", 0}}),
               "/dispersions/0/std", "must be > 0, got 0");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "normal"}, {"mean", 1}, {"std", 1},
                                {"low", 2}, {"high", 2}}),
               "/dispersions/0/high", "must be > low");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "normal"}, {"mean", 0}, {"std", 0.01},
                                {"low", 100}, {"high", 101}}),
               "/dispersions/0", "almost none of the normal's probability");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "choice"}, {"values", json::array()}}),
               "/dispersions/0/values", "at least one");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "choice"}, {"values", {1, {1, 2}}}}),
               "/dispersions/0/values/1", "expected a number, string or boolean, got array");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "constant"}}), "/dispersions/0/value",
               "required");
}

TEST(CampaignSpec, PathMustExistInTheNormalisedScenario) {
  expect_error(with_dispersion({{"path", "/faults/2/start"}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}}),
               "/dispersions/0/path", "no such field in the scenario");
  expect_error(with_dispersion({{"path", "faults/0/start"}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}}),
               "/dispersions/0/path", "invalid JSON Pointer");
  expect_error(with_dispersion({{"path", ""}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}}),
               "/dispersions/0/path", "must point to a field");
  expect_error(with_dispersion({{"path", "/controller/type"}, {"distribution", "choice"}, {"values", {"ctc"}}}),
               "/dispersions/0/path", "chosen by /controllers");
  // Gains exist only for the scenario's own controller type.
  expect_error(with_dispersion({{"path", "/controller/gains/kp"}, {"distribution", "uniform"}, {"low", 0.1}, {"high", 1}}),
               "/dispersions/0/path", "no such field");
  json ctc = testing::short_scenario();
  ctc["controller"] = {{"type", "ctc"}};
  EXPECT_NO_THROW(campaign_from_json(
      with_dispersion({{"path", "/controller/gains/kp"}, {"distribution", "uniform"}, {"low", 0.1}, {"high", 1}}, ctc)));
  json twice = with_dispersion({{"path", "/faults/0/start"}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}});
  twice["dispersions"].push_back(twice["dispersions"][0]);
  expect_error(twice, "/dispersions/1/path", "dispersed twice");
}

TEST(CampaignSpec, SupportMustStayInTheFieldsValidRange) {
  expect_error(with_dispersion({{"path", "/faults/0/effectiveness"}, {"distribution", "uniform"}, {"low", 0.2}, {"high", 1.3}}),
               "/dispersions/0/high",
               "the support reaches 1.3, where /faults/0/effectiveness: must be in [0, 1], got 1.3");
  expect_error(with_dispersion({{"path", "/plant/base_mass_scale"}, {"distribution", "uniform"}, {"low", -0.1}, {"high", 1}}),
               "/dispersions/0/low", "/plant/base_mass_scale: must be > 0, got -0.1");
  expect_error(with_dispersion({{"path", "/simulation/dt"}, {"distribution", "loguniform"}, {"low", 1e-7}, {"high", 1e-3}}),
               "/dispersions/0/low", "/simulation/dt: must be >= 1e-06");
  // Normal: an open end on a bounded field is rejected, a truncated one is fine.
  expect_error(with_dispersion({{"path", "/plant/base_mass_scale"}, {"distribution", "normal"}, {"mean", 1}, {"std", 0.05}}),
               "/dispersions/0",
               R"(a normal without "low" is unbounded below, but /plant/base_mass_scale must be > 0; add "low")");
  expect_error(with_dispersion({{"path", "/faults/0/effectiveness"}, {"distribution", "normal"}, {"mean", 0.5},
                                {"std", 0.1}, {"low", 0}}),
               "/dispersions/0", R"(a normal without "high" is unbounded above, but /faults/0/effectiveness must be in [0, 1])");
  EXPECT_NO_THROW(campaign_from_json(with_dispersion(
      {{"path", "/plant/base_mass_scale"}, {"distribution", "normal"}, {"mean", 1}, {"std", 0.05}, {"low", 0.5}})));
  EXPECT_NO_THROW(campaign_from_json(
      with_dispersion({{"path", "/initial/base_angle"}, {"distribution", "normal"}, {"mean", 0}, {"std", 0.1}})));
  // Integer fields take choices, not continuous draws.
  expect_error(with_dispersion({{"path", "/faults/0/actuator"}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}}),
               "/dispersions/0",
               "the interior value 0.6180339887498949 would make /faults/0/actuator: expected an integer, got 0.6180339887498949");
  // A continuous duration or control period breaks "a multiple of dt" in almost every draw (issue 32, 12):
  // refused at validation, even where the range's midpoint (15 s) is a multiple.
  expect_error(with_dispersion({{"path", "/simulation/duration"}, {"distribution", "uniform"}, {"low", 10}, {"high", 20}}),
               "/dispersions/0", "use \"choice\"");
  expect_error(with_dispersion({{"path", "/simulation/control_period"}, {"distribution", "uniform"}, {"low", 0.002}, {"high", 0.004}}),
               "/dispersions/0", "use \"choice\"");
  EXPECT_NO_THROW(campaign_from_json(
      with_dispersion({{"path", "/faults/0/actuator"}, {"distribution", "choice"}, {"values", {0, 1}}})));
  expect_error(with_dispersion({{"path", "/faults/0/actuator"}, {"distribution", "choice"}, {"values", {0, 2}}}),
               "/dispersions/0/values/1", "/faults/0/actuator: must be in [0, 1], got 2");
  expect_error(with_dispersion({{"path", "/faults/0/kind"}, {"distribution", "choice"}, {"values", {"step", "sine"}}}),
               "/dispersions/0/values/1", R"(got "sine")");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "constant"}, {"value", "soon"}}),
               "/dispersions/0/value", "/faults/0/start: expected a number, got string");
  expect_error(with_dispersion({{"path", "/faults"}, {"distribution", "constant"}, {"value", 1}}), "/dispersions/0/value",
               "/faults: expected an array");
}

// Keys with "~" or "/" are named by RFC 6901 pointers at every level.
TEST(CampaignSpec, UnknownKeysAreEscapedInThePath) {
  json d = {{"path", "/faults/0/start"}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}};
  d["a/b"] = 1;
  expect_error(with_dispersion(d), "/dispersions/0/a~1b", "unknown key");
  d.erase("a/b");
  d["x~y"] = 1;
  expect_error(with_dispersion(d), "/dispersions/0/x~0y", "unknown key");
  expect_error({{"robustness_map", {{"a/b~", 1}}}}, "/robustness_map/a~1b~0", "unknown key");
  expect_error({{"scenario", {{"faults", {{{"a/b", 1}}}}}}}, "/scenario/faults/0/a~1b", "unknown key");
}

// null is a type error but where docs/montecarlo.md gives it a meaning: stop
// (and its ci_halfwidth), robustness_map (and its axes), a normal's low/high.
TEST(CampaignSpec, NullIsATypeErrorExceptWhereDocumented) {
  expect_error({{"samples", nullptr}}, "/samples", "expected an integer, got null");
  expect_error({{"sampler", nullptr}}, "/sampler", "expected a string, got null");
  expect_error({{"controllers", nullptr}}, "/controllers", "expected an array, got null");
  expect_error({{"scenario", nullptr}}, "/scenario", "expected an object, got null");
  expect_error({{"stop", {{"check_every", nullptr}}}}, "/stop/check_every", "expected an integer, got null");
  expect_error({{"robustness_map", {{"bins", nullptr}}}}, "/robustness_map/bins", "expected an integer, got null");
  expect_error(with_dispersion({{"path", "/faults/0/start"}, {"distribution", "uniform"}, {"low", nullptr}, {"high", 1}}),
               "/dispersions/0/low", "expected a number, got null");
  expect_error(with_dispersion({{"path", nullptr}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}}),
               "/dispersions/0/path", "expected a string, got null");
  const CampaignSpec s = campaign_from_json({{"stop", nullptr}, {"robustness_map", nullptr}});
  EXPECT_EQ(s.stop.ci_halfwidth, 0.0);
  EXPECT_NO_THROW(campaign_from_json({{"stop", {{"ci_halfwidth", nullptr}}}, {"robustness_map", {{"x", nullptr}, {"y", nullptr}}}}));
  const CampaignSpec n = campaign_from_json(with_dispersion(
      {{"path", "/initial/base_angle"}, {"distribution", "normal"}, {"mean", 0}, {"std", 0.1}, {"low", nullptr}, {"high", nullptr}}));
  EXPECT_TRUE(std::isinf(n.dispersions.at(0).low) && std::isinf(n.dispersions.at(0).high));
}

// The bound of an unbounded normal's message is the scenario error's
// requirement, not text cut from its message.
TEST(CampaignSpec, AnUnboundedNormalQuotesTheFieldsBound) {
  const auto message = [](const std::string& path) {
    return spec_error(with_dispersion({{"path", path}, {"distribution", "normal"}, {"mean", 1}, {"std", 0.05}})).message();
  };
  EXPECT_EQ(message("/plant/base_mass_scale"),
            R"(a normal without "low" is unbounded below, but /plant/base_mass_scale must be > 0; add "low")");
  EXPECT_EQ(message("/faults/0/duty"),
            R"(a normal without "low" is unbounded below, but /faults/0/duty must be in (0, 1]; add "low")");
  EXPECT_EQ(message("/simulation/duration"),
            R"(a normal without "low" is unbounded below, but /simulation/duration must be > 0; add "low")");
  EXPECT_EQ(message("/controller/gains/k1"),
            R"(a normal without "low" is unbounded below, but /controller/gains/k1 must be > 0; add "low")");
}

TEST(CampaignSpec, RobustnessMapAxesMustBeVaryingDispersions) {
  json doc = short_campaign();
  doc["robustness_map"] = {{"x", "/faults/0/start"}};
  expect_error(doc, "/robustness_map/x", "not the path of a dispersion that varies");
  doc["robustness_map"] = {{"x", "/faults/1/start"}, {"y", "/faults/1/start"}};
  expect_error(doc, "/robustness_map/y", "must differ from x");
  doc["robustness_map"] = {{"bins", 0}};
  expect_error(doc, "/robustness_map/bins", "must be in [1, 100]");
  json one = with_dispersion({{"path", "/faults/0/start"}, {"distribution", "uniform"}, {"low", 0}, {"high", 1}});
  one["robustness_map"] = {{"x", "/faults/0/start"}};
  expect_error(one, "/robustness_map", "needs both x and y");
}

TEST(CampaignSpec, LatinHypercubeMemoryIsBounded) {
  json doc = {{"sampler", "lhs"}, {"samples", 10000000}, {"scenario", testing::short_scenario()}};
  doc["dispersions"] = json::array();
  const char* paths[] = {"/faults/0/start", "/faults/1/start", "/faults/0/bias", "/faults/1/bias", "/initial/base_angle",
                         "/reference/offset/0", "/reference/offset/1", "/reference/phase/0", "/reference/phase/1",
                         "/disturbance/phase/0", "/disturbance/phase/1", "/initial/joint_rates/0", "/initial/joint_rates/1",
                         "/initial/joint_angles/0", "/initial/joint_angles/1", "/disturbance/amplitude/0",
                         "/disturbance/amplitude/1", "/reference/amplitude/0", "/reference/amplitude/1",
                         "/robot/base/joint_offset", "/faults/0/effectiveness", "/faults/1/effectiveness",
                         "/plant/base_mass_scale", "/plant/base_inertia_scale", "/plant/link_mass_scale/0",
                         "/plant/link_mass_scale/1"};
  for (const char* p : paths) doc["dispersions"].push_back({{"path", p}, {"distribution", "constant"}, {"value", 0.5}});
  expect_error(doc, "/samples", "samples x dispersions must be <= 250000000, got 10000000 x 26");
  doc["samples"] = 1000000;
  EXPECT_NO_THROW(campaign_from_json(doc));
}

TEST(CampaignSpec, ScenarioFileOnlyThroughTheFileLoader) {
  expect_error({{"scenario_file", "s.json"}}, "/scenario_file", "only a campaign file read by the CLI");

  const auto dir = std::filesystem::temp_directory_path() / ("ftclab-spec-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "scenario.json") << R"({"faults": [{"actuator": 1, "effectiveness": 0.5}]})";
  std::ofstream(dir / "campaign.json") << R"({"scenario_file": "sub/scenario.json", "samples": 3})";
  const CampaignSpec s = campaign_from_json(load_campaign_document((dir / "campaign.json").string()));
  EXPECT_EQ(s.samples, 3);
  EXPECT_EQ(s.scenario["faults"][0]["actuator"], 1);
  EXPECT_EQ(s.scenario["faults"][0]["effectiveness"], 0.5);

  std::ofstream(dir / "missing.json") << R"({"scenario_file": "nope.json"})";
  try {
    load_campaign_document((dir / "missing.json").string());
    ADD_FAILURE() << "no error for a missing scenario file";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/scenario_file");
    EXPECT_NE(std::string(e.what()).find("nope.json"), std::string::npos);
  }
  std::ofstream(dir / "both.json") << R"({"scenario_file": "sub/scenario.json", "scenario": {}})";
  EXPECT_THROW(load_campaign_document((dir / "both.json").string()), SpecError);
  std::ofstream(dir / "bad.json") << R"({"samples": )";
  try {
    load_campaign_document((dir / "bad.json").string());
    ADD_FAILURE() << "no error for invalid JSON";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "");
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos);
  }
  EXPECT_THROW(load_campaign_document((dir / "absent.json").string()), SpecError);
  std::filesystem::remove_all(dir);
}

TEST(CampaignSpec, ControllerGainsComeFromTheMatchingBlockOnly) {
  Scenario s;
  s.controller = default_controller_params("ctc", s.n());
  s.controller.set_gain("kp", 0.9);
  const Scenario as_ctc = campaign_scenario_for(s, Contender::plain("ctc"));
  EXPECT_EQ(as_ctc.controller.gain("kp")[0], 0.9);
  const Scenario parsed = scenario_from_json({{"controller", {{"type", "ctc"}, {"gains", {{"kp", 0.9}}}}}});
  const Scenario as_aftc = campaign_scenario_for(parsed, Contender::plain("aftc"));
  EXPECT_EQ(as_aftc.controller.type, "aftc");
  EXPECT_EQ(as_aftc.controller.gains, default_controller_params("aftc", 2).gains);  // another type: its defaults
}

}  // namespace
}  // namespace ftclab
