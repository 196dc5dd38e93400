// Samples built through the typed setters equal the JSON route's (the
// campaign document with the draws set at their pointers, parsed again):
// the same scenario, or the same error at the same path, for random draws of
// every field a dispersion can address, on a planar and a URDF scenario; and
// a campaign reads its URDF once, whatever its number of samples.
#include "core/montecarlo/sample_builder.hpp"

#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "core/model/spatial_robot.hpp"
#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/json_reader.hpp"
#include "tests/montecarlo_fixtures.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What sample_scenario did before the setters: the document with the draws set, parsed.
Scenario json_route(const CampaignSpec& spec, const double* codes, std::uint64_t noise_seed) {
  json doc = spec.scenario;
  for (std::size_t d = 0; d < spec.dispersions.size(); ++d)
    set_by_pointer(doc, spec.dispersions[d].path, draw_json(spec.dispersions[d], codes[d]));
  if (spec.draws_noise_seed()) doc["simulation"]["seed"] = noise_seed;
  return scenario_from_json(doc);
}

// The outcome of building a sample: the normalised scenario and its robot
// model's joints and limits, or the error's text.
std::string outcome(const std::function<Scenario()>& build) {
  try {
    const Scenario s = build();
    json out = scenario_to_json(s);
    if (s.robot.is_spatial())
      out["model"] = {{"joints", s.robot.spatial->joint_names},
                      {"effort", s.robot.spatial->effort_limit},
                      {"velocity", s.robot.spatial->velocity_limit},
                      {"bodies", s.robot.spatial->bodies.size()}};
    return out.dump();
  } catch (const std::exception& e) {
    return std::string("error: ") + message_of(e);
  }
}

// Every leaf of the normalised document (a number, string or boolean) by its
// pointer: the fields a dispersion can set.
void leaves(const json& v, const std::string& at, std::vector<std::pair<std::string, json>>& out) {
  if (v.is_object()) {
    for (const auto& [key, child] : v.items()) leaves(child, spec::join(at, key), out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) leaves(v[i], spec::join(at, i), out);
  } else if (!v.is_null()) {
    out.emplace_back(at, v);
  }
}

// A dispersion of the leaf at `path` (value `v`) whose draws are mostly valid
// and sometimes not (out of range, not an integer, a bad name).
Dispersion dispersion_of(const std::string& path, const json& v, const std::vector<std::string>& joint_names) {
  Dispersion d;
  d.path = path;
  if (v.is_boolean()) {
    d.distribution = Distribution::choice;
    d.values = {true, false};
  } else if (v.is_string()) {
    d.distribution = Distribution::choice;
    if (path.find("/kind") != std::string::npos) d.values = {"step", "ramp", "intermittent", "sideways"};
    else if (path.find("/actuated_joints/") != std::string::npos)
      for (const std::string& name : joint_names) d.values.push_back(name);
    else d.values = {v, "not a document"};  // /robot/urdf
  } else if (v.is_number_integer() || v.is_number_unsigned()) {
    // An integer field: integer choices, or a continuous draw (mostly no integer).
    if (path.size() % 2 == 0) {
      d.distribution = Distribution::choice;
      d.values = {v, v.get<long long>() + 1, 0, -1};
    } else {
      d.distribution = Distribution::uniform;
      d.low = 0;
      d.high = 4;
    }
  } else {
    const double x = v.get<double>();
    d.distribution = Distribution::uniform;
    d.low = x - 0.5 * std::abs(x) - 0.05;
    d.high = x + 0.5 * std::abs(x) + 0.05;
  }
  return d;
}

double random_code(const Dispersion& d, std::mt19937_64& rng) {
  const double u = std::uniform_real_distribution<double>(1e-9, 1 - 1e-9)(rng);
  double code = draw_code(d, u);
  // A continuous draw exactly on an integer now and then (an integer field's valid case).
  if (d.distribution == Distribution::uniform && d.low == 0 && d.high == 4 && rng() % 2) code = std::floor(code);
  return code;
}

void expect_same_samples(const json& scenario, const std::vector<std::string>& joint_names, unsigned seed) {
  CampaignSpec base;
  base.scenario = scenario_to_json(scenario_from_json(scenario));
  std::vector<std::pair<std::string, json>> fields;
  leaves(base.scenario, "", fields);
  std::vector<Dispersion> all;
  for (const auto& [path, value] : fields)
    if (path != "/controller/type") all.push_back(dispersion_of(path, value, joint_names));  // the campaign refuses it
  ASSERT_GT(all.size(), 30u);
  std::mt19937_64 rng(seed);
  long long built = 0, refused = 0;
  // Each field alone, then random sets of several (their order shuffled), with and without a noise seed.
  for (int round = 0; round < static_cast<int>(all.size()) + 60; ++round) {
    CampaignSpec spec = base;
    if (round < static_cast<int>(all.size())) {
      spec.dispersions = {all[round]};
    } else {
      std::vector<Dispersion> pick = all;
      std::shuffle(pick.begin(), pick.end(), rng);
      pick.resize(2 + rng() % 6);
      spec.dispersions = pick;
    }
    spec.noise_seed = rng() % 2 ? NoiseSeed::per_sample : NoiseSeed::scenario;
    const SampleBuilder builder(spec);
    for (int draw = 0; draw < 8; ++draw) {
      std::vector<double> codes;
      for (const Dispersion& d : spec.dispersions) codes.push_back(random_code(d, rng));
      const std::uint64_t noise_seed = rng();
      const std::string typed = outcome([&] { return builder.build(codes.data(), noise_seed); });
      const std::string reference = outcome([&] { return json_route(spec, codes.data(), noise_seed); });
      ASSERT_EQ(typed, reference) << "dispersions " << spec.dispersions.size() << ", first " << spec.dispersions[0].path;
      (typed.rfind("error: ", 0) == 0 ? refused : built) += 1;
    }
  }
  // Both routes were exercised: valid samples and refused draws.
  EXPECT_GT(built, 100);
  EXPECT_GT(refused, 50);
}

json planar_scenario() {
  json s = testing::short_scenario();
  s["robot"] = {{"links", json::array({json::object(), {{"mass", 2.5}}, {{"length", 2.0}}})}};
  s["faults"].push_back({{"actuator", 2}, {"start", 1.2}, {"effectiveness", 0.5}, {"kind", "ramp"}, {"duration", 0.3}});
  s["actuators"] = {{"torque_limit", {30, 40, 50}}};
  s["controller"] = {{"type", "ntsmc"}};
  return s;
}

json urdf_scenario() {
  json s = testing::short_scenario();
  s["robot"] = {{"urdf", read_text(FTCLAB_EXAMPLES_DIR "/robots/arm7_spacecraft.urdf")},
                {"actuated_joints", {"arm_joint1", "arm_joint2", "arm_joint3", "arm_joint4", "arm_joint5", "arm_joint6"}},
                {"locked_positions", {{"arm_joint7", 0.2}}}};
  s["actuators"] = {{"torque_limit", "urdf"}};
  s["evaluation"]["within_velocity_limits"] = true;
  return s;
}

TEST(SampleBuilder, EqualsTheJsonRouteOnEveryFieldOfAPlanarScenario) {
  expect_same_samples(planar_scenario(), {}, 11);
}

TEST(SampleBuilder, EqualsTheJsonRouteOnEveryFieldOfAUrdfScenario) {
  expect_same_samples(urdf_scenario(), {"arm_joint1", "arm_joint2", "arm_joint6", "arm_joint7", "no_such_joint"}, 12);
}

TEST(SampleBuilder, EqualsTheJsonRouteOnTheControllersGains) {
  for (const char* type : {"aftc", "ntsmc", "ctc", "pd"}) {
    json s = planar_scenario();
    s["controller"] = {{"type", type}};
    expect_same_samples(s, {}, 13);
  }
}

TEST(SampleBuilder, APathThatIsNoFieldIsEverySamplesError) {
  CampaignSpec spec;
  spec.scenario = scenario_to_json(scenario_from_json(testing::short_scenario()));
  Dispersion d;
  d.path = "/faults/7/start";
  d.low = 0;
  d.high = 1;
  spec.dispersions = {d};
  const double code = 0.5;
  const std::string expected = outcome([&] { return json_route(spec, &code, 0); });
  EXPECT_NE(expected.find("no such field"), std::string::npos);
  EXPECT_EQ(outcome([&] { return SampleBuilder(spec).build(&code, 0); }), expected);
}

TEST(SampleBuilder, OfTwoRefusedDrawsTheReadersFirstIsTheError) {
  // Listed against the document's order: the seed (simulation) after the actuator (faults).
  CampaignSpec spec;
  spec.scenario = scenario_to_json(scenario_from_json(testing::short_scenario()));
  Dispersion seed, actuator;
  seed.path = "/simulation/seed";
  actuator.path = "/faults/1/actuator";
  seed.low = actuator.low = 0;
  seed.high = actuator.high = 4;
  spec.dispersions = {seed, actuator};
  const double codes[] = {2.5, 0.25};
  const std::string expected = outcome([&] { return json_route(spec, codes, 0); });
  EXPECT_EQ(expected, "error: /faults/1/actuator: expected an integer, got 0.25");
  EXPECT_EQ(outcome([&] { return SampleBuilder(spec).build(codes, 0); }), expected);
}

TEST(SampleBuilder, DrawsThatBreakARuleBetweenFieldsAreTheirSamplesErrorForEveryController) {
  // Each draw valid alone (the load-time check), some pairs not: a settle time
  // at or beyond the drawn duration. validate()'s rule, checked once per
  // sample and never skipped by the runs.
  json campaign = testing::short_campaign(16);
  campaign["dispersions"] = json::parse(R"([
    {"path": "/simulation/duration", "distribution": "choice", "values": [2.0, 1.5]},
    {"path": "/evaluation/settle_time", "distribution": "choice", "values": [1.0, 1.8]}
  ])");
  const CampaignSpec spec = campaign_from_json(campaign);
  const CampaignResult r = run_campaign(spec);
  long long refused = 0;
  for (const SampleOutcome& s : r.samples) {
    const bool broken = s.codes[0] == 1 && s.codes[1] == 1;
    for (const RunRecord& run : s.runs) {
      EXPECT_EQ(run.error, broken ? "/evaluation/settle_time: must be < duration = 1.5, got 1.8" : "");
      refused += run.ok() ? 0 : 1;
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_LT(refused, 32);
}

TEST(SampleBuilder, ACampaignReadsItsUrdfOnce) {
  json campaign = {{"scenario", urdf_scenario()}, {"controllers", {"aftc", "ctc"}}, {"samples", 16}, {"seed", 3}};
  campaign["scenario"]["simulation"] = {{"duration", 0.02}, {"dt", 0.001}};
  campaign["scenario"]["evaluation"] = {{"settle_time", 0.01}};
  campaign["dispersions"] = json::parse(R"([
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/plant/link_mass_scale/2", "distribution": "uniform", "low": 0.8, "high": 1.2},
    {"path": "/initial/joint_angles/3", "distribution": "normal", "mean": 0, "std": 0.1}
  ])");
  const CampaignSpec spec = campaign_from_json(campaign);
  const long long before = urdf_parse_count();
  const CampaignResult result = run_campaign(spec);
  EXPECT_EQ(urdf_parse_count() - before, 1);
  EXPECT_EQ(result.samples.size(), 16u);
  EXPECT_EQ(result.errors(), 0);
  // Twice the samples: still one read.
  campaign["samples"] = 32;
  const CampaignSpec twice = campaign_from_json(campaign);
  const long long again = urdf_parse_count();
  EXPECT_EQ(run_campaign(twice).samples.size(), 32u);
  EXPECT_EQ(urdf_parse_count() - again, 1);
}

}  // namespace
}  // namespace ftclab
