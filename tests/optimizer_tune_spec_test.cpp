// The tune and falsify specs: defaults, the normalised round trip, the
// examples, and every kind of invalid input as a SpecError at its JSON Pointer.
#include <filesystem>

#include <gtest/gtest.h>

#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "optimizer/falsify_spec.hpp"
#include "optimizer/gains.hpp"
#include "optimizer/tune_spec.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

json small_tune() {
  return json::parse(R"({
    "campaign": {
      "scenario": {"simulation": {"duration": 2.0}, "evaluation": {"settle_time": 1.0},
                   "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.6}]},
      "seed": 9,
      "dispersions": [{"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0}]
    },
    "controller": "aftc",
    "parameters": [
      {"name": "k1", "low": 0.01, "high": 5, "scale": "log"},
      {"name": "lambda", "low": 0.5, "high": 10, "scale": "log", "initial": 2},
      {"name": "chi0", "low": 0.2, "high": 0.2}
    ],
    "objective": {"metric": "max_error_after_settle", "aggregate": "cvar", "alpha": 0.9, "divergence_penalty": 10},
    "train_samples": 8,
    "validation_samples": 16
  })");
}

json small_falsify() {
  return json::parse(R"({
    "scenario": {"simulation": {"duration": 2.0}, "evaluation": {"settle_time": 1.0},
                 "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.6}]},
    "controller": "aftc",
    "box": [{"path": "/faults/0/effectiveness", "low": 0.2, "high": 1.0},
            {"path": "/disturbance/amplitude/0", "low": 0.01, "high": 1.0, "scale": "log"}],
    "metric": "max_error_after_settle",
    "max_evaluations": 30
  })");
}

// The SpecError's path for the document (fails the test if none).
template <class Parse>
std::string error_path(const json& doc, Parse parse) {
  try {
    parse(doc);
  } catch (const SpecError& e) {
    return e.path();
  }
  ADD_FAILURE() << "no SpecError for " << doc.dump();
  return "<none>";
}
std::string tune_error(const json& doc) { return error_path(doc, tune_from_json); }
std::string falsify_error(const json& doc) { return error_path(doc, falsify_from_json); }

TEST(TuneSpec, DefaultsAndTheNormalisedRoundTrip) {
  const TuneSpec s = tune_from_json(small_tune());
  EXPECT_EQ(s.controller, "aftc");
  EXPECT_EQ(s.campaign.samples, 8);
  ASSERT_EQ(s.campaign.controllers.size(), 1u);
  EXPECT_EQ(s.campaign.controllers[0].name, "aftc");
  EXPECT_TRUE(s.campaign.controllers[0].is_plain_name());
  EXPECT_EQ(s.validation_samples, 16);
  ASSERT_EQ(s.parameters.size(), 3u);
  EXPECT_EQ(s.parameters[0].initial, 0.15);  // the scenario's (the paper's) k1
  EXPECT_TRUE(s.parameters[0].log);
  EXPECT_EQ(s.parameters[1].initial, 2.0);
  EXPECT_EQ(s.parameters[2].initial, 0.2);  // fixed: low == high
  EXPECT_EQ(s.search.algorithm, NLOPT_LN_BOBYQA);
  EXPECT_EQ(s.search.max_evaluations, 200);
  EXPECT_NE(s.validation_seed, s.campaign.seed);
  EXPECT_EQ(s.validation_seed, validation_seed_for(9));
  EXPECT_EQ(validation_campaign(s).seed, s.validation_seed);
  EXPECT_EQ(validation_campaign(s).samples, 16);

  const json normalised = tune_to_json(s);
  EXPECT_EQ(tune_to_json(tune_from_json(normalised)), normalised);
  EXPECT_FALSE(normalised["campaign"].contains("samples"));  // owned by train_samples
  EXPECT_FALSE(normalised["campaign"].contains("sensitivity"));  // tune's samples are plain draws
  EXPECT_EQ(normalised["parameters"][0]["initial"], 0.15);
}

TEST(TuneSpec, ScalarChi0IsEveryJointAndGainsApplyToTheScenario) {
  const TuneSpec s = tune_from_json(small_tune());
  const Scenario sc = scenario_with_gains(s, {0.7, 4.0, -0.3});
  EXPECT_EQ(sc.controller.type, "aftc");
  EXPECT_EQ(sc.controller.gain("k1")[0], 0.7);
  EXPECT_EQ(sc.controller.gain("lambda")[0], 4.0);
  EXPECT_EQ(sc.controller.gain("chi0"), (std::vector<double>{-0.3, -0.3}));
  EXPECT_EQ(sc.controller.gain("mu")[0], 0.5);  // untouched gains keep the scenario's
  EXPECT_EQ(gain_value(sc.controller, "chi0"), -0.3);
}

TEST(TuneSpec, TheControllerDefaultsToTheScenariosAndOtherTypesTakeTheirDefaults) {
  json doc = small_tune();
  doc.erase("controller");
  doc["campaign"]["scenario"]["controller"] = {{"type", "ctc"}, {"gains", {{"kp", 0.9}}}};
  doc["parameters"] = json::parse(R"([{"name": "kv", "low": 0.1, "high": 5}])");
  const TuneSpec s = tune_from_json(doc);
  EXPECT_EQ(s.controller, "ctc");
  EXPECT_EQ(s.parameters[0].initial, 0.28);  // the paper's kv
  EXPECT_EQ(scenario_with_gains(s, {1.0}).controller.gain("kp")[0], 0.9);  // the scenario's kp kept

  doc["controller"] = "ntsmc";
  doc["parameters"] = json::parse(R"([{"name": "phi", "low": 0.5, "high": 5}])");
  EXPECT_EQ(tune_error(doc), "/campaign/scenario/controller/gains");  // ctc gains would be dropped
  doc["campaign"]["scenario"]["controller"].erase("gains");
  EXPECT_EQ(tune_from_json(doc).parameters[0].initial, 3.0);  // NTSMC's default phi
}

TEST(TuneSpec, ErrorsNameTheField) {
  const auto with = [](const std::string& pointer, const json& value) {
    json doc = small_tune();
    doc[json::json_pointer(pointer)] = value;
    return doc;
  };
  EXPECT_EQ(tune_error(with("/bogus", 1)), "/bogus");
  EXPECT_EQ(tune_error(with("/controller", "pid")), "/controller");
  EXPECT_EQ(tune_error(with("/algorithm", "LN_BOBYQUA")), "/algorithm");
  EXPECT_EQ(tune_error(with("/algorithm", "LD_LBFGS_NOCEDAL")), "/algorithm");  // not compiled
  EXPECT_EQ(tune_error(with("/parameters/0/name", "kp")), "/parameters/0/name");  // a CTC gain
  EXPECT_EQ(tune_error(with("/parameters/0/low", 0)), "/parameters/0/low");       // log scale needs > 0
  EXPECT_EQ(tune_error(with("/parameters/0/high", 0.001)), "/parameters/0/high");  // below low
  EXPECT_EQ(tune_error(with("/parameters/0/scale", "ln")), "/parameters/0/scale");
  EXPECT_EQ(tune_error(with("/parameters/0/initial", 9)), "/parameters/0/initial");
  EXPECT_EQ(tune_error(with("/parameters/0/extra", 9)), "/parameters/0/extra");
  EXPECT_EQ(tune_error(with("/parameters/1/name", "k1")), "/parameters/1/name");  // twice
  EXPECT_EQ(tune_error(with("/parameters", json::array())), "/parameters");
  {  // list fields are bounded: each entry is validated and kept with the job
    const json constraint = {{"metric", "max_torque"}, {"aggregate", "quantile"}, {"alpha", 0.99}, {"max", 80}};
    json many = with("/algorithm", "LN_COBYLA");
    many["constraints"] = json::array();
    for (int k = 0; k <= kMaxConstraints; ++k) many["constraints"].push_back(constraint);
    EXPECT_EQ(tune_error(many), "/constraints");
    many["constraints"].erase(many["constraints"].begin());
    EXPECT_NO_THROW(tune_from_json(many));
  }
  {
    json doc = with("/parameters/0", {{"name", "k1"}, {"low", 0}, {"high", 1}});
    EXPECT_EQ(tune_error(doc), "/parameters/0/low");  // k1 must be > 0
    doc = with("/parameters/0", {{"name", "b_max"}, {"low", 0.5}, {"high", 1}});
    EXPECT_EQ(tune_error(doc), "/parameters/0/high");  // b_max must be < 1
    doc = with("/parameters/0", {{"name", "mu"}, {"low", 1}, {"high", 2}});
    EXPECT_EQ(tune_error(doc), "/parameters/0/initial");  // the scenario's 0.5 is outside
  }
  EXPECT_EQ(tune_error(with("/campaign/samples", 10)), "/campaign/samples");
  EXPECT_EQ(tune_error(with("/campaign/controllers", json::array({"aftc"}))), "/campaign/controllers");
  EXPECT_EQ(tune_error(with("/campaign/stop", {{"ci_halfwidth", 0.1}})), "/campaign/stop");
  EXPECT_EQ(tune_error(with("/campaign/sensitivity", {{"method", "sobol"}})), "/campaign/sensitivity");
  EXPECT_EQ(tune_error(with("/campaign/scenario/faults/0/effectiveness", 1.3)), "/campaign/scenario/faults/0/effectiveness");
  EXPECT_EQ(tune_error(with("/campaign/dispersions/0/path", "/no/such")), "/campaign/dispersions/0/path");
  EXPECT_EQ(tune_error(with("/campaign/dispersions/0",
                            {{"path", "/controller/gains/k1"}, {"distribution", "uniform"}, {"low", 0.1}, {"high", 1}})),
            "/campaign/dispersions/0/path");  // would override the tuned gain
  EXPECT_EQ(tune_error(with("/objective/metric", "max_eror")), "/objective/metric");
  EXPECT_EQ(tune_error(with("/objective/alpha", 1.5)), "/objective/alpha");
  EXPECT_EQ(tune_error(with("/objective/weight", 1)), "/objective/weight");
  EXPECT_EQ(tune_error(with("/train_samples", 0)), "/train_samples");
  EXPECT_EQ(tune_error(with("/validation_samples", -1)), "/validation_samples");
  EXPECT_EQ(tune_error(with("/validation_seed", 9)), "/validation_seed");  // the campaign's seed
  EXPECT_EQ(tune_error(with("/max_seconds", -1)), "/max_seconds");
  EXPECT_EQ(tune_error(with("/xtol_abs", 2)), "/xtol_abs");
  {
    json doc = with("/max_evaluations", 0);
    doc["xtol_abs"] = 0;
    EXPECT_EQ(tune_error(doc), "/max_evaluations");  // no stopping rule at all
    doc = with("/algorithm", "GN_DIRECT_L");
    doc["max_evaluations"] = 0;
    EXPECT_EQ(tune_error(doc), "/max_evaluations");  // a global algorithm needs a budget
  }

  // Constraints: only with algorithms that take them; each field checked.
  const json torque = {{"metric", "max_torque"}, {"aggregate", "quantile"}, {"alpha", 0.99}, {"max", 80}};
  EXPECT_EQ(tune_error(with("/constraints", json::array({torque}))), "/constraints");  // BOBYQA
  json cobyla = with("/constraints", json::array({torque}));
  cobyla["algorithm"] = "LN_COBYLA";
  const TuneSpec s = tune_from_json(cobyla);
  ASSERT_EQ(s.constraints.size(), 1u);
  EXPECT_TRUE(s.constraints[0].upper);
  EXPECT_EQ(s.constraints[0].value.divergence_penalty, 80 + 800);  // default: far on the violating side
  EXPECT_EQ(s.search.constraints, 1);
  EXPECT_EQ(s.constraints[0].margin, 0.0);  // a quantile: searched on its confidence bound, no margin
  EXPECT_EQ(s.search.constraint_margins, std::vector<double>{0.0});
  json mean_torque = cobyla;
  mean_torque["constraints"][0]["aggregate"] = "mean";
  mean_torque["constraints"][0].erase("alpha");
  EXPECT_EQ(tune_from_json(mean_torque).constraints[0].margin, 0.8);  // others: 1% of the bound
  cobyla["constraints"][0]["margin"] = -1;
  EXPECT_EQ(tune_error(cobyla), "/constraints/0/margin");
  cobyla["constraints"][0].erase("margin");
  cobyla["constraints"][0].erase("max");
  EXPECT_EQ(tune_error(cobyla), "/constraints/0/max");
  cobyla["constraints"][0]["min"] = 1;
  cobyla["constraints"][0]["max"] = 2;
  EXPECT_EQ(tune_error(cobyla), "/constraints/0/min");
  cobyla["constraints"][0].erase("min");
  cobyla["constraints"][0]["metric"] = "torque";
  EXPECT_EQ(tune_error(cobyla), "/constraints/0/metric");

  json auglag = with("/algorithm", "AUGLAG");
  EXPECT_EQ(tune_error(auglag), "/local_algorithm");
  auglag["local_algorithm"] = "LN_BOBYQA";
  EXPECT_NO_THROW(tune_from_json(auglag));
  EXPECT_EQ(tune_error(with("/local_algorithm", "LN_COBYLA")), "/local_algorithm");  // BOBYQA takes none
}

TEST(FalsifySpec, DefaultsRoundTripAndVariables) {
  const FalsifySpec s = falsify_from_json(small_falsify());
  EXPECT_EQ(s.search.algorithm, NLOPT_GN_DIRECT_L);
  EXPECT_EQ(s.box.size(), 2u);
  EXPECT_TRUE(s.box[1].log);
  const json normalised = falsify_to_json(s);
  EXPECT_EQ(falsify_to_json(falsify_from_json(normalised)), normalised);
  const std::vector<Variable> vars = falsify_variables(s);
  EXPECT_EQ(vars[0].initial, 0.6);   // the scenario's value, inside the box
  EXPECT_EQ(vars[1].initial, 0.05);  // the paper's disturbance amplitude
  const Scenario sc = falsify_scenario(s, {0.25, 0.5});
  EXPECT_EQ(sc.faults[0].effectiveness, 0.25);
  EXPECT_EQ(sc.disturbance.amplitude[0], 0.5);
  const CampaignSpec baseline = random_baseline_campaign(s, 40);
  EXPECT_EQ(baseline.samples, 40);
  EXPECT_EQ(baseline.noise_seed, NoiseSeed::scenario);
  EXPECT_EQ(baseline.dispersions[1].distribution, Distribution::loguniform);
}

TEST(FalsifySpec, TheBoxIsBounded) {
  json doc = small_falsify();
  const json first = doc["box"][0];
  doc["box"] = json::array();
  for (int k = 0; k <= kMaxBoxDimensions; ++k) doc["box"].push_back(first);  // refused by count before any is read
  EXPECT_EQ(falsify_error(doc), "/box");
}

TEST(FalsifySpec, ErrorsNameTheField) {
  const auto with = [](const std::string& pointer, const json& value) {
    json doc = small_falsify();
    doc[json::json_pointer(pointer)] = value;
    return doc;
  };
  EXPECT_EQ(falsify_error(with("/box/0/path", "/faults/3/start")), "/box/0/path");
  EXPECT_EQ(falsify_error(with("/box/0/path", "/faults/0/kind")), "/box/0/path");  // a string field
  EXPECT_EQ(falsify_error(with("/box/0/path", "/controller/type")), "/box/0/path");
  EXPECT_EQ(falsify_error(with("/box/1/path", "/faults/0/effectiveness")), "/box/1/path");  // twice
  EXPECT_EQ(falsify_error(with("/box/0/high", 1.3)), "/box/0/high");  // effectiveness must be <= 1
  EXPECT_EQ(falsify_error(with("/box/0/high", 0.1)), "/box/0/high");  // below low
  EXPECT_EQ(falsify_error(with("/box/1/low", 0)), "/box/1/low");      // log scale
  EXPECT_EQ(falsify_error(with("/box/0", {{"path", "/faults/0/actuator"}, {"low", 0}, {"high", 1}})), "/box/0");  // 0.5 is no index
  EXPECT_EQ(falsify_error(with("/box", json::array())), "/box");
  EXPECT_EQ(falsify_error(with("/metric", "worst")), "/metric");
  EXPECT_EQ(falsify_error(with("/algorithm", "LN_BOBYQA")), "/algorithm");  // local
  EXPECT_EQ(falsify_error(with("/algorithm", "G_MLSL_LDS")), "/local_algorithm");
  EXPECT_EQ(falsify_error(with("/max_evaluations", 0)), "/max_evaluations");
  EXPECT_EQ(falsify_error(with("/scenario/faults/0/effectiveness", -1)), "/scenario/faults/0/effectiveness");
  EXPECT_EQ(falsify_error(with("/scenario_file", "x.json")), "/scenario_file");
  json mlsl = with("/algorithm", "G_MLSL_LDS");
  mlsl["local_algorithm"] = "LN_BOBYQA";
  EXPECT_NO_THROW(falsify_from_json(mlsl));
}

// Keys with "~" or "/" are named by RFC 6901 pointers.
TEST(TuneSpec, UnknownKeysAreEscapedInThePath) {
  json doc = small_tune();
  doc["parameters"][0]["a/b"] = 1;
  EXPECT_EQ(tune_error(doc), "/parameters/0/a~1b");
  doc = small_tune();
  doc["objective"]["x~y"] = 1;
  EXPECT_EQ(tune_error(doc), "/objective/x~0y");
  doc = small_tune();
  doc["campaign"]["dispersions"][0]["a/b"] = 1;
  EXPECT_EQ(tune_error(doc), "/campaign/dispersions/0/a~1b");
}

TEST(FalsifySpec, UnknownKeysAreEscapedInThePath) {
  json doc = small_falsify();
  doc["box"][0]["a/b"] = 1;
  EXPECT_EQ(falsify_error(doc), "/box/0/a~1b");
  doc = small_falsify();
  doc["~"] = 1;
  EXPECT_EQ(falsify_error(doc), "/~0");
}

// `doc` with null at `pointer` is a type error there ("..., got null").
template <class Parse>
void expect_null_refused(json doc, const std::string& pointer, Parse parse) {
  doc[json::json_pointer(pointer)] = nullptr;
  try {
    parse(doc);
    ADD_FAILURE() << "null accepted at " << pointer;
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), pointer);
    EXPECT_NE(e.message().find(", got null"), std::string::npos) << e.what();
  }
}

// null is a type error but where docs/optimizer.md gives it a meaning:
// local_algorithm (none) and an aggregate's alpha (none, for mean and max).
TEST(TuneSpec, NullIsATypeErrorExceptWhereDocumented) {
  for (const char* pointer : {"/train_samples", "/controller", "/parameters/0/scale", "/parameters/1/initial",
                              "/objective/divergence_penalty", "/algorithm", "/max_evaluations", "/campaign/seed"})
    expect_null_refused(small_tune(), pointer, tune_from_json);
  json cvar = small_tune();
  cvar["objective"]["alpha"] = nullptr;
  EXPECT_EQ(tune_error(cvar), "/objective/alpha");  // cvar requires one
  json mean = small_tune();
  mean["local_algorithm"] = nullptr;
  mean["objective"] = {{"metric", "iae"}, {"aggregate", "mean"}, {"alpha", nullptr}};
  EXPECT_NO_THROW(tune_from_json(mean));
}

TEST(FalsifySpec, NullIsATypeErrorExceptWhereDocumented) {
  for (const char* pointer : {"/metric", "/random_seed", "/threads", "/box/0/low", "/box/1/scale", "/scenario"})
    expect_null_refused(small_falsify(), pointer, falsify_from_json);
  json none = small_falsify();
  none["local_algorithm"] = nullptr;
  EXPECT_NO_THROW(falsify_from_json(none));
}

TEST(Examples, EveryTuneAndFalsifyExampleParses) {
  int tune = 0, robust = 0, pareto = 0, falsify = 0;
  for (const char* folder : {"tune", "falsify"}) {
    for (const auto& entry : std::filesystem::directory_iterator(std::string(FTCLAB_EXAMPLES_DIR) + "/" + folder)) {
      if (entry.path().extension() != ".json") continue;
      SCOPED_TRACE(entry.path().string());
      if (std::string(folder) == "tune") {
        const TuneSpec s = tune_from_json(load_tune_document(entry.path().string()));
        EXPECT_EQ(s.train_samples, 64);
        tune += s.robust || s.multi_objective() ? 0 : 1;
        robust += s.robust ? 1 : 0;
        pareto += s.multi_objective() ? 1 : 0;
      } else {
        falsify_from_json(load_falsify_document(entry.path().string()));
        ++falsify;
      }
    }
  }
  EXPECT_EQ(tune, 3);  // aftc, ntsmc and ctc on the same budget
  EXPECT_EQ(robust, 1);  // aftc with adversarial rounds at the same evaluation budget
  EXPECT_EQ(pareto, 1);  // aftc: tracking error against control energy
  EXPECT_GE(falsify, 1);
}

}  // namespace
}  // namespace ftclab

namespace ftclab {
namespace {

// Editors find a document's schema by its "$schema" key; every parser ignores it.
TEST(Documents, ASchemaKeyIsIgnored) {
  json t = small_tune();
  t["$schema"] = "../build/schemas/tune.json";
  t["campaign"]["$schema"] = "../build/schemas/campaign.json";
  t["campaign"]["scenario"]["$schema"] = "../build/schemas/scenario.json";
  EXPECT_FALSE(tune_to_json(tune_from_json(t)).contains("$schema"));
  json f = small_falsify();
  f["$schema"] = "x";
  EXPECT_NO_THROW(falsify_from_json(f));
  json bad = small_tune();
  bad["$schemas"] = "x";  // only that key
  EXPECT_THROW(tune_from_json(bad), SpecError);
}

}  // namespace
}  // namespace ftclab
