// A real server on loopback whose real SQLite store meets real write errors
// (tests/failing_vfs.hpp: SQLite's unix VFS with writes that fail on
// demand): a job's end that the store refuses is kept and recorded when the
// store works again, the job view and cancel say so truthfully, a campaign
// that cannot store its rows fails with storage_full or io_error naming the
// file, and an end the store refuses for good becomes failed store_error.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "failing_vfs.hpp"
#include "montecarlo_fixtures.hpp"
#include "server_fixtures.hpp"

namespace ftclab::testing {
namespace {

class StoreErrors : public ::testing::Test {
 protected:
  TempDir dir;
  std::unique_ptr<RunningServer> srv;
  std::unique_ptr<httplib::Client> c;

  void SetUp() override { install_failing_vfs(); }
  void TearDown() override {
    fail_writes(WriteFailure::none);
    refuse_writes_containing("");
    c.reset();
    if (srv) srv->stop();
  }
  void start(server::ServerOptions o) {
    srv = std::make_unique<RunningServer>(std::move(o));
    c = srv->client();
  }
  std::string store_file() const { return (dir.path() / "data" / "ftclab.db").string(); }
  std::string path(long long id, const std::string& tail = "") { return "/api/v1/jobs/" + std::to_string(id) + tail; }
  json get_job(long long id) {
    auto r = c->Get(path(id).c_str());
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no response");
    return body_json(r);
  }
  long long submit(const std::string& kind, const json& spec) {
    int status = 0;
    const json job = post_json(*c, "/api/v1/jobs", {{"kind", kind}, {"spec", spec}}, &status);
    EXPECT_EQ(status, 201) << job.dump();
    return job.value("id", -1LL);
  }
  // Polls the job until `done(job)` (a generous deadline); its last document.
  template <class Pred>
  json wait_for(long long id, Pred done, const char* what) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    json job;
    while (std::chrono::steady_clock::now() < end) {
      job = get_job(id);
      if (done(job)) return job;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "job " << id << " never " << what << ": " << job.dump();
    return job;
  }
  static bool has_unrecorded_end(const json& j) { return j.contains("unrecorded_end") && !j["unrecorded_end"].is_null(); }
};

// A simulation long enough to be caught running (2e7 steps), cancelled by the test.
json long_simulation() {
  json s = short_scenario();
  s["controller"] = {{"type", "ntsmc"}};
  s["simulation"]["duration"] = 2e4;
  s["simulation"]["record_every"] = 1000000;
  return s;
}

// Issue 32, item 6: the store refuses the end of a job (the disk is full).
// Before, the job stayed `running` for good, no worker held it and cancel
// answered 409 "already finished (running)".
TEST_F(StoreErrors, AnEndTheStoreRefusesIsKeptThenRecordedWhenTheStoreWorksAgain) {
  start(options_for(dir));
  const long long id = submit("simulate", long_simulation());
  wait_for(id, [](const json& j) { return j["status"] == "running"; }, "ran");

  fail_writes(WriteFailure::disk_full);
  auto r = c->Post(path(id, "/cancel").c_str());  // changes nothing in the store: the worker records the end
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json pending = wait_for(id, has_unrecorded_end, "had an unrecorded end");
  // The store still says running, and the view says why no worker holds it.
  EXPECT_EQ(pending["status"], "running");
  EXPECT_EQ(pending["unrecorded_end"]["status"], "cancelled");
  EXPECT_GE(pending["unrecorded_end"]["refusals"].get<int>(), 1);
  const std::string why = pending["unrecorded_end"]["store_error"];
  EXPECT_NE(why.find("database or disk is full"), std::string::npos) << why;
  EXPECT_NE(why.find("ftclab.db"), std::string::npos) << why;  // the file, named in the data folder
  EXPECT_EQ(why.find(dir.path().string()), std::string::npos) << why;  // whose path the client is not told
  EXPECT_FALSE(pending["cancel_requested"].get<bool>());
  EXPECT_TRUE(pending["progress"]["rate"].is_null());
  EXPECT_EQ(pending["progress"]["eta_seconds"], 0.0);

  // A second cancel: nothing is left to stop, and the answer says so truthfully.
  r = c->Post(path(id, "/cancel").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);
  const json refused = body_json(r)["error"];
  EXPECT_EQ(refused["code"], "already_finished");
  const std::string message = refused["message"];
  EXPECT_NE(message.find("(cancelled)"), std::string::npos) << message;
  EXPECT_NE(message.find("not recorded"), std::string::npos) << message;

  // A request that must write meanwhile: 503 with the storage's code, not 500 internal.
  int status = 0;
  const json full = post_json(*c, "/api/v1/jobs", {{"kind", "simulate"}, {"spec", short_scenario()}}, &status);
  EXPECT_EQ(status, 503) << full.dump();
  EXPECT_EQ(full["error"]["code"], "storage_full") << full.dump();

  // The store works again: the kept end is recorded at a worker's wake-up.
  const long long refused_before = refused_writes();
  fail_writes(WriteFailure::none);
  const json done = wait_finished(*c, id);
  EXPECT_EQ(done["status"], "cancelled");
  EXPECT_TRUE(done["unrecorded_end"].is_null());
  EXPECT_TRUE(done["error"].is_null());
  EXPECT_GT(refused_before, 0);
  // And the server goes on: a new job runs to its end.
  const long long next = submit("simulate", short_scenario());
  EXPECT_EQ(wait_finished(*c, next)["status"], "succeeded");
}

// Issue 32, item 12 ("a disk-full campaign failure is reported as
// internal"), with item 6: a campaign whose rows the store refuses fails
// with the storage's code and the store file named; that end is refused
// too while the store refuses everything, and recorded once it works.
TEST_F(StoreErrors, ACampaignThatCannotStoreItsRowsFailsWithTheStoragesCode) {
  for (const auto& [failure, code, text] : {std::tuple{WriteFailure::disk_full, "storage_full", "database or disk is full"},
                                           std::tuple{WriteFailure::io_error, "io_error", "disk I/O error"}}) {
    SCOPED_TRACE(code);
    TempDir folder;
    start(options_for(folder));
    const std::string file = (folder.path() / "data" / "ftclab.db").string();
    const long long id = submit("montecarlo", short_campaign(20000));
    // Until some rows are committed (samples.csv serves what the store holds).
    const auto stored_rows = [&] {
      auto r = c->Get(path(id, "/samples.csv").c_str());
      return r && r->status == 200 ? std::count(r->body.begin(), r->body.end(), '\n') - 1 : 0L;
    };
    wait_for(id, [&](const json&) { return stored_rows() > 0; }, "stored rows");
    fail_writes(failure);
    const json pending = wait_for(id, has_unrecorded_end, "had an unrecorded end");
    EXPECT_EQ(pending["status"], "running");
    EXPECT_EQ(pending["unrecorded_end"]["status"], "failed");
    EXPECT_EQ(pending["unrecorded_end"]["error"]["code"], code);

    fail_writes(WriteFailure::none);
    const json done = wait_finished(*c, id);
    EXPECT_EQ(done["status"], "failed");
    EXPECT_EQ(done["error"]["code"], code) << done.dump();
    const std::string message = done["error"]["message"];
    EXPECT_NE(message.find("storing the campaign's rows"), std::string::npos) << message;
    EXPECT_NE(message.find("ftclab.db"), std::string::npos) << message;
    EXPECT_EQ(message.find(folder.path().string()), std::string::npos) << message;
    EXPECT_NE(message.find(text), std::string::npos) << message;
    // The rows stored before the disk refused them stay: a retry resumes from them.
    EXPECT_GT(stored_rows(), 0);
    c.reset();
    srv->stop();
    srv.reset();
  }
}

// Issue 32, item 6: a store that takes other changes but refuses this one
// outcome for good (here: any write that holds the result document) does
// not leave the job running forever: after the refusals allowed, the job is
// recorded failed with the code store_error, saying how it had ended.
TEST_F(StoreErrors, AnOutcomeTheStoreRefusesForGoodBecomesFailedStoreError) {
  server::ServerOptions o = options_for(dir);
  o.end_refusals_before_failing = 5;
  start(o);
  const std::string needle = "\"metrics\"";  // in a simulate result, nowhere in its spec
  refuse_writes_containing(needle);
  const long long id = submit("simulate", short_scenario());
  EXPECT_EQ(get_job(id)["spec"].dump().find(needle), std::string::npos);
  const json done = wait_finished(*c, id);
  EXPECT_EQ(done["status"], "failed");
  EXPECT_EQ(done["error"]["code"], "store_error") << done.dump();
  const std::string message = done["error"]["message"];
  EXPECT_NE(message.find("ended (succeeded)"), std::string::npos) << message;
  EXPECT_NE(message.find("refused to record that end 5 times"), std::string::npos) << message;
  EXPECT_FALSE(done["has_result"].get<bool>());
  EXPECT_GE(refused_writes(), 5);
  // The store took every other change: the next job, whose result it takes, succeeds.
  refuse_writes_containing("");
  const long long next = submit("simulate", short_scenario());
  EXPECT_EQ(wait_finished(*c, next)["status"], "succeeded");
}

}  // namespace
}  // namespace ftclab::testing
