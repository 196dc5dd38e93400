// Hostile input against a real server on loopback: request bodies with
// numbers beyond a double, duplicate keys, invalid UTF-8 and deep nesting
// are 400 with the JSON Pointer of the place; specs whose worst case
// exceeds the work limits are refused at /validate and at submission with
// the pointer of the field that breaks them.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/util/json_parse.hpp"
#include "montecarlo_fixtures.hpp"
#include "server_fixtures.hpp"

namespace ftclab::testing {
namespace {

struct Answer {
  int status = 0;
  json error;  // {"code", "message", "path"}
};

class Input : public ::testing::Test {
 protected:
  TempDir dir;
  std::unique_ptr<RunningServer> srv;
  std::unique_ptr<httplib::Client> c;
  std::string last_message;  // of the last refusal, for failure reports

  void start(server::ServerOptions o) {
    srv = std::make_unique<RunningServer>(std::move(o));
    c = srv->client();
  }
  void start() { start(options_for(dir)); }
  void TearDown() override {
    c.reset();
    if (srv) srv->stop();
  }

  // `body` posted to `route` as it is (bytes, not a json value).
  Answer post(const std::string& route, const std::string& body) {
    auto r = c->Post(route.c_str(), body, "application/json");
    if (!r) {
      ADD_FAILURE() << "no response to " << body.substr(0, 200);
      return {};
    }
    EXPECT_TRUE(is_valid_utf8(r->body)) << r->body;
    const json j = json::parse(r->body, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << r->body;
    return {r->status, j.is_object() ? j.value("error", json::object()) : json::object()};
  }

  // Refused with 400 both at /validate and at submission; the error's path.
  std::string refused(const std::string& body, const std::string& code) {
    std::string path = "<none>";
    for (const char* route : {"/api/v1/validate", "/api/v1/jobs"}) {
      const Answer a = post(route, body);
      EXPECT_EQ(a.status, 400) << route << " " << body.substr(0, 300);
      EXPECT_EQ(a.error.value("code", ""), code) << a.error.dump();
      const std::string message = a.error.value("message", "");
      EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
      path = a.error.value("path", "<none>");
      last_message = message;
    }
    return path;
  }

  std::string refused_spec(const std::string& kind, const json& spec) {
    return refused(json{{"kind", kind}, {"spec", spec}}.dump(), "invalid_spec");
  }

  int validate_status(const json& body) {
    const Answer a = post("/api/v1/validate", body.dump());
    if (a.status != 200) last_message = a.error.dump();
    return a.status;
  }

  long long stored_jobs() {
    auto r = c->Get("/api/v1/jobs");
    return r ? json::parse(r->body).value("total", -1LL) : -1;
  }
};

const std::string k400Digits(400, '9');

TEST_F(Input, NumbersBeyondADoubleAre400AtTheNumber) {
  start();
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {"simulation": {"dt": 1e999}}})", "invalid_json"), "/spec/simulation/dt");
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {"simulation": {"duration": 2, "dt": -1e999}}})", "invalid_json"),
            "/spec/simulation/dt");
  EXPECT_EQ(refused(R"({"kind": "montecarlo", "spec": {"samples": )" + k400Digits + "}}", "invalid_json"), "/spec/samples");
  EXPECT_EQ(refused(R"({"kind": "montecarlo", "spec": {"dispersions": [{"path": "/simulation/dt", "low": -)" + k400Digits +
                        "}]}}",
                    "invalid_json"),
            "/spec/dispersions/0/low");
  const Answer a = post("/api/v1/validate", R"({"kind": "simulate", "spec": {"simulation": {"dt": 1e999}}})");
  EXPECT_EQ(a.error.value("message", ""), "number out of range of a double: 1e999 (in the body)");
  EXPECT_EQ(stored_jobs(), 0);
}

TEST_F(Input, DuplicateKeysAre400AtTheKey) {
  start();
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {"simulation": {"dt": 0.001, "dt": 0.002}}})", "invalid_json"),
            "/spec/simulation/dt");
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {"faults": [{"actuator": 0}, {"actuator": 1, "start": 2, "actuator": 0}]}})",
                    "invalid_json"),
            "/spec/faults/1/actuator");
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {}, "kind": "montecarlo"})", "invalid_json"), "/kind");
  EXPECT_EQ(refused(R"({"kind": "montecarlo", "spec": {"dispersions": [{"path": "/faults/0/start", "path": "/simulation/dt"}]}})",
                    "invalid_json"),
            "/spec/dispersions/0/path");
  const Answer a = post("/api/v1/jobs", R"({"kind": "simulate", "spec": {"simulation": {"dt": 0.001, "dt": 0.002}}})");
  EXPECT_EQ(a.error.value("message", ""), "duplicate key \"dt\" (in the body)");
  EXPECT_EQ(stored_jobs(), 0);
}

// An unknown key of the request document is named by a JSON Pointer:
// "~" and "/" escaped (found by tests/fuzz/fuzz_http).
TEST_F(Input, UnknownRequestKeysAreEscapedInThePath) {
  start();
  EXPECT_EQ(refused(R"({"ki~d": "simulate", "spec": {}})", "invalid_request"), "/ki~0d");
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {}, "a/b": 1})", "invalid_request"), "/a~1b");
}

// The request document is read like every other: null is a type error.
TEST_F(Input, RequestFieldsAreTypedReads) {
  start();
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {}, "name": null})", "invalid_request"), "/name");
  EXPECT_EQ(refused(R"({"kind": null, "spec": {}})", "invalid_request"), "/kind");
  EXPECT_EQ(refused(R"({"kind": "simulat", "spec": {}})", "invalid_request"), "/kind");
  EXPECT_EQ(refused(R"({"kind": "simulate"})", "invalid_request"), "/spec");
  EXPECT_EQ(stored_jobs(), 0);
}

TEST_F(Input, InvalidUtf8Is400AtTheInnermostContainer) {
  start();
  EXPECT_EQ(refused("{\"kind\": \"simulate\", \"spec\": {}, \"name\": \"run \xff\"}", "invalid_json"), "");
  EXPECT_EQ(refused("{\"kind\": \"simulate\", \"spec\": {\"faults\": [{\"kind\": \"st\xc0\xaep\"}]}}", "invalid_json"),
            "/spec/faults/0");
  EXPECT_EQ(refused("{\"kind\": \"simulate\", \"spec\": {\"\xed\xa0\x80\": 1}}", "invalid_json"), "/spec");
  const Answer a = post("/api/v1/jobs", "{\"kind\": \"simulate\", \"spec\": {}, \"name\": \"\xfe\"}");
  const std::string message = a.error.value("message", "");
  EXPECT_NE(message.find("ill-formed UTF-8"), std::string::npos) << message;
  EXPECT_NE(message.find("at byte 43"), std::string::npos) << message;
  EXPECT_NE(message.find("\\xFE"), std::string::npos) << message;  // what was read, escaped
  // A syntax error inside the spec, and after the document.
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {"simulation": {"dt": 0.001,}}})", "invalid_json"), "/spec/simulation");
  EXPECT_EQ(refused(R"({"kind": "simulate", "spec": {}} {})", "invalid_json"), "");
  auto health = c->Get("/api/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(stored_jobs(), 0);
}

TEST_F(Input, DeepNestingIs400AtTheContainerTooDeep) {
  server::ServerOptions o = options_for(dir);
  o.limits.max_json_depth = 10;
  start(o);
  std::string body = R"({"kind": "simulate", "spec": )";
  for (int i = 0; i < 20; ++i) body += R"({"a": )";
  body += "1" + std::string(20, '}') + "}";
  // The body is level 1, the spec 2: the 11th level is the spec's 9th "a".
  std::string at = "/spec";
  for (int i = 0; i < 9; ++i) at += "/a";
  EXPECT_EQ(refused(body, "invalid_json"), at);
  EXPECT_EQ(post("/api/v1/validate", body).error.value("message", ""), "nests deeper than 10 levels (in the body)");
  EXPECT_EQ(refused(std::string(100000, '[') + std::string(100000, ']'), "invalid_json"), "/0/0/0/0/0/0/0/0/0/0");
  EXPECT_EQ(validate_status({{"kind", "simulate"}, {"spec", {{"faults", {{{"actuator", 0}}}}}}}), 200) << last_message;  // 4 levels
}

// ---- work limits at the worst corner ------------------------------------------

json six_second_scenario() {
  json s = short_scenario();
  s["simulation"] = {{"duration", 6.0}, {"dt", 0.001}};
  s["evaluation"] = {{"settle_time", 1.0}};
  return s;
}

json falsify_on_dt(double low, double high, const json& scenario) {
  return {{"scenario", scenario},
          {"box", {{{"path", "/simulation/dt"}, {"low", low}, {"high", high}}}},
          {"metric", "max_error_after_settle"},
          {"algorithm", "GN_DIRECT_L"},
          {"max_evaluations", 15}};
}

// A tune of one gain over `duration`-second runs at dt 1 ms.
json tune_spec(long long evaluations, long long train, long long validation, double duration = 2.0) {
  json scenario = short_scenario();
  scenario["simulation"]["duration"] = duration;
  return {{"campaign",
           {{"scenario", scenario},
            {"dispersions", {{{"path", "/faults/0/effectiveness"}, {"distribution", "uniform"}, {"low", 0.3}, {"high", 1.0}}}}}},
          {"controller", "aftc"},
          {"parameters", {{{"name", "k1"}, {"low", 0.01}, {"high", 5}, {"scale", "log"}}}},
          {"objective", {{"metric", "max_error_after_settle"}, {"aggregate", "mean"}}},
          {"algorithm", "LN_BOBYQA"},
          {"max_evaluations", evaluations},
          {"train_samples", train},
          {"validation_samples", validation}};
}

TEST_F(Input, FalsifyBoxesOnTheTimeStepAreCheckedAtTheirCorner) {
  if (!server::kind_available(server::JobKind::falsify)) GTEST_SKIP() << "built without the optimizer";
  server::ServerOptions o = options_for(dir);
  o.limits.max_steps = 20000;
  start(o);
  // 6 s at dt 1e-5 is 600,000 steps per simulation.
  EXPECT_EQ(refused_spec("falsify", falsify_on_dt(1e-5, 3e-5, six_second_scenario())), "/spec/box/0/low") << last_message;
  // Within the limit at its finest step (6 s / 5e-4 = 12,000): accepted.
  EXPECT_EQ(validate_status({{"kind", "falsify"}, {"spec", falsify_on_dt(5e-4, 1e-3, six_second_scenario())}}), 200) << last_message;
  // A box on the duration, at its high end.
  json longer = falsify_on_dt(1e-3, 2e-3, six_second_scenario());
  longer["box"].push_back({{"path", "/simulation/duration"}, {"low", 5}, {"high", 21}});
  EXPECT_EQ(refused_spec("falsify", longer), "/spec/box/1/high") << last_message;
  EXPECT_EQ(stored_jobs(), 0);
}

TEST_F(Input, FalsifyBoxOfMicrosecondStepsOnALongRunIsRefused) {
  if (!server::kind_available(server::JobKind::falsify)) GTEST_SKIP() << "built without the optimizer";
  start();  // default limits: 2e7 steps per simulation
  json s = six_second_scenario();
  s["simulation"] = {{"duration", 600.0}, {"dt", 0.001}};
  EXPECT_EQ(refused_spec("falsify", falsify_on_dt(1e-6, 3e-6, s)), "/spec/box/0/low") << last_message;
  const Answer a = post("/api/v1/validate", json{{"kind", "falsify"}, {"spec", falsify_on_dt(1e-6, 3e-6, s)}}.dump());
  EXPECT_EQ(a.error.value("message", ""),
            "a simulation can reach duration / dt = 600 / 1e-06 = 600000000 steps, this service takes at most "
            "20000000 per simulation");
}

TEST_F(Input, TotalWorkOfACampaignIsLimited) {
  start();
  // 1e6 samples x 3 controllers x 2e7 steps: every factor within its own limit.
  json campaign = {{"scenario", short_scenario()}, {"controllers", {"aftc", "ntsmc", "ctc"}}, {"samples", 1'000'000}};
  campaign["scenario"]["simulation"] = {{"duration", 20000.0}, {"dt", 0.001}};
  EXPECT_EQ(refused_spec("montecarlo", campaign), "/spec/samples") << last_message;
  const Answer a = post("/api/v1/validate", json{{"kind", "montecarlo"}, {"spec", campaign}}.dump());
  EXPECT_EQ(a.error.value("message", ""),
            "the job can run 1000000 samples x 3 controllers = 3000000 simulations of up to 20000000 steps (at "
            "/scenario/simulation/duration) of 1 reference steps each = 60000000000000 reference steps, this service "
            "takes at most 20000000000 per job (docs/server.md, \"Cost of work\")");
  // A dispersion of dt reaching 1e-6 on 20 s: 2e7 steps per simulation, 1000 samples x 2 = 4e10 steps.
  // (dt must divide the duration: only a choice can disperse it.)
  json fine = short_campaign(1000);
  fine["scenario"]["simulation"] = {{"duration", 20.0}, {"dt", 0.001}};
  fine["dispersions"].push_back({{"path", "/simulation/dt"}, {"distribution", "choice"}, {"values", {1e-3, 1e-6}}});
  EXPECT_EQ(refused_spec("montecarlo", fine), "/spec/samples") << last_message;
  fine["samples"] = 500;  // exactly 2e10
  EXPECT_EQ(validate_status({{"kind", "montecarlo"}, {"spec", fine}}), 200) << last_message;
  EXPECT_EQ(stored_jobs(), 0);
}

// A step costs what its robot, its faults and its controllers make it cost
// (server/step_cost.hpp): the same steps that a 2-link campaign may run are
// refused on 20 links, and fault events add to it.
TEST_F(Input, TotalWorkCountsWhatAStepCosts) {
  start();
  // 5e5 samples x 2 controllers x 2e4 steps = 2e10 reference steps on the paper's robot: the limit, exactly.
  json campaign = {{"scenario", short_scenario()}, {"controllers", {"aftc", "ctc"}}, {"samples", 500'000}};
  campaign["scenario"]["simulation"] = {{"duration", 20.0}, {"dt", 0.001}};
  ASSERT_EQ(validate_status({{"kind", "montecarlo"}, {"spec", campaign}}), 200) << last_message;
  // 20 links: 0.58 x 20 + 0.0104 x 20^3 = 94.8 us per step, / 0.84 = 112.86 reference steps.
  json links = json::array();
  for (int i = 0; i < 20; ++i) links.push_back(json::object());
  json long_chain = campaign;
  long_chain["scenario"]["robot"] = {{"links", links}};
  EXPECT_EQ(refused_spec("montecarlo", long_chain), "/spec/samples") << last_message;
  EXPECT_NE(last_message.find("of 112.9 reference steps each"), std::string::npos) << last_message;
  long_chain["samples"] = 500'000 / 113;  // within the limit again
  EXPECT_EQ(validate_status({{"kind", "montecarlo"}, {"spec", long_chain}}), 200) << last_message;
  // 1000 fault events add 0.99 us per step (the first 10 are free): 1.83 / 0.84 = 2.179 reference steps.
  json faulty = campaign;
  faulty["scenario"]["faults"] = json::array();
  for (int k = 0; k < 1000; ++k)
    faulty["scenario"]["faults"].push_back({{"actuator", k % 2}, {"start", 1 + k * 0.01}, {"effectiveness", 0.5}});
  EXPECT_EQ(refused_spec("montecarlo", faulty), "/spec/samples") << last_message;
  EXPECT_NE(last_message.find("of 2.179 reference steps each"), std::string::npos) << last_message;
  EXPECT_EQ(stored_jobs(), 0);
}

// A spec is stored and returned with its defaults written out, which can be
// several times the body: its size is bounded too.
TEST_F(Input, TheStoredSpecIsBounded) {
  server::ServerOptions o = options_for(dir);
  o.limits.max_spec_bytes = 30'000;
  start(o);
  json s = short_scenario();
  s["faults"] = json::array();
  for (int k = 0; k < 400; ++k) s["faults"].push_back({{"actuator", k % 2}, {"start", 1}});
  const std::size_t body = json{{"kind", "simulate"}, {"spec", s}}.dump().size();
  ASSERT_LT(body, o.limits.max_spec_bytes);  // the body itself is within the bound
  EXPECT_EQ(refused_spec("simulate", s), "/spec") << last_message;
  EXPECT_NE(last_message.find("this service stores at most 30000"), std::string::npos) << last_message;
  s["faults"] = json::array({{{"actuator", 0}, {"start", 1}}});
  EXPECT_EQ(validate_status({{"kind", "simulate"}, {"spec", s}}), 200) << last_message;
  EXPECT_EQ(stored_jobs(), 0);
}

// A campaign keeps every finished sample for its statistics: 1e6 samples of
// 600 dispersions need about 4.8 GiB, refused at the default 4 GiB.
TEST_F(Input, TheMemoryOfAJobIsLimited) {
  start();
  json campaign = {{"scenario", short_scenario()}, {"controllers", {"ctc"}}, {"samples", 1'000'000}};
  campaign["scenario"]["simulation"] = {{"duration", 0.01}, {"dt", 0.001}};
  campaign["scenario"]["evaluation"] = {{"settle_time", 0.005}};
  campaign["scenario"]["faults"] = json::array();
  campaign["dispersions"] = json::array();
  for (int k = 0; k < 300; ++k) {
    campaign["scenario"]["faults"].push_back({{"actuator", k % 2}, {"start", 1}});
    const std::string fault = "/faults/" + std::to_string(k);
    campaign["dispersions"].push_back(
        {{"path", fault + "/effectiveness"}, {"distribution", "uniform"}, {"low", 0.2}, {"high", 1.0}});
    campaign["dispersions"].push_back({{"path", fault + "/start"}, {"distribution", "uniform"}, {"low", 0.5}, {"high", 1.0}});
  }
  EXPECT_EQ(refused_spec("montecarlo", campaign), "/spec/samples") << last_message;
  EXPECT_NE(last_message.find("this service takes at most 4 GiB per job (--max-job-memory)"), std::string::npos)
      << last_message;
  campaign["samples"] = 500'000;  // about 2.4 GiB
  EXPECT_EQ(validate_status({{"kind", "montecarlo"}, {"spec", campaign}}), 200) << last_message;
  EXPECT_EQ(stored_jobs(), 0);
}

// A search keeps every evaluation: 1e5 of them take about 100 MiB.
TEST_F(Input, TheMemoryOfASearchIsLimited) {
  if (!server::kind_available(server::JobKind::tune)) GTEST_SKIP() << "built without the optimizer";
  server::ServerOptions o = options_for(dir);
  o.limits.max_job_memory = 64 << 20;
  start(o);
  EXPECT_EQ(refused_spec("tune", tune_spec(100'000, 8, 16)), "/spec/max_evaluations") << last_message;
  EXPECT_NE(last_message.find("100000 evaluations kept"), std::string::npos) << last_message;
  EXPECT_EQ(validate_status({{"kind", "tune"}, {"spec", tune_spec(1000, 8, 16)}}), 200) << last_message;
  EXPECT_EQ(stored_jobs(), 0);
}

// A sobol design's bootstrap runs after the simulations, in the summary: its
// work is bounded at its own field.
TEST_F(Input, TheBootstrapOfASobolDesignIsBounded) {
  start();
  json campaign = short_campaign(0);
  campaign.erase("samples");
  // 1e5 resamples x 1e4 rows x 4 dispersions x 7 metrics x 2 contenders = 5.6e10 operations.
  campaign["sensitivity"] = {{"method", "sobol"}, {"base_samples", 10'000}, {"bootstrap", 100'000}};
  EXPECT_EQ(refused_spec("montecarlo", campaign), "/spec/sensitivity/bootstrap") << last_message;
  campaign["sensitivity"]["bootstrap"] = 20'000;  // 1.1e10
  EXPECT_EQ(validate_status({{"kind", "montecarlo"}, {"spec", campaign}}), 200) << last_message;
}

// A subset estimator's work is its worst case, max_levels x samples_per_level
// simulations per contender: the samples limit counts that.
TEST_F(Input, AnEstimatorIsLimitedByItsWorstCase) {
  server::ServerOptions o = options_for(dir);
  o.limits.max_samples = 10'000;
  start(o);
  json campaign = short_campaign(0);
  campaign.erase("samples");
  campaign["estimator"] = {{"method", "subset"}, {"samples_per_level", 1000}, {"max_levels", 20}};
  EXPECT_EQ(refused_spec("montecarlo", campaign), "/spec/estimator/samples_per_level") << last_message;
  EXPECT_NE(last_message.find("max_levels x samples_per_level"), std::string::npos) << last_message;
  campaign["estimator"]["max_levels"] = 10;
  EXPECT_EQ(validate_status({{"kind", "montecarlo"}, {"spec", campaign}}), 200) << last_message;
  campaign["estimator"] = {{"method", "importance"}, {"samples_per_stage", 1000}, {"max_stages", 9}, {"samples", 2000}};
  EXPECT_EQ(refused_spec("montecarlo", campaign), "/spec/estimator/samples_per_stage") << last_message;
  EXPECT_EQ(stored_jobs(), 0);
}

TEST_F(Input, CampaignStepsAreCheckedAtTheCornerOfTheDispersions) {
  server::ServerOptions o = options_for(dir);
  o.limits.max_steps = 1'000'000;
  start(o);
  // Nominal 2 s at 1 ms; the corner 3 s at 1 us is 3e6 steps.
  json dispersed = short_campaign(4);
  // (A continuous duration would break "a multiple of dt" in almost every draw: a choice.)
  dispersed["dispersions"].push_back({{"path", "/simulation/duration"}, {"distribution", "choice"}, {"values", {2, 3}}});
  dispersed["dispersions"].push_back({{"path", "/simulation/dt"}, {"distribution", "choice"}, {"values", {1e-3, 1e-6}}});
  EXPECT_EQ(refused_spec("montecarlo", dispersed), "/spec/dispersions/5/values/1") << last_message;  // dt lengthens it most
  dispersed["dispersions"][5]["values"][1] = 5e-6;  // 6e5 steps
  EXPECT_EQ(validate_status({{"kind", "montecarlo"}, {"spec", dispersed}}), 200) << last_message;
  dispersed["dispersions"][4]["values"][1] = 6;  // 1.2e6 steps
  EXPECT_EQ(refused_spec("montecarlo", dispersed), "/spec/dispersions/5/values/1") << last_message;
  dispersed["dispersions"][5] = {{"path", "/simulation/dt"}, {"distribution", "choice"}, {"values", {0.001, 0.0005}}};
  dispersed["dispersions"][4]["values"][1] = 600;  // 600 / 5e-4 = 1.2e6 steps: the duration moved more
  EXPECT_EQ(refused_spec("montecarlo", dispersed), "/spec/dispersions/4/values/1") << last_message;
}

TEST_F(Input, TotalWorkOfTuningIsLimited) {
  if (!server::kind_available(server::JobKind::tune)) GTEST_SKIP() << "built without the optimizer";
  start();
  // 1e5 evaluations x 1e6 training samples of 2000 steps: 2e14 steps.
  EXPECT_EQ(refused_spec("tune", tune_spec(100'000, 1'000'000, 1000)), "/spec/train_samples") << last_message;
  // (1e5 x 128 + 2 x 1000) x 2000 = 2.56e10 steps: the evaluations count most.
  EXPECT_EQ(refused_spec("tune", tune_spec(100'000, 128, 1000)), "/spec/max_evaluations") << last_message;
  EXPECT_EQ(validate_status({{"kind", "tune"}, {"spec", tune_spec(100'000, 64, 1000)}}), 200) << last_message;  // 1.28e10
  // (20 x 64 + 2 x 1e6) x 20,000 = 4e10 steps: the validation counts most.
  EXPECT_EQ(refused_spec("tune", tune_spec(20, 64, 1'000'000, 20.0)), "/spec/validation_samples") << last_message;
  EXPECT_EQ(validate_status({{"kind", "tune"}, {"spec", tune_spec(20, 64, 400'000, 20.0)}}), 200) << last_message;
  // A dispersion of dt inside the tune's campaign.
  json fine = tune_spec(20, 8, 16);
  fine["campaign"]["dispersions"].push_back({{"path", "/simulation/dt"}, {"distribution", "choice"}, {"values", {1e-3, 1e-7}}});
  EXPECT_EQ(refused_spec("tune", fine), "/spec/campaign/dispersions/1/values/1") << last_message;  // below min_dt
  fine["campaign"]["dispersions"][1]["values"][1] = 1e-6;  // 2e6 steps x (20 x 8 + 2 x 16) = 3.84e8
  EXPECT_EQ(validate_status({{"kind", "tune"}, {"spec", fine}}), 200) << last_message;
  fine["validation_samples"] = 10'000;  // 2e6 x 20,160 = 4.03e10
  EXPECT_EQ(refused_spec("tune", fine), "/spec/validation_samples") << last_message;
}

TEST_F(Input, TotalWorkOfFalsificationIsLimited) {
  if (!server::kind_available(server::JobKind::falsify)) GTEST_SKIP() << "built without the optimizer";
  server::ServerOptions o = options_for(dir);
  o.limits.max_total_steps = 1'000'000;
  start(o);
  // 15 evaluations, each one simulation and one random sample, at 6 s / 1e-4 = 60,000 steps: 1.8e6.
  EXPECT_EQ(refused_spec("falsify", falsify_on_dt(1e-4, 2e-4, six_second_scenario())), "/spec/max_evaluations") << last_message;
  json fewer = falsify_on_dt(1e-4, 2e-4, six_second_scenario());
  fewer["max_evaluations"] = 8;  // 960,000
  EXPECT_EQ(validate_status({{"kind", "falsify"}, {"spec", fewer}}), 200) << last_message;
  // One simulation's steps are a job's work too.
  json sim = six_second_scenario();
  sim["simulation"]["duration"] = 1001.0;
  EXPECT_EQ(refused_spec("simulate", sim), "/spec/simulation/duration") << last_message;
}

TEST_F(Input, TheHttpExamplesAreAccepted) {
  start();
  for (const char* name : {"simulate", "montecarlo", "long-campaign", "tune"}) {
    std::ifstream in(std::string(FTCLAB_EXAMPLES_DIR) + "/http/" + name + ".json");
    const json body = json::parse(in);
    if (!server::kind_available(server::parse_kind(body["kind"].get<std::string>()).value())) continue;
    EXPECT_EQ(validate_status(body), 200) << name;
  }
}

}  // namespace
}  // namespace ftclab::testing
