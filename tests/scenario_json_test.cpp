// Scenario schema: defaults, normalised document, round trip, per-joint
// default derivation, and every class of input error with its JSON Pointer.
#include "core/scenario/scenario_json.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "core/controllers/registry.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// Field-for-field comparison of two scenarios (the structs have no operator==).
auto fields(const BaseParams& b) { return std::tie(b.mass, b.inertia, b.joint_offset); }
auto fields(const LinkParams& l) { return std::tie(l.length, l.mass, l.inertia, l.com); }
auto fields(const PlantScales& p) {
  return std::tie(p.base_mass_scale, p.base_inertia_scale, p.link_mass_scale, p.link_inertia_scale);
}
auto fields(const InitialState& s) { return std::tie(s.base_angle, s.joint_angles, s.joint_rates); }
auto fields(const ReferenceParams& r) { return std::tie(r.amplitude, r.frequency, r.phase, r.offset); }
auto fields(const DisturbanceParams& d) { return std::tie(d.amplitude, d.frequency, d.phase, d.noise_std); }
auto fields(const FaultEvent& e) {
  return std::tie(e.actuator, e.start, e.effectiveness, e.kind, e.duration, e.period, e.duty, e.bias);
}
auto fields(const SimulationParams& s) {
  return std::tie(s.duration, s.dt, s.control_period, s.record_every, s.seed);
}
auto fields(const EvaluationParams& e) { return std::tie(e.settle_time, e.tolerance); }

void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_TRUE(fields(a.robot.base) == fields(b.robot.base));
  ASSERT_EQ(a.n(), b.n());
  for (int i = 0; i < a.n(); ++i) EXPECT_TRUE(fields(a.robot.links[i]) == fields(b.robot.links[i])) << "link " << i;
  EXPECT_TRUE(fields(a.plant) == fields(b.plant));
  EXPECT_TRUE(fields(a.initial) == fields(b.initial));
  EXPECT_TRUE(fields(a.reference) == fields(b.reference));
  EXPECT_TRUE(fields(a.disturbance) == fields(b.disturbance));
  ASSERT_EQ(a.faults.size(), b.faults.size());
  for (std::size_t i = 0; i < a.faults.size(); ++i) EXPECT_TRUE(fields(a.faults[i]) == fields(b.faults[i])) << i;
  EXPECT_EQ(a.actuators.torque_limit, b.actuators.torque_limit);
  EXPECT_EQ(a.sensors.angle_noise_std, b.sensors.angle_noise_std);
  EXPECT_EQ(a.sensors.rate_noise_std, b.sensors.rate_noise_std);
  EXPECT_EQ(a.controller.type, b.controller.type);
  EXPECT_EQ(a.controller.gains, b.controller.gains);
  EXPECT_TRUE(fields(a.simulation) == fields(b.simulation));
  EXPECT_TRUE(fields(a.evaluation) == fields(b.evaluation));
}

// Parses `doc` and expects a SpecError at `path` whose message contains `message`.
void expect_error(const json& doc, const std::string& path, const std::string& message) {
  try {
    scenario_from_json(doc);
    ADD_FAILURE() << "no error for " << doc.dump() << ", expected " << path << ": " << message;
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(e.message().find(message), std::string::npos) << e.what();
  }
}

void expect_invalid(const Scenario& s, const std::string& path, const std::string& message) {
  try {
    validate(s);
    ADD_FAILURE() << "no error, expected " << path << ": " << message;
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(e.message().find(message), std::string::npos) << e.what();
  }
}

json parse(const char* text) { return json::parse(text); }

// --------------------------------------------------------------- defaults

TEST(ScenarioDefaults, ArePaperSetup) {
  const Scenario s;
  EXPECT_EQ(s.robot.base.mass, 40.0);
  EXPECT_EQ(s.robot.base.inertia, 34.0);
  EXPECT_EQ(s.robot.base.joint_offset, 1.0);
  ASSERT_EQ(s.n(), 2);
  for (const LinkParams& l : s.robot.links) {
    EXPECT_EQ(l.length, 3.0);
    EXPECT_EQ(l.mass, 3.0);
    EXPECT_EQ(l.inertia, 1.0);
    EXPECT_EQ(l.com, 1.5);
  }
  EXPECT_EQ(s.reference.phase, (std::vector<double>{0.0, M_PI / 2}));
  EXPECT_EQ(s.reference.frequency, (std::vector<double>{0.2 * M_PI, 0.2 * M_PI}));
  EXPECT_EQ(s.disturbance.amplitude, (std::vector<double>{0.05, 0.05}));
  // The paper's gains, in the order of each law's description.
  EXPECT_EQ(s.controller.type, "aftc");
  EXPECT_EQ(s.controller.gains, (std::vector<std::vector<double>>{{0.15}, {0.2}, {0.5}, {0.001}, {1.0}, {3.0}, {0.1, 0.1}, {0.95}}));
  EXPECT_EQ(default_controller_params("ntsmc", 2).gains,
            (std::vector<std::vector<double>>{{1.8}, {3.0}, {2.0}, {3.0}, {2.0}, {5.0 / 3.0}, {1.1}, {0.1}}));
  EXPECT_EQ(default_controller_params("ctc", 2).gains, (std::vector<std::vector<double>>{{0.28}, {0.4}}));
  EXPECT_EQ(s.steps(), 20000);
  EXPECT_NO_THROW(validate(s));
}

TEST(ScenarioDefaults, EmptyObjectParsesToDefaults) {
  const Scenario s = scenario_from_json(json::object());
  expect_same(s, Scenario{});
  // The default start is the reference at t = 0: (0 + sin 0, 0 + sin pi/2).
  EXPECT_DOUBLE_EQ(s.initial.joint_angles[0], 0.0);
  EXPECT_DOUBLE_EQ(s.initial.joint_angles[1], 1.0);
  EXPECT_TRUE(s.actuators.torque_limit.empty());
  EXPECT_TRUE(s.faults.empty());
}

TEST(ScenarioDefaults, EmptySectionsParseToDefaults) {
  const json doc = parse(R"({"robot": {"base": {}}, "plant": {}, "controller": {"gains": {}}, "faults": []})");
  expect_same(scenario_from_json(doc), Scenario{});
}

TEST(ScenarioDefaults, ThreeLinksDeriveFromTwoLinkDefaults) {
  const Scenario s = scenario_from_json(parse(R"({"robot": {"links": [{}, {"mass": 2}, {"length": 2}]}})"));
  ASSERT_EQ(s.n(), 3);
  EXPECT_EQ(s.reference.phase, (std::vector<double>{0.0, M_PI / 2, 0.0}));
  EXPECT_EQ(s.reference.amplitude, (std::vector<double>{1.0, 1.0, 1.0}));
  EXPECT_EQ(s.reference.frequency, (std::vector<double>(3, 0.2 * M_PI)));
  EXPECT_EQ(s.disturbance.phase, (std::vector<double>{0.0, M_PI / 2, 0.0}));
  EXPECT_EQ(s.disturbance.amplitude, (std::vector<double>(3, 0.05)));
  EXPECT_EQ(s.plant.link_mass_scale, (std::vector<double>(3, 1.0)));
  EXPECT_EQ(s.initial.joint_rates, (std::vector<double>(3, 0.0)));
  EXPECT_EQ(s.controller.gain("chi0"), (std::vector<double>(3, 0.1)));
  // Joint angles start on the reference: sin(phase) = (0, 1, 0).
  ASSERT_EQ(s.initial.joint_angles.size(), 3u);
  EXPECT_DOUBLE_EQ(s.initial.joint_angles[0], 0.0);
  EXPECT_DOUBLE_EQ(s.initial.joint_angles[1], 1.0);
  EXPECT_DOUBLE_EQ(s.initial.joint_angles[2], 0.0);
  // Missing link fields take LinkParams defaults; com is half the given length.
  EXPECT_EQ(s.robot.links[1].mass, 2.0);
  EXPECT_EQ(s.robot.links[1].com, 1.5);
  EXPECT_EQ(s.robot.links[2].length, 2.0);
  EXPECT_EQ(s.robot.links[2].mass, 3.0);
  EXPECT_EQ(s.robot.links[2].com, 1.0);
}

TEST(ScenarioDefaults, JointAnglesFollowTheParsedReference) {
  const Scenario s = scenario_from_json(
      parse(R"({"reference": {"offset": [0.5, -1], "amplitude": [2, 3], "phase": [0.5235987755982988, 0]}})"));
  EXPECT_NEAR(s.initial.joint_angles[0], 0.5 + 2 * 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(s.initial.joint_angles[1], -1.0);
  // Given explicitly, they are taken as given.
  const Scenario t = scenario_from_json(parse(R"({"initial": {"joint_angles": [0.3, 0.4]}})"));
  EXPECT_EQ(t.initial.joint_angles, (std::vector<double>{0.3, 0.4}));
}

// --------------------------------------------------------------- normalised document, round trip

Scenario a_busy_scenario() {
  Scenario s;
  s.robot.base = {50, 30, 0.5};
  s.robot.links = {{2.0, 4.0, 0.8, 0.9}, {2.5, 3.5, 1.2, 2.5}, {1.0, 1.0, 0.1, 0.0}};
  s.plant = {1.1, 0.9, {1.0, 1.2, 0.8}, {1.0, 1.0, 0.7}};
  s.initial = {0.1, {0.2, 0.3, -0.4}, {0.0, 0.01, 0.02}};
  s.reference = {{1, 0.5, 0.25}, {0.1, 0.2, 0.3}, {0, 1, 2}, {0.1, 0, -0.1}};
  s.disturbance = {{0.1, 0.2, 0.3}, {1, 2, 3}, {0, 0, 0}, 0.01};
  s.faults = {{1, 5.0, 0.3, FaultKind::step, 0.0, 1.0, 0.5, 0.0},
              {2, 7.5, 0.0, FaultKind::ramp, 2.0, 1.0, 0.5, 0.1},
              {0, 30.0, 0.5, FaultKind::intermittent, 0.0, 0.4, 0.25, -0.2}};
  s.actuators.torque_limit = {5, 6, 7};
  s.sensors = {1e-4, 2e-4};
  s.controller = default_controller_params("ntsmc", 3);
  const std::pair<const char*, double> gains[] = {{"alpha", 1.5}, {"phi", 2.0}, {"sigma1", 2.5}, {"sigma2", 3.5},
                                                  {"a", 1.5},     {"b", 1.5},   {"c1", 1.0},     {"c2", 0.2}};
  for (const auto& [name, value] : gains) s.controller.set_gain(name, value);
  s.simulation = {10.0, 2e-3, 0.01, 5, 18446744073709551615ull};
  s.evaluation = {2.0, 0.02};
  return s;
}

TEST(ScenarioJson, NormalisedDocumentIsExplicit) {
  const json doc = scenario_to_json(Scenario{});
  EXPECT_EQ(doc.at(json::json_pointer("/robot/links/1/com")), 1.5);
  EXPECT_EQ(doc.at("controller").at("type"), "aftc");
  const json& gains = doc.at("controller").at("gains");
  EXPECT_EQ(gains.size(), 8u);
  EXPECT_FALSE(gains.contains("kv"));
  EXPECT_EQ(gains.at("chi0"), json({0.1, 0.1}));
  EXPECT_TRUE(doc.at("actuators").at("torque_limit").is_null());
  EXPECT_EQ(doc.at("faults"), json::array());
  EXPECT_TRUE(doc.at("simulation").at("seed").is_number_unsigned());
  EXPECT_EQ(doc.at("initial").at("joint_angles"), json({0.0, 1.0}));

  const json busy = scenario_to_json(a_busy_scenario());
  ASSERT_EQ(busy.at("faults").size(), 3u);
  for (const json& f : busy.at("faults")) EXPECT_EQ(f.size(), 8u);
  EXPECT_EQ(busy.at("faults").at(2).at("kind"), "intermittent");
  EXPECT_EQ(busy.at("actuators").at("torque_limit"), json({5.0, 6.0, 7.0}));
  EXPECT_EQ(busy.at("controller").at("gains"),
            parse(R"({"alpha": 1.5, "phi": 2.0, "sigma1": 2.5, "sigma2": 3.5,
                      "a": 1.5, "b": 1.5, "c1": 1.0, "c2": 0.2})"));
}

TEST(ScenarioJson, RoundTripReproducesEveryField) {
  for (const Scenario& s : {Scenario{}, a_busy_scenario()}) {
    const json doc = scenario_to_json(s);
    const Scenario back = scenario_from_json(doc);
    expect_same(back, s);
    EXPECT_EQ(scenario_to_json(back), doc);
    // Through text as well: doubles are written so that they read back exactly.
    expect_same(scenario_from_json(json::parse(doc.dump())), s);
  }
}

TEST(ScenarioJson, RoundTripForEachControllerType) {
  Scenario s;
  s.controller = default_controller_params("ctc", 2);
  s.controller.set_gain("kv", 0.0);
  s.controller.set_gain("kp", 1.25);
  expect_same(scenario_from_json(scenario_to_json(s)), s);
  s = Scenario{};
  s.controller.set_gain("k1", 0.3);
  s.controller.gain("chi0") = {0.2, -0.1};
  expect_same(scenario_from_json(scenario_to_json(s)), s);
  for (const ControllerDescription* c : registered_controllers()) {  // every law's defaults, written and read back
    s = Scenario{};
    s.controller = default_controller_params(*c, 2);
    expect_same(scenario_from_json(scenario_to_json(s)), s);
  }
}

// --------------------------------------------------------------- shape errors

TEST(ScenarioErrors, DocumentMustBeAnObject) {
  expect_error(json::array(), "", "expected an object, got array");
  expect_error(json(3), "", "expected an object, got number");
}

TEST(ScenarioErrors, UnknownKeysAnywhere) {
  expect_error(parse(R"({"colour": 1})"), "/colour", "unknown key");
  expect_error(parse(R"({"robot": {"links": [{}, {"colour": "red"}]}})"), "/robot/links/1/colour", "unknown key");
  expect_error(parse(R"({"robot": {"base": {"mass": 1, "volume": 2}}})"), "/robot/base/volume", "unknown key");
  expect_error(parse(R"({"faults": [{"actuator": 0, "strat": 1}]})"), "/faults/0/strat", "unknown key");
  // Pointer tokens are escaped: '~' -> "~0", '/' -> "~1".
  expect_error(parse(R"({"simulation": {"a/b~c": 1}})"), "/simulation/a~1b~0c", "unknown key");
}

TEST(ScenarioErrors, GainKeyOfAnotherControllerTypeIsUnknown) {
  expect_error(parse(R"({"controller": {"gains": {"kv": 1}}})"), "/controller/gains/kv", "unknown key");
  expect_error(parse(R"({"controller": {"type": "ntsmc", "gains": {"k1": 1}}})"), "/controller/gains/k1",
               "unknown key");
  // With the matching type the same key is accepted and the other types keep their defaults.
  const Scenario s = scenario_from_json(parse(R"({"controller": {"type": "ctc", "gains": {"kv": 1}}})"));
  EXPECT_EQ(s.controller.gain("kv")[0], 1.0);
  EXPECT_EQ(s.controller.gain("kp")[0], 0.4);
}

TEST(ScenarioErrors, WrongTypes) {
  expect_error(parse(R"({"simulation": {"dt": "0.001"}})"), "/simulation/dt", "expected a number, got string");
  expect_error(parse(R"({"robot": {"base": {"mass": true}}})"), "/robot/base/mass", "expected a number, got boolean");
  expect_error(parse(R"({"robot": {"base": {"mass": null}}})"), "/robot/base/mass", "expected a number, got null");
  expect_error(parse(R"({"robot": []})"), "/robot", "expected an object, got array");
  expect_error(parse(R"({"robot": {"links": {}}})"), "/robot/links", "expected an array, got object");
  expect_error(parse(R"({"faults": {}})"), "/faults", "expected an array, got object");
  expect_error(parse(R"({"faults": [3]})"), "/faults/0", "expected an object, got number");
  expect_error(parse(R"({"reference": {"phase": [0, "x"]}})"), "/reference/phase/1", "expected a number, got string");
  expect_error(parse(R"({"controller": {"type": 1}})"), "/controller/type", "expected a string, got number");
  expect_error(parse(R"({"controller": {"type": "pid"}})"), "/controller/type",
               R"(must be one of "aftc", "ntsmc", "ctc", "pd", got "pid")");
  expect_error(parse(R"({"faults": [{"kind": "sine"}]})"), "/faults/0/kind",
               R"(must be one of "step", "ramp", "intermittent", got "sine")");
}

// JSON null is a value of its own type (docs/scenario.md, "Errors"): a type
// error everywhere but actuators.torque_limit, where it means no saturation.
TEST(ScenarioErrors, NullIsATypeErrorExceptTheTorqueLimit) {
  expect_error(parse(R"({"robot": null})"), "/robot", "expected an object, got null");
  expect_error(parse(R"({"faults": null})"), "/faults", "expected an array, got null");
  expect_error(parse(R"({"faults": [{"kind": null}]})"), "/faults/0/kind", "expected a string, got null");
  expect_error(parse(R"({"simulation": {"seed": null}})"), "/simulation/seed", "expected an integer, got null");
  expect_error(parse(R"({"reference": {"phase": [0, null]}})"), "/reference/phase/1", "expected a number, got null");
  expect_error(parse(R"({"controller": {"type": null}})"), "/controller/type", "expected a string, got null");
  EXPECT_TRUE(scenario_from_json(parse(R"({"actuators": {"torque_limit": null}})")).actuators.torque_limit.empty());
}

// A range error carries its requirement apart from the value, so that a
// caller (the campaign's support check) can quote the bound alone.
TEST(ScenarioErrors, RangeErrorsKeepTheRequirementApart) {
  try {
    scenario_from_json(parse(R"({"plant": {"base_mass_scale": -1.7e308}})"));
    ADD_FAILURE() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/plant/base_mass_scale");
    EXPECT_EQ(e.message(), "must be > 0, got -1.7e+308");
    EXPECT_EQ(e.requirement(), "must be > 0");
    // Re-raised for an embedding document (a campaign's scenario): all parts kept.
    const SpecError outer = e.under("/campaign/scenario");
    EXPECT_EQ(outer.path(), "/campaign/scenario/plant/base_mass_scale");
    EXPECT_EQ(outer.message(), e.message());
    EXPECT_EQ(outer.requirement(), "must be > 0");
  }
  try {
    scenario_from_json(parse(R"({"robot": {"links": []}})"));
    ADD_FAILURE() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.requirement(), "");  // not a value out of its range
  }
}

TEST(ScenarioErrors, IntegerFields) {
  expect_error(parse(R"({"faults": [{"actuator": 1.5}]})"), "/faults/0/actuator", "expected an integer, got 1.5");
  expect_error(parse(R"({"simulation": {"record_every": 2.5}})"), "/simulation/record_every",
               "expected an integer, got 2.5");
  expect_error(parse(R"({"simulation": {"record_every": 0}})"), "/simulation/record_every", "must be in [1, 2147483647], got 0");
  expect_error(parse(R"({"simulation": {"seed": -1}})"), "/simulation/seed", "must be a non-negative integer, got -1");
  expect_error(parse(R"({"simulation": {"seed": "7"}})"), "/simulation/seed", "expected an integer, got string");
  // Integral floats are integers; the full unsigned 64-bit seed range is kept exactly.
  EXPECT_EQ(scenario_from_json(parse(R"({"simulation": {"record_every": 4.0}})")).simulation.record_every, 4);
  EXPECT_EQ(scenario_from_json(parse(R"({"simulation": {"seed": 18446744073709551615}})")).simulation.seed,
            18446744073709551615ull);
}

TEST(ScenarioErrors, PerJointArraysNeedOneEntryPerLink) {
  expect_error(parse(R"({"reference": {"phase": [0, 1, 2]}})"), "/reference/phase",
               "expected 2 entries (one per link), got 3");
  expect_error(parse(R"({"robot": {"links": [{}, {}, {}]}, "initial": {"joint_rates": [0, 0]}})"),
               "/initial/joint_rates", "expected 3 entries (one per link), got 2");
  expect_error(parse(R"({"robot": {"links": [{}]}, "plant": {"link_mass_scale": [1, 1]}})"),
               "/plant/link_mass_scale", "expected 1 entry (one per link), got 2");
  expect_error(parse(R"({"controller": {"gains": {"chi0": [0.1]}}})"), "/controller/gains/chi0",
               "expected 2 entries (one per link), got 1");
  expect_error(parse(R"({"disturbance": {"amplitude": 0.05}})"), "/disturbance/amplitude",
               "expected an array, got number");
}

TEST(ScenarioErrors, LinkCount) {
  expect_error(parse(R"({"robot": {"links": []}})"), "/robot/links", "expected 1 to 20 links, got 0");
  json doc;
  doc["robot"]["links"] = json::array();
  for (int i = 0; i < 20; ++i) doc["robot"]["links"].push_back(json::object());
  EXPECT_EQ(scenario_from_json(doc).n(), 20);
  doc["robot"]["links"].push_back(json::object());
  expect_error(doc, "/robot/links", "expected 1 to 20 links, got 21");
}

// --------------------------------------------------------------- range errors

TEST(ScenarioErrors, FaultFields) {
  const json two =
      parse(R"({"faults": [{"actuator": 0, "effectiveness": 0.5}, {"actuator": 1, "effectiveness": 1.3}]})");
  expect_error(two, "/faults/1/effectiveness", "must be in [0, 1], got 1.3");
  expect_error(parse(R"({"faults": [{"actuator": 2}]})"), "/faults/0/actuator", "must be in [0, 1], got 2");
  expect_error(parse(R"({"faults": [{"actuator": -1}]})"), "/faults/0/actuator", "must be in [0, 1], got -1");
  expect_error(parse(R"({"faults": [{"start": -1}]})"), "/faults/0/start", "must be >= 0, got -1");
  expect_error(parse(R"({"faults": [{"kind": "ramp"}]})"), "/faults/0/duration", "must be > 0 for a ramp fault, got 0");
  expect_error(parse(R"({"faults": [{"duty": 0}]})"), "/faults/0/duty", "must be in (0, 1], got 0");
  expect_error(parse(R"({"faults": [{"period": 0}]})"), "/faults/0/period", "must be > 0, got 0");
  // A fault after the end of the run is harmless; a ramp with a duration is fine.
  EXPECT_NO_THROW(scenario_from_json(parse(R"({"faults": [{"start": 100, "kind": "ramp", "duration": 1}]})")));
}

TEST(ScenarioErrors, RobotAndModelRanges) {
  expect_error(parse(R"({"robot": {"base": {"mass": -1}}})"), "/robot/base/mass", "must be > 0, got -1");
  expect_error(parse(R"({"robot": {"base": {"joint_offset": -0.5}}})"), "/robot/base/joint_offset",
               "must be >= 0, got -0.5");
  expect_error(parse(R"({"robot": {"links": [{}, {"com": 4}]}})"), "/robot/links/1/com", "must be in [0, 3], got 4");
  expect_error(parse(R"({"robot": {"links": [{"length": 0}, {}]}})"), "/robot/links/0/length", "must be > 0, got 0");
  expect_error(parse(R"({"plant": {"link_inertia_scale": [1, 0]}})"), "/plant/link_inertia_scale/1",
               "must be > 0, got 0");
  expect_error(parse(R"({"reference": {"frequency": [-1, 0]}})"), "/reference/frequency/0", "must be >= 0, got -1");
  expect_error(parse(R"({"disturbance": {"noise_std": -0.1}})"), "/disturbance/noise_std", "must be >= 0, got -0.1");
  expect_error(parse(R"({"sensors": {"rate_noise_std": -1}})"), "/sensors/rate_noise_std", "must be >= 0, got -1");
}

TEST(ScenarioErrors, GainRanges) {
  expect_error(parse(R"({"controller": {"gains": {"b_max": 1}}})"), "/controller/gains/b_max",
               "must be in (0, 1), got 1");
  expect_error(parse(R"({"controller": {"gains": {"k1": 0}}})"), "/controller/gains/k1", "must be > 0, got 0");
  expect_error(parse(R"({"controller": {"type": "ntsmc", "gains": {"b": 2}}})"), "/controller/gains/b",
               "must be in (1, 2), got 2");
  expect_error(parse(R"({"controller": {"type": "ntsmc", "gains": {"a": 1}}})"), "/controller/gains/a",
               "must be > 1, got 1");
  expect_error(parse(R"({"controller": {"type": "ctc", "gains": {"kp": -1}}})"), "/controller/gains/kp",
               "must be >= 0, got -1");
}

TEST(ScenarioErrors, SimulationTiming) {
  expect_error(parse(R"({"simulation": {"dt": -1}})"), "/simulation/dt", "must be >= 1e-06, got -1");
  expect_error(parse(R"({"simulation": {"dt": 1e-7}})"), "/simulation/dt", "must be >= 1e-06, got 1e-07");
  expect_error(parse(R"({"simulation": {"duration": 0}})"), "/simulation/duration", "must be > 0, got 0");
  expect_error(parse(R"({"simulation": {"duration": 20.0005}})"), "/simulation/duration",
               "must be an integer multiple of dt = 0.001, got 20.0005");
  expect_error(parse(R"({"simulation": {"control_period": 0.0015}})"), "/simulation/control_period",
               "must be 0 or an integer multiple of dt = 0.001, got 0.0015");
  expect_error(parse(R"({"simulation": {"control_period": 0.0005}})"), "/simulation/control_period",
               "integer multiple of dt");
  expect_error(parse(R"({"simulation": {"control_period": -0.01}})"), "/simulation/control_period",
               "must be >= 0, got -0.01");
  // Decimal values that are not exact binary multiples are accepted (1e-9 relative).
  const Scenario s = scenario_from_json(parse(
      R"({"simulation": {"duration": 0.3, "dt": 0.1, "control_period": 0.3}, "evaluation": {"settle_time": 0}})"));
  EXPECT_EQ(s.steps(), 3);
  EXPECT_NO_THROW(scenario_from_json(parse(R"({"simulation": {"control_period": 0.005}})")));
}

TEST(ScenarioErrors, SettleTimeMustBeBeforeTheEnd) {
  expect_error(parse(R"({"evaluation": {"settle_time": 20}})"), "/evaluation/settle_time",
               "must be < duration = 20, got 20");
  expect_error(parse(R"({"simulation": {"duration": 4}})"), "/evaluation/settle_time",
               "must be < duration = 4, got 5");
  expect_error(parse(R"({"evaluation": {"tolerance": 0}})"), "/evaluation/tolerance", "must be > 0, got 0");
}

TEST(ScenarioErrors, ValidateChecksStructsBuiltInCode) {
  Scenario s;
  s.robot.base.mass = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(s, "/robot/base/mass", "must be finite, got nan");
  s = Scenario{};
  s.initial.base_angle = std::numeric_limits<double>::infinity();
  expect_invalid(s, "/initial/base_angle", "must be finite, got inf");
  s = Scenario{};
  s.reference.phase.push_back(0);
  expect_invalid(s, "/reference/phase", "expected 2 entries (one per link), got 3");
  s = Scenario{};
  s.controller.gain("chi0") = {0.1, std::nan("")};
  expect_invalid(s, "/controller/gains/chi0/1", "must be finite");
  s = Scenario{};
  s.robot.links.clear();
  expect_invalid(s, "/robot/links", "expected 1 to 20 links, got 0");
  s = Scenario{};
  s.actuators.torque_limit = {1};
  expect_invalid(s, "/actuators/torque_limit", "expected 2 entries (one per link), got 1");
}

TEST(ScenarioErrors, TorqueLimitForms) {
  EXPECT_TRUE(scenario_from_json(parse(R"({"actuators": {"torque_limit": null}})")).actuators.torque_limit.empty());
  const Scenario one = scenario_from_json(parse(R"({"actuators": {"torque_limit": 5}})"));
  EXPECT_EQ(one.actuators.torque_limit, (std::vector<double>{5, 5}));
  EXPECT_EQ(scenario_to_json(one).at("actuators").at("torque_limit"), json({5.0, 5.0}));
  const Scenario each = scenario_from_json(parse(R"({"actuators": {"torque_limit": [1, 2.5]}})"));
  EXPECT_EQ(each.actuators.torque_limit, (std::vector<double>{1, 2.5}));
  expect_error(parse(R"({"actuators": {"torque_limit": -1}})"), "/actuators/torque_limit", "must be > 0, got -1");
  expect_error(parse(R"({"actuators": {"torque_limit": 0}})"), "/actuators/torque_limit", "must be > 0, got 0");
  expect_error(parse(R"({"actuators": {"torque_limit": [1, -2]}})"), "/actuators/torque_limit/1",
               "must be > 0, got -2");
  expect_error(parse(R"({"actuators": {"torque_limit": [1]}})"), "/actuators/torque_limit",
               "expected 2 entries (one per link), got 1");
  expect_error(parse(R"({"actuators": {"torque_limit": "max"}})"), "/actuators/torque_limit",
               "must be null, a number, an array or \"urdf\", got \"max\"");
}

// --------------------------------------------------------------- set_by_pointer

TEST(ScenarioSetByPointer, ReplacesAnExistingField) {
  Scenario base;
  base.faults.push_back(FaultEvent{});
  json doc = scenario_to_json(base);
  set_by_pointer(doc, "/faults/0/start", 4.5);
  set_by_pointer(doc, "/simulation/dt", 0.002);
  set_by_pointer(doc, "/controller/gains/chi0/1", 0.3);
  set_by_pointer(doc, "/actuators/torque_limit", 8);  // null field, set to the scalar form
  const Scenario s = scenario_from_json(doc);
  EXPECT_EQ(s.faults[0].start, 4.5);
  EXPECT_EQ(s.simulation.dt, 0.002);
  EXPECT_EQ(s.controller.gain("chi0"), (std::vector<double>{0.1, 0.3}));
  EXPECT_EQ(s.actuators.torque_limit, (std::vector<double>{8, 8}));
  // The value is checked when the document is parsed, with the same pointer.
  set_by_pointer(doc, "/faults/0/effectiveness", 1.3);
  expect_error(doc, "/faults/0/effectiveness", "must be in [0, 1], got 1.3");
}

TEST(ScenarioSetByPointer, RejectsBadOrMissingPointers) {
  json doc = scenario_to_json(Scenario{});
  const json before = doc;
  const auto expect_set_error = [&](const std::string& pointer, const std::string& message) {
    try {
      set_by_pointer(doc, pointer, 1.0);
      ADD_FAILURE() << "no error for " << pointer;
    } catch (const SpecError& e) {
      EXPECT_EQ(e.path(), pointer);
      EXPECT_EQ(e.message(), message);
    }
  };
  expect_set_error("simulation/dt", "invalid JSON Pointer");
  expect_set_error("/simulation/d~2t", "invalid JSON Pointer");
  expect_set_error("/simulation/dtt", "no such field in the scenario");
  expect_set_error("/faults/0/start", "no such field in the scenario");  // no faults in the default scenario
  expect_set_error("/robot/links/5/mass", "no such field in the scenario");
  expect_set_error("/robot/links/-", "no such field in the scenario");
  expect_set_error("/simulation/dt/x", "no such field in the scenario");
  EXPECT_EQ(doc, before);  // nothing was created on the way
}

// --------------------------------------------------------------- files

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string file = testing::TempDir() + name;
  std::ofstream(file) << text;
  return file;
}

TEST(ScenarioFile, LoadsAValidFile) {
  const std::string file = write_temp("ftclab_scenario_ok.json", R"({"simulation": {"duration": 10}})");
  EXPECT_EQ(load_scenario_file(file).simulation.duration, 10.0);
}

TEST(ScenarioFile, MissingFile) {
  const std::string file = testing::TempDir() + "ftclab_no_such_scenario.json";
  try {
    load_scenario_file(file);
    ADD_FAILURE() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "");
    EXPECT_EQ(e.message(), "cannot read scenario file '" + file + "': No such file or directory");
  }
}

TEST(ScenarioFile, DirectoryIsNotReadable) {
  try {
    load_scenario_file(testing::TempDir());
    ADD_FAILURE() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "");
    EXPECT_EQ(e.message().rfind("cannot read scenario file '", 0), 0u) << e.what();
  }
}

TEST(ScenarioFile, InvalidJson) {
  const std::string file = write_temp("ftclab_scenario_bad.json", R"({"simulation": {"dt": 0.001,}})");
  try {
    load_scenario_file(file);
    ADD_FAILURE() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/simulation");  // the innermost object being read
    EXPECT_EQ(e.message().rfind("invalid JSON in '" + file + "' at byte 29 (line 1, column 29): ", 0), 0u) << e.what();
    EXPECT_NE(e.message().find("syntax error"), std::string::npos) << e.what();
  }
}

TEST(ScenarioFile, SchemaErrorsKeepTheirPointer) {
  const std::string file = write_temp("ftclab_scenario_unknown.json", R"({"robot": {"links": [{}, {"colour": 1}]}})");
  try {
    load_scenario_file(file);
    ADD_FAILURE() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/robot/links/1/colour");
  }
}

}  // namespace
}  // namespace ftclab

namespace ftclab {
namespace {

// A list of thousands of fault events is refused at its path before any is
// read (an outside test sent 150,000 empty ones: seconds of CPU to validate,
// a millisecond per simulation step).
TEST(ScenarioLimits, FaultListIsBounded) {
  nlohmann::json doc = {{"faults", nlohmann::json::array()}};
  for (int i = 0; i < kMaxFaults; ++i) doc["faults"].push_back(nlohmann::json::object());
  EXPECT_EQ(scenario_from_json(doc).faults.size(), static_cast<std::size_t>(kMaxFaults));
  doc["faults"].push_back(nlohmann::json::object());
  try {
    scenario_from_json(doc);
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/faults");
    EXPECT_NE(e.message().find("at most 1000 fault events, got 1001"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace ftclab

namespace ftclab {
namespace {

// A user's string of any length is quoted back cut: a 1-MB unknown key and a
// 1-MB string value give errors of a few kB (an outside test saw 20 MB on
// stderr).
TEST(ScenarioLimits, ErrorsQuoteLongStringsCut) {
  const std::string huge(1 << 20, 'k');
  for (const nlohmann::json& doc : {nlohmann::json{{huge, 1}}, nlohmann::json{{"controller", {{"type", huge}}}}}) {
    try {
      scenario_from_json(doc);
      ADD_FAILURE() << "accepted";
    } catch (const SpecError& e) {
      EXPECT_LT(std::string(e.what()).size(), 3 * SpecError::kMaxTextBytes);
      EXPECT_NE(std::string(e.what()).find("more bytes)"), std::string::npos);
    }
  }
  const SpecError short_one("/a/b", "must be > 0, got -1");
  EXPECT_EQ(std::string(short_one.what()), "/a/b: must be > 0, got -1");
}

// A ScenarioProbe throws exactly what parsing the changed document throws (or
// nothing when it parses), for a fault's fields (read again alone) and for
// the rest (parsed whole): local ranges, rules between a fault's fields and
// rules between sections (the actuator against the robot's joints).
TEST(ScenarioProbe, ThrowsWhatTheWholeParseThrows) {
  json doc = scenario_to_json(scenario_from_json(json{
      {"faults", {{{"actuator", 0}, {"start", 1.0}, {"effectiveness", 0.5}},
                  {{"actuator", 1}, {"start", 2.0}, {"kind", "intermittent"}, {"period", 0.5}, {"duty", 0.3}, {"duration", 3.0}},
                  {{"actuator", 1}, {"start", 6.0}, {"kind", "ramp"}, {"duration", 1.0}, {"effectiveness", 0.2}}}}}));
  const ScenarioProbe probe(doc);
  const std::vector<std::pair<std::string, json>> changes = {
      {"/faults/0/effectiveness", 0.3},  {"/faults/0/effectiveness", 1.3}, {"/faults/0/effectiveness", "x"},
      {"/faults/0/start", -1.0},         {"/faults/0/start", 50.0},        {"/faults/0/actuator", 1},
      {"/faults/0/actuator", 7},         {"/faults/1/duty", 0.0},          {"/faults/1/duty", 1.5},
      {"/faults/1/period", 0.0},         {"/faults/1/kind", "ramp"},       {"/faults/1/kind", "bogus"},
      {"/faults/2/duration", 0.0},       {"/faults/2/bias", 3.0},          {"/faults/2/kind", "step"},
      {"/simulation/dt", 0.0},           {"/simulation/dt", 0.002},        {"/evaluation/settle_time", 1e9},
      {"/plant/base_mass_scale", -1.0},
  };
  int refused = 0;
  for (const auto& [pointer, value] : changes) {
    json changed = doc;
    set_by_pointer(changed, pointer, value);
    std::string whole = "parses", probed = "parses";
    try {
      scenario_from_json(changed);
    } catch (const SpecError& e) {
      whole = e.path() + ": " + e.message();
    }
    try {
      probe.check(pointer, value);
    } catch (const SpecError& e) {
      probed = e.path() + ": " + e.message();
    }
    EXPECT_EQ(probed, whole) << pointer << " = " << value.dump();
    refused += whole != "parses";
  }
  EXPECT_GE(refused, 10);  // most of the changes above break a rule
  EXPECT_THROW(probe.check("/faults/3/start", 1.0), SpecError);  // no such fault: the whole parse says so
}

}  // namespace
}  // namespace ftclab
