// Every route of the HTTP API, each error status and each limit, against a
// real server on loopback (an ephemeral port, run() on its own thread) with a
// real SQLite store in a temporary folder.
#include <arpa/inet.h>
#include <sqlite3.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/controllers/registry.hpp"
#include "core/sim/registry_document.hpp"
#include "core/scenario/scenario_schema.hpp"
#include "core/montecarlo/campaign_fields.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/montecarlo/sampling.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"
#include "montecarlo_fixtures.hpp"
#include "server_fixtures.hpp"

namespace ftclab::testing {
namespace {

// A request written byte for byte on a socket (no client-side path
// normalisation); returns the whole response text.
std::string raw_request(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return "";
  }
  std::size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

std::string raw_get(int port, const std::string& target) {
  return raw_request(port, "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
}

int status_of(const std::string& response) {
  return response.size() > 12 ? std::atoi(response.substr(9, 3).c_str()) : -1;
}

json error_of(const httplib::Result& r) {
  const json j = body_json(r);
  EXPECT_TRUE(j.contains("error")) << j.dump();
  EXPECT_TRUE(j["error"].contains("code") && j["error"].contains("message") && j["error"].contains("path")) << j.dump();
  return j.value("error", json::object());
}

json short_simulation() {
  json s = short_scenario();
  s["controller"] = {{"type", "ntsmc"}};
  return s;
}

long long submit(httplib::Client& c, const std::string& kind, const json& spec, const std::string& name = "") {
  int status = 0;
  json body = {{"kind", kind}, {"spec", spec}};
  if (!name.empty()) body["name"] = name;
  const json job = post_json(c, "/api/v1/jobs", body, &status);
  EXPECT_EQ(status, 201) << job.dump();
  return job.value("id", -1LL);
}

// A campaign long enough to be caught running (cancelled by the tests).
json long_campaign() { return short_campaign(20000); }

class Api : public ::testing::Test {
 protected:
  TempDir dir;
  std::unique_ptr<RunningServer> srv;
  std::unique_ptr<httplib::Client> c;

  void start(server::ServerOptions o) {
    srv = std::make_unique<RunningServer>(std::move(o));
    c = srv->client();
  }
  void start() { start(options_for(dir)); }
  void TearDown() override {
    c.reset();
    if (srv) srv->stop();
  }
  std::string path(long long id, const std::string& tail = "") { return "/api/v1/jobs/" + std::to_string(id) + tail; }
  json get(const std::string& p, int expect = 200) {
    auto r = c->Get(p.c_str());
    EXPECT_TRUE(r) << p;
    if (!r) return json();
    EXPECT_EQ(r->status, expect) << p << ": " << r->body.substr(0, 400);
    return body_json(r);
  }
  // Until the job runs and, when `with_progress`, has done some of its work
  // (a simulate job's one unit of work is done only at its end).
  void wait_running(long long id, bool with_progress = true) {
    for (int i = 0; i < 20000; ++i) {
      const json j = get(path(id));
      if (j["status"] == "running" && (!with_progress || j["progress"]["done"].get<long long>() > 0)) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ADD_FAILURE() << "job " << id << " never ran";
  }
};

TEST_F(Api, HealthAnswers) {
  start();
  const json h = get("/api/v1/health");
  EXPECT_EQ(h["status"], "ok");
  EXPECT_EQ(h["workers"], 1);
  EXPECT_TRUE(h["uptime_seconds"].is_number());
  EXPECT_TRUE(std::find(h["kinds"].begin(), h["kinds"].end(), "montecarlo") != h["kinds"].end());
}

// A second server on a port in use fails to bind instead of sharing the
// port's connections with the first (httplib's default sets SO_REUSEPORT).
TEST_F(Api, ASecondServerOnAPortInUseFailsToBind) {
  start();
  TempDir other;
  server::ServerOptions o = options_for(other);
  o.port = srv->port();
  try {
    server::Server second(std::move(o));
    ADD_FAILURE() << "a second server bound port " << srv->port();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("Address already in use"), std::string::npos) << e.what();
  }
  EXPECT_EQ(get("/api/v1/health")["status"], "ok");  // the first one still answers
}

TEST_F(Api, SimulateJobGivesTheCliDocument) {
  start();
  auto r = c->Post("/api/v1/jobs", json{{"kind", "simulate"}, {"spec", short_simulation()}, {"name", "one run"}}.dump(),
                   "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json job = json::parse(r->body);
  EXPECT_EQ(r->get_header_value("Location"), path(job["id"]));
  EXPECT_EQ(job["kind"], "simulate");
  EXPECT_EQ(job["name"], "one run");
  EXPECT_TRUE(job["status"] == "queued" || job["status"] == "running");
  EXPECT_EQ(job["progress"]["total"], 1);
  EXPECT_EQ(job["progress"]["unit"], "simulations");
  EXPECT_TRUE(job["created_at"].is_string());
  EXPECT_TRUE(job["error"].is_null());
  EXPECT_EQ(job["spec"], scenario_to_json(scenario_from_json(short_simulation())));  // normalised

  const json done = wait_finished(*c, job["id"]);
  EXPECT_EQ(done["status"], "succeeded");
  EXPECT_EQ(done["progress"]["done"], 1);
  EXPECT_EQ(done["progress"]["fraction"], 1.0);
  EXPECT_EQ(done["progress"]["eta_seconds"], 0.0);
  EXPECT_TRUE(done["started_at"].is_string());
  EXPECT_TRUE(done["finished_at"].is_string());
  EXPECT_EQ(done["attempts"], 1);
  EXPECT_TRUE(done["has_result"].get<bool>());
  EXPECT_FALSE(done["brief"].get<std::string>().empty());

  auto res = c->Get(path(job["id"], "/result").c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  // What `ftclab simulate` prints, byte for byte.
  const SimResult expected = simulate(scenario_from_json(short_simulation()));
  const json cli_document = simulate_result_json(expected.metrics);
  EXPECT_EQ(res->body, cli_document.dump(2) + "\n");
}

TEST_F(Api, MontecarloJobGivesTheCliSummaryAndRows) {
  start();
  const json doc = short_campaign(24);
  const long long id = submit(*c, "montecarlo", doc, "small campaign");
  const json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["progress"]["done"], 24);
  EXPECT_EQ(done["progress"]["total"], 24);
  EXPECT_EQ(done["progress"]["unit"], "samples");
  EXPECT_EQ(done["resumed_from"], 0);
  EXPECT_EQ(done["links"]["samples_csv"], path(id, "/samples.csv"));

  const CampaignResult expected = run_campaign(campaign_from_json(doc), with_threads(1));
  auto res = c->Get(path(id, "/result").c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  ASSERT_EQ(res->body.back(), '\n');
  const json summary = json::parse(res->body);
  EXPECT_EQ(without_run_facts(summary).dump(), without_run_facts(summary_json(expected)).dump());
  // The text is summary.json as `ftclab mc` writes it (dump(2) + newline).
  EXPECT_EQ(res->body, summary.dump(2) + "\n");

  auto csv = c->Get(path(id, "/samples.csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 200);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv; charset=utf-8");
  EXPECT_EQ(csv->body, samples_csv(expected));

  // Range is ignored: the whole document, 200 (cpp-httplib answered a Range
  // on the streamed CSV with no body at all; found by tests/fuzz/fuzz_http).
  for (const char* range : {"bytes=5-10,20-", "bytes=0-3", "bytes=-5", "bytes=999999-"}) {
    for (const char* route : {"/samples.csv", "/result"}) {
      auto r = c->Get(path(id, route).c_str(), httplib::Headers{{"Range", range}});
      ASSERT_TRUE(r) << route << " " << range;
      EXPECT_EQ(r->status, 200) << route << " " << range;
      EXPECT_EQ(r->get_header_value("Content-Type").rfind("multipart", 0), std::string::npos) << route << " " << range;
      auto whole = c->Get(path(id, route).c_str());
      ASSERT_TRUE(whole);
      EXPECT_EQ(r->body, whole->body) << route << " " << range;
    }
  }
}

// Contender objects over HTTP: validated at their paths under /spec, run with
// their own gains (the CLI's rows), and replayed by name.
TEST_F(Api, MontecarloJobTakesContenderObjects) {
  start();
  json doc = short_campaign(6);
  doc["controllers"] = {{{"name", "ctc_stiff"}, {"type", "ctc"}, {"gains", {{"kp", 2.0}}}},
                        {{"name", "ctc_soft"}, {"type", "ctc"}, {"gains", {{"kp", 0.2}}}}};
  int status = 0;
  json bad = doc;
  bad["controllers"][1]["gains"]["kp"] = -1;
  const json refused = post_json(*c, "/api/v1/validate", {{"kind", "montecarlo"}, {"spec", bad}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(refused["error"]["path"], "/spec/controllers/1/gains/kp");
  const json valid = post_json(*c, "/api/v1/validate", {{"kind", "montecarlo"}, {"spec", doc}}, &status);
  EXPECT_EQ(status, 200);
  EXPECT_EQ(valid["spec"]["controllers"][1]["gains"]["kv"], controller_description("ctc").find_gain("kv")->default_value);

  const long long id = submit(*c, "montecarlo", doc);
  const json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  const CampaignResult expected = run_campaign(campaign_from_json(doc), with_threads(1));
  const json summary = get(path(id, "/result"));
  EXPECT_EQ(without_run_facts(summary).dump(), without_run_facts(summary_json(expected)).dump());
  EXPECT_EQ(summary["paired"][0]["a"], "ctc_stiff");
  EXPECT_EQ(summary["paired"][0]["b"], "ctc_soft");
  auto csv = c->Get(path(id, "/samples.csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->body, samples_csv(expected));
  const json t = get(path(id, "/samples/2/trace?controller=ctc_soft"));
  EXPECT_EQ(t["controller"], "ctc_soft");
  EXPECT_EQ(t["metrics"], metrics_to_json(expected.samples[2].runs[1].metrics));
  get(path(id, "/samples/2/trace?controller=ctc"), 400);  // the type is no contender's name
}

// A sobol design is a montecarlo job like any other: its N (D + 2) samples
// are the progress total, and its summary (with "sobol") and rows are the CLI's.
TEST_F(Api, MontecarloJobRunsASobolDesign) {
  start();
  json doc = short_campaign(4);
  doc.erase("samples");
  doc["controllers"] = {"aftc"};
  doc["sensitivity"] = {{"method", "sobol"}, {"base_samples", 4}, {"bootstrap", 20}};  // 4 x (4 + 2) samples
  const long long id = submit(*c, "montecarlo", doc, "sobol design");
  const json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["progress"]["total"], 24);
  const CampaignResult expected = run_campaign(campaign_from_json(doc), with_threads(1));
  auto res = c->Get(path(id, "/result").c_str());
  ASSERT_TRUE(res);
  const json summary = json::parse(res->body);
  ASSERT_TRUE(summary.contains("sobol"));
  EXPECT_EQ(summary["sobol"]["aftc"]["max_error_after_settle"]["rows"], 4);
  EXPECT_EQ(without_run_facts(summary).dump(), without_run_facts(summary_json(expected)).dump());
  auto csv = c->Get(path(id, "/samples.csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->body, samples_csv(expected));
}

// A subset estimator: the result's reliability is the library's, its
// samples.csv holds every row of both controllers with its level, as `ftclab
// mc` writes it, the progress counts simulations per controller against the
// worst case, and the service does not replay its chains.
TEST_F(Api, MontecarloJobRunsASubsetEstimator) {
  start();
  json doc = short_campaign(4);
  doc.erase("samples");
  doc["estimator"] = {{"method", "subset"}, {"samples_per_level", 20}, {"max_levels", 3}};
  doc["limit_state"] = {{"metric", "max_error_after_settle"}, {"threshold", 0.5}};  // beyond level 0: chain steps
  const long long id = submit(*c, "montecarlo", doc, "subset estimator");
  const json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["progress"]["total"], 60);  // max_levels x samples_per_level
  const CampaignResult expected = run_campaign(campaign_from_json(doc), with_threads(1));
  EXPECT_EQ(done["progress"]["done"], expected.runs() / 2);  // simulations per controller
  auto res = c->Get(path(id, "/result").c_str());
  ASSERT_TRUE(res);
  const json summary = json::parse(res->body);
  ASSERT_TRUE(summary.contains("reliability"));
  EXPECT_EQ(summary["reliability"], summary_json(expected)["reliability"]);
  EXPECT_EQ(summary["reliability"]["aftc"]["method"], "subset");
  auto csv = c->Get(path(id, "/samples.csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->body, samples_csv(expected));
  EXPECT_NE(csv->body.find(",level,"), std::string::npos);
  EXPECT_GT(expected.reliability[0].rows.size(), 20u) << "rows beyond level 0";
  auto trace = c->Get(path(id, "/samples/0/trace").c_str());
  ASSERT_TRUE(trace);
  EXPECT_EQ(trace->status, 400) << trace->body;
}

TEST_F(Api, ValidateNormalisesAndRunsNothing) {
  start();
  int status = 0;
  json v = post_json(*c, "/api/v1/validate", {{"kind", "simulate"}, {"spec", json::object()}}, &status);
  EXPECT_EQ(status, 200);
  EXPECT_EQ(v["kind"], "simulate");
  EXPECT_EQ(v["spec"], scenario_to_json(Scenario{}));  // defaults filled in
  EXPECT_EQ(v["work"]["total"], 1);
  v = post_json(*c, "/api/v1/validate", {{"kind", "montecarlo"}, {"spec", {{"samples", 7}}}}, &status);
  EXPECT_EQ(status, 200);
  EXPECT_EQ(v["spec"]["samples"], 7);
  EXPECT_EQ(v["spec"]["sampler"], "random");
  EXPECT_EQ(v["work"], (json{{"total", 7}, {"unit", "samples"}}));
  v = post_json(*c, "/api/v1/validate", {{"kind", "simulate"}, {"spec", {{"faults", {{{"effectiveness", 1.3}}}}}}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(v["error"]["code"], "invalid_spec");
  EXPECT_EQ(v["error"]["path"], "/spec/faults/0/effectiveness");
  EXPECT_EQ(get("/api/v1/jobs")["total"], 0);
}

TEST_F(Api, BadRequestsAre400WithThePath) {
  start();
  const auto post = [&](const std::string& body) {
    auto r = c->Post("/api/v1/jobs", body, "application/json");
    EXPECT_TRUE(r);
    EXPECT_EQ(r ? r->status : 0, 400) << body;
    return error_of(r);
  };
  EXPECT_EQ(post("{not json")["code"], "invalid_json");
  EXPECT_EQ(post("")["code"], "invalid_json");
  EXPECT_EQ(post("[1, 2]")["code"], "invalid_request");
  EXPECT_EQ(post(R"({"spec": {}})")["path"], "/kind");
  EXPECT_EQ(post(R"({"kind": 3, "spec": {}})")["path"], "/kind");
  EXPECT_EQ(post(R"({"kind": "juggle", "spec": {}})")["path"], "/kind");
  EXPECT_EQ(post(R"({"kind": "simulate"})")["path"], "/spec");
  EXPECT_EQ(post(R"({"kind": "simulate", "spec": []})")["path"], "/spec");
  EXPECT_EQ(post(R"({"kind": "simulate", "spec": {}, "priority": 1})")["path"], "/priority");
  EXPECT_EQ(post(R"({"kind": "simulate", "spec": {}, "name": 5})")["path"], "/name");
  EXPECT_EQ(post(json{{"kind", "simulate"}, {"spec", json::object()}, {"name", std::string(201, 'n')}}.dump())["path"], "/name");
  EXPECT_EQ(post(R"({"kind": "simulate", "spec": {"simulation": {"dt": -1}}})")["path"], "/spec/simulation/dt");
  EXPECT_EQ(post(R"({"kind": "simulate", "spec": {"colour": "red"}})")["path"], "/spec/colour");
  json bad_low = short_campaign(4);
  bad_low["dispersions"][0]["low"] = -0.5;
  const json e = post(json{{"kind", "montecarlo"}, {"spec", bad_low}}.dump());
  EXPECT_EQ(e["code"], "invalid_spec");
  EXPECT_EQ(e["path"], "/spec/dispersions/0/low");
  json with_file = short_campaign(4);
  with_file.erase("scenario");
  with_file["scenario_file"] = "/etc/passwd";
  const json f = post(json{{"kind", "montecarlo"}, {"spec", with_file}}.dump());
  EXPECT_EQ(f["path"], "/spec/scenario_file");
  EXPECT_NE(f["message"].get<std::string>().find("refused over HTTP"), std::string::npos);
  EXPECT_EQ(get("/api/v1/jobs")["total"], 0);  // nothing stored
}

TEST_F(Api, LimitsAreCheckedAtValidation) {
  server::ServerOptions o = options_for(dir);
  o.limits.max_samples = 50;
  o.limits.max_steps = 5000;
  o.limits.min_dt = 1e-4;
  o.limits.max_links = 2;
  start(o);
  const auto refused = [&](const std::string& kind, const json& spec) {
    int status = 0;
    const json e = post_json(*c, "/api/v1/validate", {{"kind", kind}, {"spec", spec}}, &status);
    EXPECT_EQ(status, 400) << spec.dump();
    return e["error"].value("path", std::string("<none>"));
  };
  EXPECT_EQ(refused("montecarlo", short_campaign(51)), "/spec/samples");
  // A sobol design counts its base_samples x (4 varying dispersions + 2) samples.
  json sobol = short_campaign(4);
  sobol.erase("samples");
  sobol["sensitivity"] = {{"method", "sobol"}, {"base_samples", 9}};
  EXPECT_EQ(refused("montecarlo", sobol), "/spec/sensitivity/base_samples");
  json slow = short_simulation();
  slow["simulation"] = {{"duration", 6.0}, {"dt", 0.001}};
  EXPECT_EQ(refused("simulate", slow), "/spec/simulation/duration");
  slow["simulation"] = {{"duration", 2.0}, {"dt", 5e-5}};
  EXPECT_EQ(refused("simulate", slow), "/spec/simulation/dt");
  json campaign = short_campaign(4);
  campaign["dispersions"].push_back({{"path", "/simulation/dt"}, {"distribution", "choice"}, {"values", {0.001, 0.00005}}});
  EXPECT_EQ(refused("montecarlo", campaign), "/spec/dispersions/4/values/1");
  json three;
  std::ifstream(std::string(FTCLAB_EXAMPLES_DIR) + "/scenarios/three-link-degrading.json") >> three;
  EXPECT_EQ(refused("simulate", three), "/spec/robot/links");
  // At the limits: accepted.
  int status = 0;
  json ok = short_simulation();
  ok["simulation"] = {{"duration", 5.0}, {"dt", 0.001}};
  ok["evaluation"] = {{"settle_time", 1.0}};
  post_json(*c, "/api/v1/validate", {{"kind", "simulate"}, {"spec", ok}}, &status);
  EXPECT_EQ(status, 200);
  post_json(*c, "/api/v1/validate", {{"kind", "montecarlo"}, {"spec", short_campaign(50)}}, &status);
  EXPECT_EQ(status, 200);
  sobol["sensitivity"]["base_samples"] = 8;  // 48 samples
  post_json(*c, "/api/v1/validate", {{"kind", "montecarlo"}, {"spec", sobol}}, &status);
  EXPECT_EQ(status, 200);
}

TEST_F(Api, OversizedAndDeeplyNestedBodiesAreRefused) {
  start();
  std::string big = R"({"kind": "simulate", "spec": {}, "name": ")" + std::string((1 << 20) + 10, 'x') + "\"}";
  auto r = c->Post("/api/v1/jobs", big, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(error_of(r)["code"], "payload_too_large");
  r = c->Post("/api/v1/validate", big, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);

  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  r = c->Post("/api/v1/jobs", deep, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(error_of(r)["code"], "invalid_json");
  std::string nested_spec = R"({"kind": "simulate", "spec": )";
  for (int i = 0; i < 100; ++i) nested_spec += R"({"a": )";
  nested_spec += "1" + std::string(100, '}') + "}";
  r = c->Post("/api/v1/jobs", nested_spec, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  // Brackets inside strings do not count.
  r = c->Post("/api/v1/validate", json{{"kind", "simulate"}, {"spec", json::object()}, {"name", std::string(200, '[')}}.dump(),
              "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(get("/api/v1/health")["status"], "ok");  // still alive
}

// `curl -X POST URL` sends neither a body nor a Content-Length: answered at
// once, not after the read timeout.
TEST_F(Api, PostWithoutABodyIsAnsweredAtOnce) {
  start();
  const long long id = submit(*c, "montecarlo", long_campaign());
  // A server that waited for a body would answer 400 (the body could not be
  // read) after its read deadline: the status tells, not the time it took.
  const std::string resp = raw_request(srv->port(), "POST " + path(id, "/cancel") +
                                                        " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_TRUE(status_of(resp) == 200 || status_of(resp) == 202) << resp;
  const std::string none = raw_request(srv->port(), "POST /api/v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_of(none), 400) << none;
  EXPECT_NE(none.find("invalid_json"), std::string::npos);
  // A chunked body over the limit.
  std::string chunked = "POST /api/v1/validate HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                        "Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n";
  const std::string piece(64 * 1024, ' ');
  char size[16];
  std::snprintf(size, sizeof size, "%zx\r\n", piece.size());
  for (int i = 0; i < 20; ++i) chunked += size + piece + "\r\n";
  chunked += "0\r\n\r\n";
  const std::string big = raw_request(srv->port(), chunked);
  EXPECT_EQ(status_of(big), 413) << big.substr(0, 200);
  wait_finished(*c, id);
}

TEST_F(Api, QueueFullIs429) {
  server::ServerOptions o = options_for(dir);
  o.limits.max_queued = 2;
  start(o);
  const long long busy = submit(*c, "montecarlo", long_campaign());
  wait_running(busy);
  submit(*c, "simulate", short_simulation());
  submit(*c, "simulate", short_simulation());
  auto r = c->Post("/api/v1/jobs", json{{"kind", "simulate"}, {"spec", short_simulation()}}.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 429);
  EXPECT_EQ(error_of(r)["code"], "queue_full");
  EXPECT_EQ(get("/api/v1/jobs")["total"], 3);
  // Validation does not queue, so it is not limited.
  int status = 0;
  post_json(*c, "/api/v1/validate", {{"kind", "simulate"}, {"spec", short_simulation()}}, &status);
  EXPECT_EQ(status, 200);
  c->Post(path(busy, "/cancel").c_str());
}

TEST_F(Api, UnknownJobsAndRoutesAre404) {
  start();
  auto r = c->Get("/api/v1/jobs/12345");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(error_of(r)["code"], "job_not_found");
  for (const char* p : {"/api/v1/jobs/12345/result", "/api/v1/jobs/12345/samples.csv", "/api/v1/jobs/12345/history.csv",
                        "/api/v1/jobs/12345/samples/0/trace", "/api/v1/jobs/99999999999999999999999"}) {
    r = c->Get(p);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << p;
    error_of(r);
  }
  for (const char* p : {"/api/v1/jobs/12345/cancel", "/api/v1/jobs/12345/retry"}) {
    r = c->Post(p);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << p;
  }
  r = c->Delete("/api/v1/jobs/12345");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  r = c->Get("/api/v1/nope");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  error_of(r);
  r = c->Get("/api/v1/jobs/abc");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  r = c->Post("/api/v1/nope", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(error_of(r)["code"], "not_found");
  r = c->Put("/api/v1/jobs", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_GE(r->status, 400);
  error_of(r);
}

TEST_F(Api, ListFiltersPagesAndRefusesBadParameters) {
  start();
  std::vector<long long> ids;
  for (int i = 0; i < 3; ++i) ids.push_back(submit(*c, "simulate", short_simulation(), "sim" + std::to_string(i)));
  ids.push_back(submit(*c, "montecarlo", short_campaign(4), "mc"));
  for (long long id : ids) wait_finished(*c, id);
  json all = get("/api/v1/jobs");
  EXPECT_EQ(all["total"], 4);
  ASSERT_EQ(all["jobs"].size(), 4u);
  EXPECT_EQ(all["jobs"][0]["id"], ids.back());  // newest first
  EXPECT_FALSE(all["jobs"][0].contains("spec"));  // lists stay small
  EXPECT_TRUE(all["jobs"][0].contains("progress"));
  json sims = get("/api/v1/jobs?kind=simulate&limit=2");
  EXPECT_EQ(sims["total"], 3);
  ASSERT_EQ(sims["jobs"].size(), 2u);
  EXPECT_EQ(sims["jobs"][0]["id"], ids[2]);
  json page2 = get("/api/v1/jobs?kind=simulate&limit=2&offset=2");
  ASSERT_EQ(page2["jobs"].size(), 1u);
  EXPECT_EQ(page2["jobs"][0]["id"], ids[0]);
  EXPECT_EQ(get("/api/v1/jobs?status=succeeded")["total"], 4);
  EXPECT_EQ(get("/api/v1/jobs?status=running")["total"], 0);
  EXPECT_EQ(get("/api/v1/jobs?status=")["total"], 4);
  for (const char* p : {"/api/v1/jobs?status=done", "/api/v1/jobs?kind=x", "/api/v1/jobs?limit=0", "/api/v1/jobs?limit=1001",
                        "/api/v1/jobs?limit=ten", "/api/v1/jobs?offset=-1"}) {
    auto r = c->Get(p);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << p;
    EXPECT_EQ(error_of(r)["code"], "invalid_parameter") << p;
  }
}

TEST_F(Api, ConflictsAre409) {
  start();
  const long long busy = submit(*c, "montecarlo", long_campaign());
  const long long waiting = submit(*c, "simulate", short_simulation());
  wait_running(busy);
  for (long long id : {busy, waiting}) {
    auto r = c->Get(path(id, "/result").c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 409);
    EXPECT_EQ(error_of(r)["code"], "not_finished");
    r = c->Delete(path(id).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 409);
    r = c->Post(path(id, "/retry").c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 409);
    EXPECT_EQ(error_of(r)["code"], "not_retryable");
  }
  // Cancel the queued job: 200 at once; then it is finished: 409.
  auto r = c->Post(path(waiting, "/cancel").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body)["status"], "cancelled");
  r = c->Post(path(waiting, "/cancel").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);
  EXPECT_EQ(error_of(r)["code"], "already_finished");
  r = c->Get(path(waiting, "/result").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);
  EXPECT_EQ(error_of(r)["code"], "no_result");
  c->Post(path(busy, "/cancel").c_str());
  wait_finished(*c, busy);
  const long long done = submit(*c, "simulate", short_simulation());
  wait_finished(*c, done);
  r = c->Post(path(done, "/retry").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);
}

// A simulation of 2e7 steps (the most the service takes; a minute of CPU)
// stops when cancelled: the run checks the job's stop flag as it goes, not
// only when it ends.
TEST_F(Api, CancelStopsARunningSimulation) {
  start();
  json doc = short_simulation();
  doc["simulation"]["duration"] = 2e4;
  doc["simulation"]["record_every"] = 1000000;
  const long long id = submit(*c, "simulate", doc);
  wait_running(id, false);
  auto r = c->Post(path(id, "/cancel").c_str());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json cancelled = wait_finished(*c, id);
  EXPECT_EQ(cancelled["status"], "cancelled");
  EXPECT_EQ(c->Get(path(id, "/result").c_str())->status, 409);  // no_result: no metrics of a part of a run
}

TEST_F(Api, CancelARunningCampaignThenRetryItResumes) {
  start();
  const json doc = short_campaign(600);
  const long long id = submit(*c, "montecarlo", doc);
  wait_running(id);
  auto r = c->Post(path(id, "/cancel").c_str());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json requested = json::parse(r->body);
  EXPECT_TRUE(requested["status"] == "running" || requested["status"] == "cancelled");
  const json cancelled = wait_finished(*c, id);
  ASSERT_EQ(cancelled["status"], "cancelled");
  // The partial summary, as `ftclab mc` writes it on SIGINT, and its rows.
  const json partial = json::parse(c->Get(path(id, "/result").c_str())->body);
  EXPECT_TRUE(partial["partial"].get<bool>());
  EXPECT_EQ(partial["termination"], "interrupted");
  const long long ran = partial["samples_run"];
  EXPECT_GT(ran, 0);
  EXPECT_LT(ran, 600);
  EXPECT_EQ(cancelled["progress"]["done"], ran);
  const std::string rows = c->Get(path(id, "/samples.csv").c_str())->body;
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 1 + 2 * ran);

  r = c->Post(path(id, "/retry").c_str());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  // Queued again; a free worker may already have taken it when the answer is written.
  const json retried = json::parse(r->body);
  EXPECT_TRUE(retried["status"] == "queued" || retried["status"] == "running") << retried["status"];
  const json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded");
  EXPECT_EQ(done["attempts"], 2);
  EXPECT_EQ(done["resumed_from"], ran);  // only the missing samples ran
  const CampaignResult expected = run_campaign(campaign_from_json(doc), with_threads(2));
  const json summary = json::parse(c->Get(path(id, "/result").c_str())->body);
  EXPECT_EQ(without_run_facts(summary).dump(), without_run_facts(summary_json(expected)).dump());
  EXPECT_EQ(c->Get(path(id, "/samples.csv").c_str())->body, samples_csv(expected));
}

TEST_F(Api, DeleteRemovesAFinishedJobAndItsData) {
  start();
  const long long id = submit(*c, "montecarlo", short_campaign(4));
  wait_finished(*c, id);
  auto r = c->Delete(path(id).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body)["deleted"], id);
  get(path(id), 404);
  get(path(id, "/samples.csv"), 404);
  r = c->Delete(path(id).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(get("/api/v1/jobs")["total"], 0);
}

TEST_F(Api, TraceReplaysASampleColumnar) {
  start();
  const json doc = short_campaign(8);
  const long long id = submit(*c, "montecarlo", doc);
  wait_finished(*c, id);
  const json t = get(path(id, "/samples/3/trace?controller=ctc"));
  EXPECT_EQ(t["sample"], 3);
  EXPECT_EQ(t["controller"], "ctc");
  ASSERT_TRUE(t["columns"].is_array());
  EXPECT_EQ(t["columns"][0], "t");
  const std::size_t rows = t["data"]["t"].size();
  EXPECT_EQ(rows, 2000u / 10 + 1);  // t = 0, every 10 steps to the end
  for (const auto& col : t["columns"]) EXPECT_EQ(t["data"][col.get<std::string>()].size(), rows);
  // The replay's metrics are the campaign row's.
  CampaignSpec spec = campaign_from_json(doc);
  const Sampler sampler(spec.sampler, spec.seed, spec.samples, static_cast<int>(spec.dispersions.size()));
  spec.controllers = {Contender::plain("ctc")};
  const SampleOutcome s = run_sample(spec, sampler, 3);
  EXPECT_EQ(t["metrics"], metrics_to_json(s.runs[0].metrics));
  EXPECT_EQ(t["values"], sample_values_json(spec, s));

  EXPECT_EQ(get(path(id, "/samples/3/trace?controller=aftc&every=100"))["data"]["t"].size(), 2000u / 100 + 1);
  EXPECT_EQ(get(path(id, "/samples/3/trace"), 400)["error"]["code"], "invalid_parameter");  // two controllers
  get(path(id, "/samples/3/trace?controller=pid"), 400);
  get(path(id, "/samples/3/trace?controller=ntsmc"), 400);  // not in the campaign
  get(path(id, "/samples/3/trace?controller=ctc&every=0"), 400);
  get(path(id, "/samples/8/trace?controller=ctc"), 404);

  const long long sim = submit(*c, "simulate", short_simulation());
  wait_finished(*c, sim);
  const json st = get(path(sim, "/samples/0/trace"));
  EXPECT_EQ(st["controller"], "ntsmc");
  EXPECT_EQ(st["metrics"], metrics_to_json(simulate(scenario_from_json(short_simulation())).metrics));
  EXPECT_EQ(get(path(sim, "/samples/0/trace?controller=aftc"))["controller"], "aftc");
  get(path(sim, "/samples/1/trace"), 404);
  get(path(sim, "/samples.csv"), 404);
  get(path(sim, "/history.csv"), 404);
  get(path(id, "/history.csv"), 404);
}

TEST_F(Api, TraceLimits) {
  server::ServerOptions o = options_for(dir);
  o.limits.max_trace_rows = 100;
  start(o);
  const long long sim = submit(*c, "simulate", short_simulation());
  wait_finished(*c, sim);
  const json e = get(path(sim, "/samples/0/trace"), 400);  // 202 rows
  EXPECT_EQ(e["error"]["code"], "limit_exceeded");
  EXPECT_EQ(get(path(sim, "/samples/0/trace?every=50"))["data"]["t"].size(), 41u);
  const long long mc = submit(*c, "montecarlo", short_campaign(2));
  wait_finished(*c, mc);
  EXPECT_EQ(get(path(mc, "/samples/1/trace?controller=aftc"), 400)["error"]["code"], "limit_exceeded");
  srv->stop();
  o.limits.max_concurrent_replays = 0;  // every replay is one too many
  start(o);
  EXPECT_EQ(get(path(sim, "/samples/0/trace?every=50"), 429)["error"]["code"], "busy");
}

// A replayed trace is held and sent whole: its estimated memory is bounded
// like a job's (server/memory_estimate.hpp).
TEST_F(Api, TraceMemoryIsLimited) {
  server::ServerOptions o = options_for(dir);
  o.limits.max_job_memory = 5 << 20;  // 4 MiB a job, and 48 bytes a cell of 14 columns (ntsmc has no states)
  start(o);
  const long long sim = submit(*c, "simulate", short_simulation());
  wait_finished(*c, sim);
  const json e = get(path(sim, "/samples/0/trace?every=1"), 400);  // 2002 rows: 5.3 MiB
  EXPECT_EQ(e["error"]["code"], "limit_exceeded");
  EXPECT_NE(e["error"]["message"].get<std::string>().find("--max-job-memory"), std::string::npos) << e;
  EXPECT_EQ(get(path(sim, "/samples/0/trace?every=10"))["data"]["t"].size(), 201u);  // 4.1 MiB
}

TEST_F(Api, BearerTokenGuardsTheApi) {
  server::ServerOptions o = options_for(dir);
  o.token = "s3cret-token";
  const fs::path web = dir.path() / "web";
  fs::create_directories(web);
  std::ofstream(web / "index.html") << "<!doctype html><title>ftclab</title>";
  o.web_dir = web.string();
  start(o);
  auto r = c->Get("/api/v1/jobs");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(error_of(r)["code"], "unauthorized");
  EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer realm=\"ftclab\"");
  r = c->Post("/api/v1/jobs", json{{"kind", "simulate"}, {"spec", short_simulation()}}.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  for (const char* p : {"/api/v1/openapi.json", "/api/v1/jobs/1", "/api/v1/jobs/1/result"}) {
    r = c->Get(p);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 401) << p;
  }
  // Editors fetch a document's "$schema" without a token.
  for (const char* p : {"/api/v1/schemas", "/api/v1/schemas/scenario"}) {
    r = c->Get(p);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << p;
  }
  auto wrong = srv->client("s3cret-tokeN");
  r = wrong->Get("/api/v1/jobs");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  auto prefix = srv->client("s3cret");
  EXPECT_EQ(prefix->Get("/api/v1/jobs")->status, 401);
  httplib::Headers basic = {{"Authorization", "Basic czNjcmV0LXRva2Vu"}};
  EXPECT_EQ(c->Get("/api/v1/jobs", basic)->status, 401);
  auto right = srv->client("s3cret-token");
  r = right->Get("/api/v1/jobs");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(right->Post("/api/v1/jobs", json{{"kind", "simulate"}, {"spec", short_simulation()}}.dump(), "application/json")->status, 201);
  // Not guarded: liveness, metrics, the page.
  EXPECT_EQ(c->Get("/api/v1/health")->status, 200);
  EXPECT_EQ(c->Get("/metrics")->status, 200);
  EXPECT_EQ(c->Get("/")->status, 200);
}

TEST_F(Api, StaticFilesServeThePageAndNothingElse) {
  const fs::path web = dir.path() / "web";
  fs::create_directories(web / "assets");
  std::ofstream(web / "index.html") << "<!doctype html><title>ftclab</title>";
  std::ofstream(web / "assets" / "app.js") << "console.log(1);";
  std::ofstream(web / "assets" / "style.css") << "body{}";
  std::ofstream(web / "data.json") << "{}";
  std::ofstream(dir.path() / "secret.txt") << "top secret";
  fs::create_symlink(dir.path() / "secret.txt", web / "leak.txt");
  server::ServerOptions o = options_for(dir);
  o.web_dir = web.string();
  start(o);
  auto r = c->Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(r->body, "<!doctype html><title>ftclab</title>");
  EXPECT_EQ(c->Get("/index.html")->body, r->body);
  r = c->Get("/assets/app.js");
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(c->Get("/assets/style.css")->get_header_value("Content-Type"), "text/css; charset=utf-8");
  EXPECT_EQ(c->Get("/data.json")->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(c->Get("/missing.js")->status, 404);
  EXPECT_EQ(c->Get("/leak.txt")->status, 404);  // a symlink out of the folder
  // gzip when the client takes it, never Brotli (seconds per megabyte at cpp-httplib's quality).
  r = c->Get("/assets/app.js", httplib::Headers{{"Accept-Encoding", "br"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "");
  EXPECT_EQ(r->body, "console.log(1);");
  r = c->Get("/assets/app.js", httplib::Headers{{"Accept-Encoding", "br, gzip, deflate"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(r->body, "console.log(1);");
  r = c->Head("/assets/app.js");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);

  const int port = srv->port();
  for (const std::string& target : std::vector<std::string>{"/../secret.txt", "/assets/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E/secret.txt",
                                   "/assets/%2e%2e/%2e%2e/secret.txt", "/..%2fsecret.txt", "/%2e%2e%2fsecret.txt",
                                   "/assets/..%5c..%5csecret.txt", "/index.html%00.js"}) {
    const std::string resp = raw_get(port, target);
    EXPECT_TRUE(status_of(resp) == 400 || status_of(resp) == 404) << target << ": " << resp.substr(0, 80);
    EXPECT_EQ(resp.find("top secret"), std::string::npos) << target;
  }
  for (const std::string& target : std::vector<std::string>{(dir.path() / "secret.txt").string(), "//" + (dir.path() / "secret.txt").string(),
                                   "/" + (dir.path() / "secret.txt").string(), "http://127.0.0.1" + (dir.path() / "secret.txt").string()}) {
    const std::string resp = raw_get(port, target);
    EXPECT_NE(status_of(resp), 200) << target;
    EXPECT_EQ(resp.find("top secret"), std::string::npos) << target;
  }
  EXPECT_EQ(status_of(raw_get(port, "/assets/app.js")), 200);
}

TEST_F(Api, WithoutAWebFolderTheRootIsAJson404) {
  start();
  auto r = c->Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_NE(error_of(r)["message"].get<std::string>().find("--web"), std::string::npos);
}

TEST_F(Api, MetricsArePrometheusText) {
  start();
  const long long id = submit(*c, "montecarlo", short_campaign(6));
  wait_finished(*c, id);
  auto r = c->Get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  const std::string& m = r->body;
  EXPECT_NE(m.find("# TYPE ftclab_jobs gauge\n"), std::string::npos);
  EXPECT_NE(m.find("ftclab_jobs{state=\"succeeded\"} 1\n"), std::string::npos) << m;
  EXPECT_NE(m.find("ftclab_jobs{state=\"queued\"} 0\n"), std::string::npos);
  EXPECT_NE(m.find("# TYPE ftclab_simulations_total counter\n"), std::string::npos);
  EXPECT_NE(m.find("ftclab_simulations_total 12\n"), std::string::npos) << m;  // 6 samples x 2 controllers
  EXPECT_NE(m.find("ftclab_simulations_per_second "), std::string::npos);
  EXPECT_NE(m.find("ftclab_jobs_submitted_total 1\n"), std::string::npos);
  EXPECT_NE(m.find("ftclab_http_requests_total{code=\"201\"} 1\n"), std::string::npos) << m;
  // Every line is a comment or "name{labels} value".
  std::istringstream lines(m);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) continue;
    const auto space = line.rfind(' ');
    ASSERT_NE(space, std::string::npos) << line;
    EXPECT_EQ(line.rfind("ftclab_", 0), 0u) << line;
    EXPECT_NO_THROW((void)std::stod(line.substr(space + 1))) << line;
  }
}

TEST_F(Api, ControllersRouteServesTheRegistry) {
  start();
  const json doc = get("/api/v1/controllers");
  EXPECT_EQ(doc, registry_document());
  std::vector<std::string> names;
  for (const json& c : doc["controllers"]) names.push_back(c["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"aftc", "ntsmc", "ctc", "pd"}));
  const json& pd = doc["controllers"][3];
  EXPECT_EQ(pd["source"], "built-in");
  EXPECT_EQ(pd["gains"][0]["name"], "kp");
  EXPECT_EQ(pd["gains"][0]["kind"], "per_joint");
  EXPECT_EQ(doc["controllers"][0]["estimates"][2]["metric"], "effectiveness_estimate_final");
  EXPECT_EQ(doc["controllers"][0]["gains"][0]["high"], nullptr);  // k1 > 0, no upper end
  // The units the page labels with: every metric's, and each estimate's (tests/units_test.cpp checks them all).
  ASSERT_EQ(doc["metrics"].size(), metric_names().size());
  for (const json& m : doc["metrics"]) EXPECT_TRUE(m["unit"].is_string()) << m["name"];
  EXPECT_EQ(doc["metrics"][5]["name"], "max_torque");
  EXPECT_EQ(doc["metrics"][5]["unit"], "N m");
  EXPECT_EQ(doc["controllers"][0]["estimates"][1]["unit"], "N m");  // k_hat_final
}

TEST_F(Api, SchemaRoutesServeWhatTheCliPrints) {
  start();
  const json list = get("/api/v1/schemas");
  EXPECT_EQ(list["schemas"][0], (json{{"kind", "scenario"}, {"url", "/api/v1/schemas/scenario"}}));
  const json schema = get("/api/v1/schemas/scenario");
  EXPECT_EQ(schema, scenario_schema());
  EXPECT_EQ(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
  json names = json::array();
  for (const ControllerDescription* c : registered_controllers()) names.push_back(c->name);
  EXPECT_EQ(schema["properties"]["controller"]["properties"]["type"]["enum"], names);
  // Each numeric field's unit, an empty one stated.
  EXPECT_EQ(schema["properties"]["faults"]["items"]["properties"]["start"]["x-unit"], "s");
  EXPECT_EQ(schema["properties"]["plant"]["properties"]["link_mass_scale"]["x-unit"], "");
  EXPECT_EQ(get("/api/v1/schemas/campaign")["$defs"]["scenario"]["properties"]["robot"]["properties"]["base"]["properties"]
                ["inertia"]["x-unit"],
            "kg m²");
  const json missing = get("/api/v1/schemas/campaign-x", 404);
  EXPECT_NE(missing["error"]["message"].get<std::string>().find("the schemas are scenario"), std::string::npos);
  get("/api/v1/schemas/..%2Fetc", 404);
}

TEST_F(Api, OpenApiControllerEnumIsTheRegistry) {
  start();
  const json doc = get("/api/v1/openapi.json");
  json names = json::array();
  for (const ControllerDescription* c : registered_controllers()) names.push_back(c->name);
  EXPECT_EQ(doc["components"]["schemas"]["Controller"]["enum"], names);  // filled in from the registry
  bool found = false;
  for (const json& p : doc["paths"]["/api/v1/jobs/{id}/samples/{sample}/trace"]["parameters"])
    if (p.value("name", "") == "controller") {
      // A registered controller, or a contender object's name (any name of its pattern).
      EXPECT_EQ(p["schema"]["anyOf"][0]["$ref"], "#/components/schemas/Controller");
      EXPECT_EQ(p["schema"]["anyOf"][1]["pattern"], kContenderNamePattern);
      found = true;
    }
  EXPECT_TRUE(found);
}

TEST_F(Api, OpenApiDocumentIsInStepWithTheRoutes) {
  start();
  const json doc = get("/api/v1/openapi.json");
  EXPECT_EQ(doc["openapi"].get<std::string>().substr(0, 2), "3.");
  std::set<std::pair<std::string, std::string>> documented, served;
  for (const auto& [p, item] : doc["paths"].items())
    for (const auto& [method, op] : item.items()) {
      if (method == "parameters") continue;
      std::string m = method;
      std::transform(m.begin(), m.end(), m.begin(), ::toupper);
      documented.insert({m, p});
      EXPECT_TRUE(op.contains("responses")) << m << " " << p;
    }
  for (const server::RouteInfo& r : server::Server::routes()) served.insert({r.method, r.path});
  EXPECT_EQ(documented, served);
  // Each route answers (any status but "no such route").
  for (const auto& [method, p] : served) {
    const std::string target = std::regex_replace(p, std::regex("\\{[a-z]+\\}"), "1");
    httplib::Result r = method == "GET" ? c->Get(target.c_str())
                        : method == "POST" ? c->Post(target.c_str(), "{}", "application/json")
                                           : c->Delete(target.c_str());
    ASSERT_TRUE(r) << method << " " << target;
    if (r->status == 404 && !r->body.empty() && r->get_header_value("Content-Type") == "application/json") {
      EXPECT_EQ(json::parse(r->body)["error"]["message"].get<std::string>().find("no route"), std::string::npos)
          << method << " " << target;
    }
  }
  // Every $ref resolves.
  std::function<void(const json&)> refs = [&](const json& j) {
    if (j.is_object()) {
      if (auto it = j.find("$ref"); it != j.end()) {
        const std::string ref = *it;
        ASSERT_EQ(ref.rfind("#/", 0), 0u);
        EXPECT_NO_THROW((void)doc.at(json::json_pointer(ref.substr(1)))) << ref;
      }
      for (const auto& [k, v] : j.items()) refs(v);
    } else if (j.is_array()) {
      for (const auto& v : j) refs(v);
    }
  };
  refs(doc);
}

json small_tune(long long evaluations) {
  json t = json::parse(R"({
    "campaign": {
      "scenario": {
        "simulation": {"duration": 2.0, "dt": 0.002},
        "evaluation": {"settle_time": 1.0},
        "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.6}, {"actuator": 1, "start": 0.8, "effectiveness": 0.7}],
        "controller": {"type": "aftc", "gains": {"k1": 0.02, "lambda": 0.6}}
      },
      "seed": 3,
      "dispersions": [{"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0}]
    },
    "parameters": [
      {"name": "k1", "low": 0.01, "high": 5, "scale": "log"},
      {"name": "lambda", "low": 0.3, "high": 10, "scale": "log"}
    ],
    "objective": {"metric": "max_error_after_settle", "aggregate": "mean"},
    "algorithm": "LN_BOBYQA",
    "train_samples": 4,
    "validation_samples": 8
  })");
  t["max_evaluations"] = evaluations;
  if (evaluations > 1000) t["xtol_abs"] = 0;  // runs to its budget: until cancelled
  return t;
}

json small_falsify() {
  return json::parse(R"({
    "scenario": {"simulation": {"duration": 2.0, "dt": 0.002}, "evaluation": {"settle_time": 1.0},
                 "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.8}], "controller": {"type": "ctc"}},
    "box": [{"path": "/faults/0/effectiveness", "low": 0.1, "high": 1.0},
            {"path": "/disturbance/amplitude/1", "low": 0.0, "high": 0.5}],
    "metric": "max_error_after_settle",
    "algorithm": "GN_DIRECT_L",
    "max_evaluations": 15
  })");
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

TEST_F(Api, TuneAndFalsifyJobs) {
  if (!server::kind_available(server::JobKind::tune)) GTEST_SKIP() << "built without the optimizer";
  start();
  const long long tune = submit(*c, "tune", small_tune(12), "tune k1 and lambda");
  const long long falsify = submit(*c, "falsify", small_falsify());
  json done = wait_finished(*c, tune);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["progress"]["done"], 12);
  EXPECT_EQ(done["progress"]["total"], 12);
  EXPECT_EQ(done["progress"]["unit"], "evaluations");
  EXPECT_EQ(done["links"]["history_csv"], path(tune, "/history.csv"));
  json result = get(path(tune, "/result"));
  EXPECT_TRUE(result.contains("best") && result.contains("initial")) << result.dump().substr(0, 300);
  auto h = c->Get(path(tune, "/history.csv").c_str());
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  EXPECT_EQ(h->body.substr(0, h->body.find('\n')), "evaluation,k1,lambda,objective,success_rate,feasible,gradient_probe,seconds");
  EXPECT_EQ(lines(h->body), 13u);
  get(path(tune, "/samples.csv"), 404);
  get(path(tune, "/samples/0/trace"), 404);

  done = wait_finished(*c, falsify);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  result = get(path(falsify, "/result"));
  EXPECT_TRUE(result.dump().find("search_beat_sampling") != std::string::npos);
  EXPECT_EQ(lines(c->Get(path(falsify, "/history.csv").c_str())->body), 16u);
}

TEST_F(Api, TuneLimitsAndPaths) {
  if (!server::kind_available(server::JobKind::tune)) GTEST_SKIP() << "built without the optimizer";
  start();
  const auto refused = [&](const std::string& kind, const json& spec) {
    int status = 0;
    const json e = post_json(*c, "/api/v1/validate", {{"kind", kind}, {"spec", spec}}, &status);
    EXPECT_EQ(status, 400) << e.dump();
    return e["error"].value("path", std::string("<none>"));
  };
  EXPECT_EQ(refused("tune", small_tune(100001)), "/spec/max_evaluations");
  json many = small_tune(10);
  many["validation_samples"] = 2'000'000;
  EXPECT_EQ(refused("tune", many), "/spec/validation_samples");
  json with_file = small_tune(10);
  with_file["campaign"].erase("scenario");
  with_file["campaign"]["scenario_file"] = "/etc/passwd";
  EXPECT_EQ(refused("tune", with_file), "/spec/campaign/scenario_file");
  json f = small_falsify();
  f["max_evaluations"] = 100001;
  EXPECT_EQ(refused("falsify", f), "/spec/max_evaluations");
  int status = 0;
  const json v = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", small_tune(10)}}, &status);
  EXPECT_EQ(status, 200);
  EXPECT_EQ(v["work"], (json{{"total", 10}, {"unit", "evaluations"}}));
}

// Adversarial rounds over the API: progress counts every round's budget, the
// history has the round column, the result the rounds; their limits have paths.
TEST_F(Api, RobustTuneJobs) {
  if (!server::kind_available(server::JobKind::tune)) GTEST_SKIP() << "built without the optimizer";
  start();
  json spec = small_tune(4);
  spec["xtol_abs"] = 0;  // every round uses its budget
  spec["robust"] = {{"rounds", 1}, {"add_worst", 1}, {"falsify", {{"max_evaluations", 8}}}};
  int status = 0;
  const json v = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", spec}}, &status);
  EXPECT_EQ(status, 200) << v.dump();
  EXPECT_EQ(v["work"], (json{{"total", 8}, {"unit", "evaluations"}}));
  const long long id = submit(*c, "tune", spec);
  const json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["progress"]["total"], 8);
  EXPECT_EQ(done["progress"]["done"], 8);
  const json result = get(path(id, "/result"));
  ASSERT_EQ(result["robust"]["rounds"].size(), 2u) << result["robust"].dump();
  EXPECT_EQ(result["robust"]["rounds"][1]["train_cases"], 5);
  // Round 0: 4 evaluations of 4 samples; round 1: 4 of 4 samples and the added case; two searches; validation.
  EXPECT_EQ(result["simulations"], 4 * 4 + 4 * 5 + result["robust"]["worst_case_simulations"].get<long long>() + 2 * 8);
  const std::string h = c->Get(path(id, "/history.csv").c_str())->body;
  EXPECT_EQ(h.substr(0, h.find('\n')), "evaluation,round,k1,lambda,objective,success_rate,feasible,gradient_probe,seconds");
  EXPECT_EQ(lines(h), 9u);
  EXPECT_NE(h.find("\n7,1,"), std::string::npos);  // the last evaluation, in round 1

  json big = spec;
  big["robust"]["falsify"]["max_evaluations"] = 100001;
  const json e = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", big}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["error"]["path"], "/spec/robust/falsify/max_evaluations");
  json many = spec;
  many["robust"]["rounds"] = 100;
  many["max_evaluations"] = 50000;
  const json w = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", many}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_NE(w["error"]["message"].get<std::string>().find("rounds"), std::string::npos) << w.dump();
}

// Multi-objective tuning is a tune job: the budget population x (generations
// + 1) as its progress, the front in the result, the history by generation,
// its limits with paths, cancel and retry.
json small_pareto(int generations) {
  json t = small_tune(1);
  for (const char* key : {"objective", "algorithm", "max_evaluations"}) t.erase(key);
  t["objectives"] = json::parse(R"([{"metric": "max_error_after_settle", "aggregate": "mean"},
                                    {"metric": "max_torque", "aggregate": "max"}])");
  t["population"] = 8;
  t["generations"] = generations;
  return t;
}

TEST_F(Api, ParetoTuneJobs) {
  if (!server::kind_available(server::JobKind::tune)) GTEST_SKIP() << "built without the optimizer";
  start();
  int status = 0;
  const json v = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", small_pareto(2)}}, &status);
  EXPECT_EQ(status, 200) << v.dump();
  EXPECT_EQ(v["work"], (json{{"total", 24}, {"unit", "evaluations"}}));
  const json e = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", small_pareto(20000)}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["error"]["path"], "/spec/generations") << e.dump();
  // The same budget given as max_evaluations: its limit error names that key.
  json by_evaluations = small_pareto(2);
  by_evaluations.erase("generations");
  by_evaluations["max_evaluations"] = 8 * 20001;
  const json ev = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", by_evaluations}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(ev["error"]["path"], "/spec/max_evaluations") << ev.dump();
  // Beyond the generations bound it is an error, not a silent cap.
  by_evaluations["max_evaluations"] = 8LL * 200000;
  const json cap = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", by_evaluations}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(cap["error"]["path"], "/spec/max_evaluations") << cap.dump();
  EXPECT_NE(cap["error"]["message"].get<std::string>().find("at most 100000 generations"), std::string::npos) << cap.dump();
  json both = small_pareto(2);
  both["objective"] = both["objectives"][0];
  const json b = post_json(*c, "/api/v1/validate", {{"kind", "tune"}, {"spec", both}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(b["error"]["path"], "/spec/objectives");

  const long long id = submit(*c, "tune", small_pareto(2));
  json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["progress"]["done"], 24);
  EXPECT_EQ(done["progress"]["total"], 24);
  const json result = get(path(id, "/result"));
  ASSERT_GE(result["pareto"].size(), 1u) << result.dump().substr(0, 300);
  EXPECT_EQ(result["pareto"][0]["validation"]["runs"], 8);
  EXPECT_EQ(result["hypervolume"]["per_generation"].size(), 3u);
  const std::string h = c->Get(path(id, "/history.csv").c_str())->body;
  EXPECT_EQ(h.substr(0, h.find('\n')),
            "evaluation,generation,k1,lambda,objective0_max_error_after_settle,objective1_max_torque,success_rate,"
            "feasible,violation,seconds");
  EXPECT_EQ(lines(h), 25u);

  const long long a = submit(*c, "tune", small_pareto(10000));
  wait_running(a);
  c->Post(path(a, "/cancel").c_str());
  done = wait_finished(*c, a);
  ASSERT_EQ(done["status"], "cancelled");
  EXPECT_EQ(get(path(a, "/result"))["termination"]["reason"], "cancelled");
  auto r = c->Post(path(a, "/retry").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  wait_running(a);
  c->Post(path(a, "/cancel").c_str());
  done = wait_finished(*c, a);
  EXPECT_EQ(done["status"], "cancelled");
  EXPECT_EQ(done["attempts"], 2);
}

// Cancel keeps the best so far; a server stop marks the run interrupted with
// its history, and retry runs it again.
TEST_F(Api, TuneCancelInterruptAndRetry) {
  if (!server::kind_available(server::JobKind::tune)) GTEST_SKIP() << "built without the optimizer";
  start();
  const long long a = submit(*c, "tune", small_tune(100000));
  wait_running(a);
  auto r = c->Post(path(a, "/cancel").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  json done = wait_finished(*c, a);
  ASSERT_EQ(done["status"], "cancelled");
  EXPECT_TRUE(get(path(a, "/result")).contains("best"));
  const std::size_t rows = lines(c->Get(path(a, "/history.csv").c_str())->body);
  EXPECT_GE(rows, 2u);

  const long long b = submit(*c, "tune", small_tune(100000));
  wait_running(b);
  srv->stop();
  start();
  done = get(path(b));
  ASSERT_EQ(done["status"], "interrupted") << done.dump();
  EXPECT_EQ(done["error"]["code"], "interrupted");
  EXPECT_GE(lines(c->Get(path(b, "/history.csv").c_str())->body), 2u);  // kept
  r = c->Post(path(b, "/retry").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  wait_running(b);
  c->Post(path(b, "/cancel").c_str());
  done = wait_finished(*c, b);
  EXPECT_EQ(done["status"], "cancelled");
  EXPECT_EQ(done["attempts"], 2);
}

// A compare spec from a tune spec: aftc on its parameters and pd on kp.
json with_two_contenders(json t) {
  t.erase("controller");
  json params = t["parameters"];
  t.erase("parameters");
  t["contenders"] = {{{"controller", "aftc"}, {"parameters", params}},
                     {{"controller", "pd"}, {"parameters", {{{"name", "kp"}, {"low", 100}, {"high", 3000}, {"scale", "log"}}}}}};
  return t;
}

// A compare job: small_tune's campaign with two contenders.
json small_compare(long long evaluations) { return with_two_contenders(small_tune(evaluations)); }

// A compare job: progress over all contenders, one history with a contender
// column, the result with both contenders and their pairs; limits and paths;
// cancel, a server stop (interrupted, history kept) and retry.
TEST_F(Api, CompareJobs) {
  if (!server::kind_available(server::JobKind::compare)) GTEST_SKIP() << "built without the optimizer";
  start();
  const long long id = submit(*c, "compare", small_compare(5), "aftc vs pd");
  json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["progress"]["total"], 10);
  EXPECT_EQ(done["progress"]["done"], 10);
  EXPECT_EQ(done["progress"]["unit"], "evaluations");
  const json result = get(path(id, "/result"));
  ASSERT_EQ(result["contenders"].size(), 2u);
  EXPECT_EQ(result["contenders"][1]["controller"], "pd");
  EXPECT_EQ(result["contenders"][0]["validation_values"]["tuned"].size(), 8u);
  EXPECT_EQ(result["paired"].size(), 2u);
  EXPECT_EQ(result["verdict"].size(), 1u);
  const std::string h = c->Get(path(id, "/history.csv").c_str())->body;
  EXPECT_EQ(h.substr(0, h.find('\n')), "contender,evaluation,objective,feasible,success_rate,seconds");
  EXPECT_EQ(lines(h), 1u + result["contenders"][0]["evaluations"].get<std::size_t>() +
                          result["contenders"][1]["evaluations"].get<std::size_t>());
  EXPECT_NE(h.find("\npd,0,"), std::string::npos);

  const auto refused = [&](const json& spec) {
    int status = 0;
    const json e = post_json(*c, "/api/v1/validate", {{"kind", "compare"}, {"spec", spec}}, &status);
    EXPECT_EQ(status, 400) << e.dump();
    return e["error"].value("path", std::string("<none>"));
  };
  json bad = small_compare(5);
  bad["contenders"][1]["parameters"][0]["name"] = "k1";
  EXPECT_EQ(refused(bad), "/spec/contenders/1/parameters/0/name");
  EXPECT_EQ(refused(small_compare(100001)), "/spec/max_evaluations");
  int status = 0;
  const json v = post_json(*c, "/api/v1/validate", {{"kind", "compare"}, {"spec", small_compare(7)}}, &status);
  EXPECT_EQ(status, 200);
  EXPECT_EQ(v["work"], (json{{"total", 14}, {"unit", "evaluations"}}));

  const long long a = submit(*c, "compare", small_compare(100000));
  wait_running(a);
  ASSERT_EQ(c->Post(path(a, "/cancel").c_str())->status, 202);
  done = wait_finished(*c, a);
  ASSERT_EQ(done["status"], "cancelled");
  EXPECT_EQ(get(path(a, "/result"))["cancelled"], true);

  const long long b = submit(*c, "compare", small_compare(100000));
  wait_running(b);
  srv->stop();
  start();
  done = get(path(b));
  ASSERT_EQ(done["status"], "interrupted") << done.dump();
  EXPECT_GE(lines(c->Get(path(b, "/history.csv").c_str())->body), 2u);  // kept
  ASSERT_EQ(c->Post(path(b, "/retry").c_str())->status, 200);
  wait_running(b);
  c->Post(path(b, "/cancel").c_str());
  EXPECT_EQ(wait_finished(*c, b)["status"], "cancelled");
}

// A compare job with "objectives": each contender a Pareto tuning. The work
// is contenders x population x (generations + 1) evaluations, progress runs
// over all contenders, one history with a contender column and no gains,
// the result with each front and the combined one; limits with paths; cancel.
json small_pareto_compare(int generations) { return with_two_contenders(small_pareto(generations)); }

TEST_F(Api, ParetoCompareJobs) {
  if (!server::kind_available(server::JobKind::compare)) GTEST_SKIP() << "built without the optimizer";
  start();
  int status = 0;
  const json v = post_json(*c, "/api/v1/validate", {{"kind", "compare"}, {"spec", small_pareto_compare(2)}}, &status);
  EXPECT_EQ(status, 200) << v.dump();
  EXPECT_EQ(v["work"], (json{{"total", 48}, {"unit", "evaluations"}}));
  const json e = post_json(*c, "/api/v1/validate", {{"kind", "compare"}, {"spec", small_pareto_compare(20000)}}, &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["error"]["path"], "/spec/generations") << e.dump();
  json bad = small_pareto_compare(2);
  bad["contenders"][1]["parameters"][0]["name"] = "k1";
  post_json(*c, "/api/v1/validate", {{"kind", "compare"}, {"spec", bad}}, &status);
  EXPECT_EQ(status, 400);

  const long long id = submit(*c, "compare", small_pareto_compare(2), "aftc vs pd fronts");
  json done = wait_finished(*c, id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["progress"]["done"], 48);
  EXPECT_EQ(done["progress"]["total"], 48);
  const json result = get(path(id, "/result"));
  ASSERT_EQ(result["contenders"].size(), 2u);
  EXPECT_EQ(result["contenders"][1]["controller"], "pd");
  ASSERT_GE(result["contenders"][0]["pareto"].size(), 1u);
  EXPECT_EQ(result["contenders"][0]["pareto"][0]["validation"]["runs"], 8);
  ASSERT_GE(result["combined"]["points"].size(), 1u);
  for (const json& p : result["combined"]["points"])
    EXPECT_TRUE(p["contender"] == "aftc" || p["contender"] == "pd") << p.dump();
  EXPECT_EQ(result["combined"]["per_contender"].size(), 2u);
  EXPECT_EQ(result["verdict"].size(), 2u);
  const std::string h = c->Get(path(id, "/history.csv").c_str())->body;
  EXPECT_EQ(h.substr(0, h.find('\n')),
            "contender,evaluation,generation,objective0_max_error_after_settle,objective1_max_torque,success_rate,"
            "feasible,violation,seconds");
  EXPECT_EQ(lines(h), 49u);
  EXPECT_NE(h.find("\npd,23,2,"), std::string::npos);

  const long long a = submit(*c, "compare", small_pareto_compare(10000));
  wait_running(a);
  ASSERT_EQ(c->Post(path(a, "/cancel").c_str())->status, 202);
  done = wait_finished(*c, a);
  ASSERT_EQ(done["status"], "cancelled");
  EXPECT_EQ(get(path(a, "/result"))["cancelled"], true);
}

TEST_F(Api, UnavailableKindsAreRefusedByName) {
  start();
  for (const char* kind : {"tune", "compare", "falsify"}) {
    if (server::kind_available(*server::parse_kind(kind))) continue;
    int status = 0;
    const json e = post_json(*c, "/api/v1/jobs", {{"kind", kind}, {"spec", json::object()}}, &status);
    EXPECT_EQ(status, 400);
    EXPECT_EQ(e["error"]["code"], "unavailable_kind");
    EXPECT_EQ(e["error"]["path"], "/kind");
  }
}

// A fault inside the server (here: a stored spec damaged behind its back) is
// a 500 whose body says nothing of the internals.
TEST_F(Api, InternalErrorsAre500WithoutInternals) {
  start();
  const long long id = submit(*c, "simulate", short_simulation());
  wait_finished(*c, id);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() / "data" / "ftclab.db").string().c_str(), &db), SQLITE_OK);
  sqlite3_busy_timeout(db, 5000);
  ASSERT_EQ(sqlite3_exec(db, ("UPDATE jobs SET spec='{damaged' WHERE id=" + std::to_string(id)).c_str(), nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  for (const std::string& p : {path(id), path(id, "/samples/0/trace")}) {
    auto r = c->Get(p.c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 500) << p;
    const json e = error_of(r);
    EXPECT_EQ(e["code"], "internal");
    EXPECT_EQ(e["message"], "internal error (details in the server log)");
    EXPECT_EQ(r->body.find("parse"), std::string::npos);
    EXPECT_EQ(r->body.find("damaged"), std::string::npos);
  }
  EXPECT_EQ(get("/api/v1/health")["status"], "ok");
  // The request counter is updated after the response is written: poll briefly.
  bool counted = false;
  for (int i = 0; i < 200 && !counted; ++i) {
    counted = c->Get("/metrics")->body.find("ftclab_http_requests_total{code=\"500\"} 2") != std::string::npos;
    if (!counted) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(counted);
}

TEST_F(Api, OneServerPerDataFolder) {
  start();
  EXPECT_THROW(server::Server{options_for(dir)}, std::runtime_error);
}

// A graceful stop in the middle of a campaign and a new server on the same
// data: the campaign resumes from its stored rows (only the missing samples
// run), queued jobs stay queued, finished results are served unchanged.
TEST_F(Api, RestartResumesCampaignsKeepsTheQueueAndTheResults) {
  start();
  const long long first = submit(*c, "simulate", short_simulation());
  wait_finished(*c, first);
  const std::string first_result = c->Get(path(first, "/result").c_str())->body;
  const json doc = short_campaign(800);
  const long long mc = submit(*c, "montecarlo", doc);
  const long long queued = submit(*c, "simulate", short_simulation());
  wait_running(mc);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  srv->stop();

  start();
  const json after = get(path(mc));
  EXPECT_TRUE(after["status"] == "queued" || after["status"] == "running") << after.dump();
  EXPECT_TRUE(get(path(queued))["status"] == "queued" || get(path(queued))["status"] == "running" ||
              get(path(queued))["status"] == "succeeded");
  const json done = wait_finished(*c, mc);
  ASSERT_EQ(done["status"], "succeeded");
  EXPECT_EQ(done["attempts"], 2);
  const long long resumed = done["resumed_from"];
  EXPECT_GT(resumed, 0);
  EXPECT_LT(resumed, 800);
  const CampaignResult expected = run_campaign(campaign_from_json(doc), with_threads(2));
  const json summary = json::parse(c->Get(path(mc, "/result").c_str())->body);
  EXPECT_EQ(without_run_facts(summary).dump(), without_run_facts(summary_json(expected)).dump());
  EXPECT_EQ(c->Get(path(mc, "/samples.csv").c_str())->body, samples_csv(expected));
  EXPECT_EQ(wait_finished(*c, queued)["status"], "succeeded");
  // This server ran only the missing samples (and the queued simulation).
  const std::string m = c->Get("/metrics")->body;
  const std::string count = "ftclab_simulations_total " + std::to_string(2 * (800 - resumed) + 1) + "\n";
  EXPECT_NE(m.find(count), std::string::npos) << count << m;
  EXPECT_EQ(c->Get(path(first, "/result").c_str())->body, first_result);
}

}  // namespace
}  // namespace ftclab::testing
