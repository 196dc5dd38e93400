// The job store on a real SQLite file (its integrity checks, checksums,
// lost-job detection, check and backup too), the stored-sample codec, the
// runner's resume hooks, and the static file lookup.
#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "core/montecarlo/results.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/montecarlo/sample_codec.hpp"
#include "montecarlo_fixtures.hpp"
#include "server/job_store.hpp"
#include "server/jobs.hpp"
#include "server/static_files.hpp"
#include "server/store_maintenance.hpp"
#include "server/store_marker.hpp"
#include "server/store_schema.hpp"
#include "server_fixtures.hpp"

namespace ftclab::testing {
namespace {

using server::JobKind;
using server::JobStatus;
using server::JobStore;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_sample(const SampleOutcome& a, const SampleOutcome& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  ASSERT_EQ(a.codes.size(), b.codes.size());
  for (std::size_t d = 0; d < a.codes.size(); ++d) EXPECT_TRUE(same_bits(a.codes[d], b.codes[d]));
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t c = 0; c < a.runs.size(); ++c) {
    EXPECT_EQ(a.runs[c].error, b.runs[c].error);
    for (std::size_t m = 0; m < metric_names().size(); ++m)
      EXPECT_TRUE(same_bits(metric_value(a.runs[c].metrics, m), metric_value(b.runs[c].metrics, m)))
          << metric_names()[m];
  }
}

TEST(SampleCodec, RoundTripsEveryBit) {
  const CampaignSpec spec = campaign_from_json(short_campaign(6));
  const CampaignResult r = run_campaign(spec, {});
  for (const SampleOutcome& s : r.samples) expect_same_sample(s, decode_sample(encode_sample(s)));

  SampleOutcome odd;
  odd.index = 123456789012LL;
  odd.noise_seed = (1ULL << 53) - 1;
  odd.codes = {-0.0, std::nan(""), 1e-310, std::numeric_limits<double>::infinity()};
  odd.runs.resize(3);
  odd.runs[0].metrics.diverged = true;
  odd.runs[0].metrics.diverged_at = 1.25;
  const char error_text[] = "bad, \"quoted\"\nline\0with NUL";
  odd.runs[1].error = std::string(error_text, sizeof error_text - 1);  // with its inner NUL
  odd.runs[2].metrics.success = true;
  odd.runs[2].metrics.max_error_after_settle = 0.1 + 0.2;
  expect_same_sample(odd, decode_sample(encode_sample(odd)));
}

// A row stored by a server before the velocity-limit metrics (layout
// version 2, written here byte by byte) still reads: a store keeps its
// finished work across the upgrade.
TEST(SampleCodec, ReadsRowsOfTheVersionBeforeTheVelocityMetrics) {
  std::string v2;
  const auto put = [&](const auto& v) { v2.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(std::uint32_t{2});
  put(std::int64_t{41});
  put(std::uint64_t{977});
  put(std::uint32_t{1});
  put(0.625);
  put(std::uint32_t{1});
  const double doubles[11] = {0.1, 0.2, 0.3, 1.5, 2.5, 80.0, 900.0, 12.0, 0.05, -0.04, NAN};
  for (double d : doubles) put(d);
  put(std::uint8_t{0});                                           // diverged
  put(std::uint8_t{1});                                           // success
  put(std::uint32_t{1});                                          // one estimate
  put(std::uint32_t{11});
  v2 += "b_hat_final";
  put(0.45);
  put(std::uint32_t{0});                                          // no error
  const SampleOutcome s = decode_sample(v2);
  EXPECT_EQ(s.index, 41);
  EXPECT_EQ(s.noise_seed, 977u);
  ASSERT_EQ(s.runs.size(), 1u);
  const Metrics& m = s.runs[0].metrics;
  EXPECT_EQ(m.max_error_after_settle, 0.1);
  EXPECT_EQ(m.max_torque, 80.0);
  EXPECT_EQ(m.base_angle_final, -0.04);
  EXPECT_TRUE(std::isnan(m.diverged_at));
  EXPECT_TRUE(m.success);
  EXPECT_FALSE(m.diverged);
  EXPECT_TRUE(std::isnan(m.max_velocity_ratio));  // not measured then
  ASSERT_EQ(m.estimates.size(), 1u);
  EXPECT_EQ(m.estimates[0].value, 0.45);
  // Written again, it is a current row with the same values.
  expect_same_sample(s, decode_sample(encode_sample(s)));
}

// The stored layout is a frozen list: a new metric must get a new version.
TEST(SampleCodec, TheLayoutListsEveryMetric) {
  std::vector<std::string> stored = encoded_metric_names(), now = metric_names();
  std::sort(stored.begin(), stored.end());
  std::sort(now.begin(), now.end());
  EXPECT_EQ(stored, now) << "a metric was added or removed: give sample_codec.cpp a new version and its list";
}

TEST(SampleCodec, RefusesDamagedData) {
  SampleOutcome s;
  s.codes = {1.0};
  s.runs.resize(1);
  const std::string data = encode_sample(s);
  EXPECT_THROW(decode_sample(data.substr(0, data.size() - 1)), std::runtime_error);
  EXPECT_THROW(decode_sample(data + "x"), std::runtime_error);
  EXPECT_THROW(decode_sample(""), std::runtime_error);
  std::string wrong_version = data;
  wrong_version[0] = 9;
  EXPECT_THROW(decode_sample(wrong_version), std::runtime_error);
}

// Stops a campaign after `n` new samples and returns the finished ones. A
// cancel finishes the lane batches in flight (up to kBatchLanes samples
// each), so a short campaign may end before the cancel takes effect: then it
// must have ended as the uninterrupted one did.
std::vector<SampleOutcome> first_samples(const CampaignSpec& spec, long long n, int threads,
                                         const CampaignResult& whole,
                                         const std::vector<SampleOutcome>* prior = nullptr) {
  std::atomic<bool> cancel{false};
  std::vector<SampleOutcome> got;
  RunOptions o;
  o.threads = threads;
  o.cancel = &cancel;
  o.resume_from = prior;
  o.on_sample = [&](const SampleOutcome& s) {
    got.push_back(s);
    if (static_cast<long long>(got.size()) >= n) cancel.store(true);
  };
  const CampaignResult r = run_campaign(spec, o);
  if (!r.partial()) {
    EXPECT_EQ(r.termination, whole.termination);
  }
  return got;
}

void expect_resume_equals_uninterrupted(const json& doc, int threads) {
  const CampaignSpec spec = campaign_from_json(doc);
  const CampaignResult whole = run_campaign(spec, with_threads(threads));

  // Interrupted twice, resumed from what on_sample delivered each time.
  std::vector<SampleOutcome> stored = first_samples(spec, 5, threads, whole);
  const auto more = first_samples(spec, 7, threads, whole, &stored);
  stored.insert(stored.end(), more.begin(), more.end());
  ASSERT_LT(stored.size(), static_cast<std::size_t>(spec.samples));
  // Encoded and decoded, as the store keeps them.
  std::vector<SampleOutcome> decoded;
  for (const SampleOutcome& s : stored) decoded.push_back(decode_sample(encode_sample(s)));

  long long new_samples = 0;
  RunOptions o;
  o.threads = threads;
  o.resume_from = &decoded;
  o.on_sample = [&](const SampleOutcome& s) {
    ++new_samples;
    for (const SampleOutcome& p : stored) EXPECT_NE(p.index, s.index) << "a stored sample ran again";
  };
  const CampaignResult resumed = run_campaign(spec, o);
  EXPECT_EQ(resumed.termination, whole.termination);
  EXPECT_EQ(new_samples + static_cast<long long>(decoded.size()), static_cast<long long>(resumed.samples.size()));
  EXPECT_EQ(samples_csv(resumed), samples_csv(whole));
  EXPECT_EQ(without_run_facts(summary_json(resumed)).dump(), without_run_facts(summary_json(whole)).dump());
}

TEST(RunnerResume, ResumedCampaignEqualsTheUninterruptedOne) {
  expect_resume_equals_uninterrupted(short_campaign(40), 1);
  expect_resume_equals_uninterrupted(short_campaign(40), 2);
}

TEST(RunnerResume, EarlyStopDecidedTheSameWay) {
  json doc = short_campaign(400);
  doc["stop"] = {{"ci_halfwidth", 0.2}, {"check_every", 16}};
  const CampaignSpec spec = campaign_from_json(doc);
  const CampaignResult whole = run_campaign(spec, with_threads(1));
  ASSERT_EQ(whole.termination, Termination::stopped_early);
  expect_resume_equals_uninterrupted(doc, 2);
}

TEST(RunnerResume, RefusesSamplesThatDoNotFit) {
  const CampaignSpec spec = campaign_from_json(short_campaign(4));
  std::vector<SampleOutcome> bad(1);
  bad[0].index = 9;
  RunOptions o;
  o.resume_from = &bad;
  EXPECT_THROW(run_campaign(spec, o), std::invalid_argument);
}

class StoreTest : public ::testing::Test {
 protected:
  TempDir dir;
  std::string file() const { return (dir.path() / "ftclab.db").string(); }
};

TEST_F(StoreTest, InsertGetListNewestFirstWithFilters) {
  JobStore store(file());
  const auto a = store.insert(JobKind::simulate, "a", "{}", 1, 100);
  const auto b = store.insert(JobKind::montecarlo, "b", "{\"x\":1}", 10, 100);
  const auto c = store.insert(JobKind::simulate, "c", "{}", 1, 100);
  EXPECT_LT(a.id, b.id);
  EXPECT_LT(b.id, c.id);
  EXPECT_EQ(b.status, JobStatus::queued);
  EXPECT_EQ(b.progress_total, 10);
  EXPECT_EQ(store.get(b.id)->spec, "{\"x\":1}");
  EXPECT_FALSE(store.get(999).has_value());
  EXPECT_GT(a.created_at, 1.6e9);

  long long total = 0;
  auto all = store.list({}, &total);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(total, 3);
  EXPECT_EQ(all[0].id, c.id);
  EXPECT_EQ(all[2].id, a.id);
  server::JobFilter f;
  f.kind = JobKind::simulate;
  f.limit = 1;
  auto page = store.list(f, &total);
  EXPECT_EQ(total, 2);
  ASSERT_EQ(page.size(), 1u);
  EXPECT_EQ(page[0].id, c.id);
  f.offset = 1;
  EXPECT_EQ(store.list(f, &total).at(0).id, a.id);
  f = {};
  f.status = JobStatus::running;
  EXPECT_TRUE(store.list(f, &total).empty());
  EXPECT_EQ(total, 0);
}

TEST_F(StoreTest, QueueLimit) {
  JobStore store(file());
  store.insert(JobKind::simulate, "", "{}", 1, 2);
  store.insert(JobKind::simulate, "", "{}", 1, 2);
  EXPECT_THROW(store.insert(JobKind::simulate, "", "{}", 1, 2), server::QueueFull);
  store.claim_next();  // one leaves the queue
  EXPECT_NO_THROW(store.insert(JobKind::simulate, "", "{}", 1, 2));
}

TEST_F(StoreTest, ClaimOldestFirstThenFinish) {
  JobStore store(file());
  const auto a = store.insert(JobKind::simulate, "", "{}", 1, 100);
  const auto b = store.insert(JobKind::simulate, "", "{}", 1, 100);
  auto first = store.claim_next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->id, a.id);
  EXPECT_EQ(first->status, JobStatus::running);
  EXPECT_EQ(first->attempts, 1);
  EXPECT_TRUE(std::isfinite(first->started_at));
  EXPECT_EQ(store.claim_next()->id, b.id);
  EXPECT_FALSE(store.claim_next());
  store.finish(a.id, JobStatus::succeeded, "{\"metrics\": {}}\n", "done", {}, 1);
  const auto done = store.get(a.id);
  EXPECT_EQ(done->status, JobStatus::succeeded);
  EXPECT_TRUE(done->has_result);
  EXPECT_EQ(done->brief, "done");
  EXPECT_EQ(done->progress_done, 1);
  EXPECT_TRUE(std::isfinite(done->finished_at));
  EXPECT_EQ(*store.result(a.id), "{\"metrics\": {}}\n");
  store.finish(b.id, JobStatus::failed, "", "", {"internal", "boom", ""}, 0);
  EXPECT_EQ(store.get(b.id)->error.code, "internal");
  EXPECT_FALSE(store.result(b.id));
}

TEST_F(StoreTest, CancelOnlyQueued) {
  JobStore store(file());
  const auto a = store.insert(JobKind::simulate, "", "{}", 1, 100);
  const auto b = store.insert(JobKind::simulate, "", "{}", 1, 100);
  store.claim_next();
  EXPECT_FALSE(store.cancel_queued(a.id));  // running
  EXPECT_TRUE(store.cancel_queued(b.id));
  EXPECT_EQ(store.get(b.id)->status, JobStatus::cancelled);
  EXPECT_FALSE(store.cancel_queued(b.id));
}

TEST_F(StoreTest, SamplesAndProgressCommitTogether) {
  JobStore store(file());
  const auto a = store.insert(JobKind::montecarlo, "", "{}", 10, 100);
  store.append_samples(a.id, {{0, "zero"}, {2, std::string("t\0wo", 4)}}, 2);
  store.append_samples(a.id, {{1, "one"}}, 3);
  EXPECT_EQ(store.sample_count(a.id), 3);
  EXPECT_EQ(store.get(a.id)->progress_done, 3);
  std::vector<std::pair<long long, std::string>> rows;
  store.read_samples(a.id, 1, 10, [&](long long i, const std::string& d) { rows.emplace_back(i, d); });
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::pair<long long, std::string>{1, "one"}));
  EXPECT_EQ(rows[1].second, std::string("t\0wo", 4));
  EXPECT_EQ(*store.sample(a.id, 0), "zero");
  // Claiming counts the stored samples as resumed.
  const auto claimed = store.claim_next();
  EXPECT_EQ(claimed->resumed_from, 3);
  EXPECT_EQ(claimed->progress_done, 3);
}

TEST_F(StoreTest, RestartRecoveryRequeuesCampaignsAndInterruptsTuning) {
  long long mc = 0, sim = 0, tune = 0, queued = 0, done = 0;
  {
    JobStore store(file());
    mc = store.insert(JobKind::montecarlo, "", "{}", 10, 100).id;
    sim = store.insert(JobKind::simulate, "", "{}", 1, 100).id;
    tune = store.insert(JobKind::tune, "", "{}", 5, 100).id;
    done = store.insert(JobKind::simulate, "", "{}", 1, 100).id;
    queued = store.insert(JobKind::simulate, "", "{}", 1, 100).id;
    for (int i = 0; i < 4; ++i) store.claim_next();
    store.finish(done, JobStatus::succeeded, "{}", "", {}, 1);
    store.append_samples(mc, {{0, "x"}}, 1);
    store.append_history(tune, {{0, "0,1.5\n"}, {1, "1,1.2\n"}}, 2);
  }  // as after kill -9: nothing else was written
  JobStore store(file());
  const auto ids = store.recover_after_restart();
  EXPECT_EQ(ids, (std::vector<long long>{mc, sim, tune}));
  EXPECT_EQ(store.get(mc)->status, JobStatus::queued);
  EXPECT_EQ(store.get(sim)->status, JobStatus::queued);
  EXPECT_EQ(store.get(tune)->status, JobStatus::interrupted);
  EXPECT_EQ(store.get(tune)->error.code, "interrupted");
  EXPECT_EQ(store.get(queued)->status, JobStatus::queued);
  EXPECT_EQ(store.get(done)->status, JobStatus::succeeded);
  EXPECT_EQ(store.sample_count(mc), 1);
  std::string history;
  store.read_history(tune, 0, 100, [&](long long, const std::string& r) { history += r; });
  EXPECT_EQ(history, "0,1.5\n1,1.2\n");
  // The oldest goes first again.
  EXPECT_EQ(store.claim_next()->id, mc);
}

// A job that kills the server (a plugin that crashes the process) was queued
// again at every restart and the jobs behind it never ran: after kMaxCrashes
// restarts that found it running, it fails with code "crashed"; a retry
// gives it a fresh count.
TEST_F(StoreTest, AJobThatKeepsCrashingTheServerFails) {
  long long crasher = 0, next = 0;
  {
    JobStore store(file());
    crasher = store.insert(JobKind::simulate, "", "{}", 1, 100).id;
    next = store.insert(JobKind::simulate, "", "{}", 1, 100).id;
  }
  const auto run_and_crash = [&] {
    JobStore store(file());
    store.recover_after_restart();
    const auto claimed = store.claim_next();
    return claimed ? claimed->id : -1;
  };  // the store is closed with the job running: as after kill -9
  for (int crash = 1; crash <= JobStore::kMaxCrashes; ++crash) EXPECT_EQ(run_and_crash(), crasher) << crash;
  JobStore store(file());
  store.recover_after_restart();
  const auto failed = store.get(crasher);
  EXPECT_EQ(failed->status, JobStatus::failed);
  EXPECT_EQ(failed->error.code, "crashed");
  EXPECT_NE(failed->error.message.find("stopped 3 times"), std::string::npos) << failed->error.message;
  EXPECT_EQ(store.claim_next()->id, next);  // the job behind it runs
  store.finish(next, JobStatus::succeeded, "{}", "", {}, 1);
  // A retry counts again from 0: one crash does not fail it.
  ASSERT_TRUE(store.retry(crasher, false, 100));
  EXPECT_EQ(store.claim_next()->id, crasher);
}

TEST_F(StoreTest, AJobFoundRunningOnceResumes) {
  long long id = 0;
  {
    JobStore store(file());
    id = store.insert(JobKind::montecarlo, "", "{}", 1, 100).id;
    store.claim_next();
  }
  {
    JobStore store(file());
    store.recover_after_restart();
    EXPECT_EQ(store.get(id)->status, JobStatus::queued);  // one crash: it resumes
  }
}

TEST_F(StoreTest, RetryAndRemove) {
  JobStore store(file());
  const auto a = store.insert(JobKind::montecarlo, "", "{}", 10, 100);
  const auto b = store.insert(JobKind::montecarlo, "", "{}", 10, 100);
  store.claim_next();
  EXPECT_FALSE(store.retry(a.id, true, 100));  // running
  EXPECT_FALSE(store.remove(a.id));
  store.append_samples(a.id, {{0, "x"}, {1, "y"}}, 2);
  store.finish(a.id, JobStatus::cancelled, "{}", "", {}, 2);
  EXPECT_THROW(store.retry(a.id, true, 1), server::QueueFull);  // b is queued
  EXPECT_TRUE(store.retry(a.id, true, 100));
  auto again = store.get(a.id);
  EXPECT_EQ(again->status, JobStatus::queued);
  EXPECT_FALSE(again->has_result);
  EXPECT_EQ(store.sample_count(a.id), 2);  // kept: the campaign resumes
  EXPECT_FALSE(store.retry(a.id, true, 100));
  EXPECT_TRUE(store.cancel_queued(a.id));
  EXPECT_TRUE(store.retry(a.id, false, 100));
  EXPECT_EQ(store.sample_count(a.id), 0);

  EXPECT_FALSE(store.remove(b.id));  // queued
  store.cancel_queued(a.id);
  store.append_samples(a.id, {{0, "x"}}, 1);
  store.put_artifact(a.id, "history_header", "h\n");
  EXPECT_TRUE(store.remove(a.id));
  EXPECT_FALSE(store.get(a.id));
  EXPECT_EQ(store.sample_count(a.id), 0);  // cascaded
  EXPECT_FALSE(store.artifact(a.id, "history_header"));
  EXPECT_FALSE(store.remove(a.id));
  // Ids are never reused.
  EXPECT_GT(store.insert(JobKind::simulate, "", "{}", 1, 100).id, b.id);
}

TEST_F(StoreTest, DatabaseIsInWalModeAndSurvivesReopening) {
  long long id = 0;
  {
    JobStore store(file());
    id = store.insert(JobKind::simulate, "kept", "{}", 1, 100).id;
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
  JobStore again(file());
  EXPECT_EQ(again.get(id)->name, "kept");
}

TEST_F(StoreTest, RefusesAFileThatIsNotADatabase) {
  std::ofstream(file()) << "this is not sqlite, just some text that fills the header page of a database file......";
  EXPECT_THROW(JobStore{file()}, std::runtime_error);
}

// ---- integrity ------------------------------------------------------------

std::string read_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes_at(const std::string& file, std::size_t offset, const std::string& bytes) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(f.good());
}

// The message of the exception that opening `file` throws ("" when it opens).
std::string open_error(const std::string& file, server::StoreOptions o = {}) {
  try {
    JobStore store(file, o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string server_start_error(const TempDir& dir) {
  try {
    server::Server srv(options_for(dir));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// `n` finished jobs with a result of about `bytes` each, and a campaign's worth of sample rows.
std::vector<long long> fill(JobStore& store, int n, std::size_t bytes, int samples) {
  std::vector<long long> ids;
  for (int i = 0; i < n; ++i) {
    const long long id = store.insert(JobKind::montecarlo, "job " + std::to_string(i), "{}", samples, 1000).id;
    store.claim_next();
    std::vector<std::pair<long long, std::string>> rows;
    for (int k = 0; k < samples; ++k) rows.emplace_back(k, std::string(200, static_cast<char>('a' + (k + i) % 26)));
    store.append_samples(id, rows, samples);
    store.finish(id, JobStatus::succeeded, "{\"job\": " + std::to_string(id) + ", \"pad\": \"" + std::string(bytes, 'r') + "\"}\n",
                 "done", {}, samples);
    ids.push_back(id);
  }
  return ids;
}

TEST_F(StoreTest, ABrandNewFolderStartsAnEmptyStoreWithItsMarker) {
  {
    JobStore store(file());
    EXPECT_EQ(store.list({}, nullptr).size(), 0u);
    EXPECT_EQ(store.store_id().size(), 32u);
    store.insert(JobKind::simulate, "", "{}", 1, 100);
  }
  EXPECT_FALSE(fs::exists(file() + ".new"));
  const auto mark = server::read_high_water(file());
  ASSERT_TRUE(mark);
  EXPECT_EQ(mark->job_id, 1);
  EXPECT_EQ(open_error(file()), "");
  EXPECT_TRUE(server::check_store(dir.str()).ok()) << server::check_store(dir.str()).text();
}

TEST_F(StoreTest, AZeroByteFileIsRefusedNamingIt) {
  std::ofstream(file()).close();
  ASSERT_EQ(fs::file_size(file()), 0u);
  const std::string e = open_error(file());
  EXPECT_NE(e.find(file()), std::string::npos) << e;
  EXPECT_NE(e.find("empty (0 bytes)"), std::string::npos) << e;
  EXPECT_EQ(fs::file_size(file()), 0u);  // left as it was
  EXPECT_FALSE(server::check_store(dir.str()).ok());

  // ftclab serve on such a folder does not start.
  TempDir served;
  fs::create_directories(served.path() / "data");
  std::ofstream(served.path() / "data" / "ftclab.db").close();
  const std::string s = server_start_error(served);
  EXPECT_NE(s.find((served.path() / "data" / "ftclab.db").string()), std::string::npos) << s;
}

TEST_F(StoreTest, ASqliteFileThatIsNotOursIsRefusedAndLeftAlone) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE notes(t TEXT); INSERT INTO notes VALUES('mine')", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  const std::string before = read_bytes(file());
  const std::string e = open_error(file());
  EXPECT_NE(e.find("not an ftclab job store"), std::string::npos) << e;
  EXPECT_NE(e.find(file()), std::string::npos) << e;
  EXPECT_TRUE(read_bytes(file()) == before);  // no tables added, journal mode unchanged

  // An ftclab store of a newer version.
  fs::remove(file());
  fs::remove(server::high_water_file(file()));
  { JobStore store(file()); }
  ASSERT_EQ(sqlite3_open(file().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE meta SET value='99' WHERE key='schema_version'", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  EXPECT_NE(open_error(file()).find("schema version 99"), std::string::npos) << open_error(file());
}

TEST_F(StoreTest, GarbageInTheMiddleIsRefusedAtOpenAndByTheCheck) {
  {
    JobStore store(file());
    fill(store, 40, 3000, 100);
  }
  const std::size_t size = fs::file_size(file());
  ASSERT_GT(size, 1'000'000u);
  std::mt19937 rng(7);
  std::string garbage(8192, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  write_bytes_at(file(), size / 2, garbage);

  const std::string e = open_error(file());
  EXPECT_NE(e.find(file()), std::string::npos) << e;
  EXPECT_NE(e.find("integrity check"), std::string::npos) << e;
  const std::string s = [&] {
    TempDir served;
    fs::create_directories(served.path() / "data");
    fs::copy_file(file(), served.path() / "data" / "ftclab.db");
    return server_start_error(served);
  }();
  EXPECT_NE(s.find("integrity check"), std::string::npos) << s;
  const server::StoreCheckReport report = server::check_store(dir.str());
  EXPECT_FALSE(report.ok());
  EXPECT_NE(report.text().find("integrity_check"), std::string::npos) << report.text();
}

// Flips bytes in the middle of the only occurrence of `marker` in the file.
void damage(const std::string& file, const std::string& marker) {
  const std::string bytes = read_bytes(file);
  const std::size_t at = bytes.find(marker);
  ASSERT_NE(at, std::string::npos) << marker;
  ASSERT_EQ(bytes.find(marker, at + 1), std::string::npos) << marker;
  std::string flipped = marker.substr(4, 8);
  for (char& c : flipped) c = static_cast<char>(c ^ 0x20);
  write_bytes_at(file, at + 4, flipped);
}

TEST_F(StoreTest, DamagedStoredBytesAreNeverServed) {
  long long id = 0, other = 0;
  {
    JobStore store(file());
    other = fill(store, 3, 100, 10).front();
    id = store.insert(JobKind::tune, "", "{}", 10, 100).id;
    store.claim_next();
    store.append_samples(id, {{0, "SAMPLE-MARKER-0123456789"}}, 1);
    store.append_history(id, {{0, "0,HISTORY-MARKER-0123456789\n"}}, 1);
    store.put_artifact(id, "history_header", "ARTIFACT-MARKER-0123456789\n");
    // The last write: the result lives in the file's last pages.
    store.finish(id, JobStatus::succeeded, "{\"x\": \"RESULT-MARKER-0123456789\"}\n", "", {}, 1);
  }
  for (const char* m : {"RESULT-MARKER-0123456789", "SAMPLE-MARKER-0123456789", "HISTORY-MARKER-0123456789",
                        "ARTIFACT-MARKER-0123456789"})
    damage(file(), m);

  // SQLite's structure is intact: the store opens; each damaged row is refused when read.
  JobStore store(file());
  const auto corrupt_job = [&](const std::function<void()>& read) -> long long {
    try {
      read();
    } catch (const server::StoreCorrupt& e) {
      EXPECT_NE(std::string(e.what()).find("job " + std::to_string(id)), std::string::npos) << e.what();
      return e.job_id;
    }
    return -1;
  };
  EXPECT_EQ(corrupt_job([&] { store.result(id); }), id);
  EXPECT_EQ(corrupt_job([&] { store.sample(id, 0); }), id);
  EXPECT_EQ(corrupt_job([&] { store.read_samples(id, 0, 10, [](long long, const std::string&) {}); }), id);
  EXPECT_EQ(corrupt_job([&] { store.check_samples(id); }), id);
  EXPECT_EQ(corrupt_job([&] { store.read_history(id, 0, 10, [](long long, const std::string&) {}); }), id);
  EXPECT_EQ(corrupt_job([&] { store.artifact(id, "history_header"); }), id);
  EXPECT_TRUE(store.result(other).has_value());  // the rest is served
  store.check_samples(other);

  const server::StoreCheckReport report = server::check_store(dir.str());
  EXPECT_FALSE(report.ok());
  ASSERT_EQ(report.damaged.size(), 4u) << report.text();
  const std::string text = report.text();
  for (const std::string what : {"result", "sample 0", "history row 0", "artifact history_header"})
    EXPECT_NE(text.find("damaged: job " + std::to_string(id) + " " + what), std::string::npos) << text;
  EXPECT_EQ(report.results, 4);
  EXPECT_EQ(report.samples, 31);
}

// A real server on a store whose job result was damaged at the end of the
// file: the result is a 500 store_corrupt, never the damaged bytes as a 200.
TEST(StoreServed, ADamagedResultIsA500StoreCorrupt) {
  TempDir dir;
  const std::string data = (dir.path() / "data").string();
  long long good = 0, bad = 0, campaign = 0;
  {
    fs::create_directories(data);
    JobStore store(server::store_file_in(data));
    campaign = store.insert(JobKind::montecarlo, "", short_campaign(2).dump(), 2, 100).id;
    store.claim_next();
    const CampaignResult r = run_campaign(campaign_from_json(short_campaign(2)), {});
    store.append_samples(campaign, {{0, encode_sample(r.samples[0])}, {1, encode_sample(r.samples[1])}}, 2);
    store.finish(campaign, JobStatus::succeeded, "{}\n", "", {}, 2);
    good = store.insert(JobKind::simulate, "", "{}", 1, 100).id;
    bad = store.insert(JobKind::simulate, "", "{}", 1, 100).id;
    store.claim_next();
    store.claim_next();
    // Longer than a page: the result's tail goes to an overflow page, the
    // last page of the file (the rows are small enough that no leaf splits).
    const std::string pad(6000, 'p');
    store.finish(good, JobStatus::succeeded, "{\"metrics\": \"GOOD-RESULT-0123456789\"}\n", "", {}, 1);
    store.finish(bad, JobStatus::succeeded, "{\"metrics\": \"" + pad + "SERVED-RESULT-0123456789\"}\n", "", {}, 1);
  }
  const std::string file = server::store_file_in(data);
  const std::string bytes = read_bytes(file);
  const std::size_t at = bytes.rfind("SERVED-RESULT-0123456789");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GE(at, bytes.size() - 4096) << "the result is not in the file's last page";
  damage(file, "SERVED-RESULT-0123456789");
  damage(file, std::string(encode_sample(run_campaign(campaign_from_json(short_campaign(2)), {}).samples[1])).substr(0, 40));

  RunningServer srv(options_for(dir));
  auto c = srv.client();
  auto r = c->Get(("/api/v1/jobs/" + std::to_string(bad) + "/result").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 500);
  const json e = body_json(r);
  EXPECT_EQ(e["error"]["code"], "store_corrupt");
  EXPECT_NE(e["error"]["message"].get<std::string>().find("job " + std::to_string(bad)), std::string::npos);
  EXPECT_EQ(r->body.find("RESULT"), std::string::npos);
  EXPECT_EQ(c->Get(("/api/v1/jobs/" + std::to_string(good) + "/result").c_str())->status, 200);
  EXPECT_EQ(c->Get(("/api/v1/jobs/" + std::to_string(bad)).c_str())->status, 200);  // the job itself is listed
  auto csv = c->Get(("/api/v1/jobs/" + std::to_string(campaign) + "/samples.csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 500);
  EXPECT_EQ(body_json(csv)["error"]["code"], "store_corrupt");
}

TEST_F(StoreTest, LostJobsAreDetected) {
  TempDir old_copy;
  {
    JobStore store(file());
    fill(store, 2, 10, 1);
  }
  fs::copy_file(file(), old_copy.path() / "ftclab.db");  // a backup taken after job 2 (the WAL is checkpointed on close)
  {
    JobStore store(file());
    fill(store, 1, 10, 1);
    const long long last = store.insert(JobKind::simulate, "", "{}", 1, 100).id;
    store.claim_next();
    store.finish(last, JobStatus::succeeded, "{}", "", {}, 1);
    ASSERT_TRUE(store.remove(last));  // a deleted job still counts as issued
  }
  ASSERT_EQ(server::read_high_water(file())->job_id, 4);

  // Replaced by the older copy.
  fs::copy_file(old_copy.path() / "ftclab.db", file(), fs::copy_options::overwrite_existing);
  std::string e = open_error(file());
  EXPECT_NE(e.find("jobs up to 4 were issued, but the store's highest is 2"), std::string::npos) << e;
  EXPECT_NE(e.find(file()), std::string::npos) << e;
  EXPECT_NE(server::check_store(dir.str()).text().find("lost jobs"), std::string::npos);
  EXPECT_FALSE(server::check_store(dir.str()).ok());

  // Deleted: a new empty store would lose every job.
  const std::string older = read_bytes(file());
  fs::remove(file());
  e = open_error(file());
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(file()));

  // Replaced by another store that has more jobs.
  {
    TempDir other;
    {
      JobStore s((other.path() / "ftclab.db").string());
      fill(s, 6, 10, 1);
    }
    fs::copy_file(other.path() / "ftclab.db", file());
  }
  e = open_error(file());
  EXPECT_NE(e.find("replaced by another store"), std::string::npos) << e;

  // The operator restores the older copy on purpose.
  fs::remove(file());
  std::ofstream(file(), std::ios::binary) << older;
  server::StoreOptions accept;
  accept.accept_lost_jobs = true;
  EXPECT_EQ(open_error(file(), accept), "");
  EXPECT_EQ(server::read_high_water(file())->job_id, 2);
  EXPECT_EQ(open_error(file()), "");
  JobStore store(file());
  EXPECT_EQ(store.insert(JobKind::simulate, "", "{}", 1, 100).id, 3);
}

TEST_F(StoreTest, AVersion1StoreIsMigratedWithItsChecksums) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file().c_str(), &db), SQLITE_OK);
  const char* v1 = R"sql(
PRAGMA journal_mode=WAL;
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE jobs(id INTEGER PRIMARY KEY AUTOINCREMENT, kind TEXT NOT NULL, name TEXT NOT NULL DEFAULT '',
  status TEXT NOT NULL, spec TEXT NOT NULL, created_at REAL NOT NULL, started_at REAL, finished_at REAL,
  progress_done INTEGER NOT NULL DEFAULT 0, progress_total INTEGER NOT NULL DEFAULT 0, attempts INTEGER NOT NULL DEFAULT 0,
  resumed_from INTEGER NOT NULL DEFAULT 0, error_code TEXT, error_message TEXT, error_path TEXT,
  brief TEXT NOT NULL DEFAULT '', result TEXT);
CREATE TABLE samples(job_id INTEGER NOT NULL, idx INTEGER NOT NULL, data BLOB NOT NULL, PRIMARY KEY(job_id, idx)) WITHOUT ROWID;
CREATE TABLE history(job_id INTEGER NOT NULL, evaluation INTEGER NOT NULL, row TEXT NOT NULL, PRIMARY KEY(job_id, evaluation)) WITHOUT ROWID;
CREATE TABLE artifacts(job_id INTEGER NOT NULL, name TEXT NOT NULL, content BLOB NOT NULL, PRIMARY KEY(job_id, name)) WITHOUT ROWID;
INSERT INTO meta VALUES('schema_version', '1');
INSERT INTO jobs(kind, status, spec, created_at, result) VALUES('montecarlo', 'succeeded', '{}', 0, '{"old": 1}');
INSERT INTO samples VALUES(1, 0, x'00ff10'), (1, 1, 'one');
INSERT INTO history VALUES(1, 0, '0,1.5');
INSERT INTO artifacts VALUES(1, 'history_header', 'evaluation,cost');
)sql";
  ASSERT_EQ(sqlite3_exec(db, v1, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
  EXPECT_EQ(server::check_store(dir.str()).schema_version, 1);
  {
    JobStore store(file());
    EXPECT_EQ(*store.result(1), "{\"old\": 1}");
    EXPECT_EQ(*store.sample(1, 0), std::string("\x00\xff\x10", 3));
    EXPECT_EQ(*store.artifact(1, "history_header"), "evaluation,cost");
    std::string h;
    store.read_history(1, 0, 10, [&](long long, const std::string& r) { h += r; });
    EXPECT_EQ(h, "0,1.5");
  }
  const server::StoreCheckReport report = server::check_store(dir.str());
  EXPECT_TRUE(report.ok()) << report.text();
  EXPECT_EQ(report.schema_version, server::schema::kVersion);
  EXPECT_EQ(report.results + report.samples + report.history_rows + report.artifacts, 5);
  damage(file(), "evaluation,cost");
  EXPECT_FALSE(server::check_store(dir.str()).ok());
}

// A backup taken while the store is being written is a consistent store
// that passes its check, and a server can start on its folder.
TEST_F(StoreTest, OnlineBackupWhileWritingPassesItsCheck) {
  TempDir backup;
  JobStore store(file());
  const auto ids = fill(store, 20, 2000, 50);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    while (!stop.load()) fill(store, 1, 500, 20);
  });
  server::StoreCheckReport report;
  ASSERT_NO_THROW(report = server::backup_store(dir.str(), backup.str()));
  stop.store(true);
  writer.join();
  EXPECT_TRUE(report.ok()) << report.text();
  EXPECT_GE(report.results, 20);
  const server::StoreCheckReport again = server::check_store(backup.str());
  EXPECT_TRUE(again.ok()) << again.text();
  EXPECT_EQ(again.marker->job_id, again.highest_job_id);
  for (const char* left : {".partial", ".partial-wal", ".partial-shm", "-wal"})
    EXPECT_FALSE(fs::exists(server::store_file_in(backup.str()) + left)) << left;
  {
    JobStore copy(server::store_file_in(backup.str()));
    for (long long id : ids) EXPECT_EQ(*copy.result(id), *store.result(id));
  }
  // A second backup into the same folder replaces the first.
  EXPECT_TRUE(server::backup_store(dir.str(), backup.str()).ok());
  // A damaged store is not backed up.
  TempDir refused;
  {
    JobStore s((refused.path() / "ftclab.db").string());
    s.insert(JobKind::simulate, "", "{}", 1, 100);
    s.claim_next();
    s.finish(1, JobStatus::succeeded, "{\"BACKUP-MARKER-0123456789\": 1}", "", {}, 1);
  }
  damage((refused.path() / "ftclab.db").string(), "BACKUP-MARKER-0123456789");
  TempDir nowhere;
  EXPECT_THROW(server::backup_store(refused.str(), nowhere.str()), std::runtime_error);
  EXPECT_FALSE(fs::exists(server::store_file_in(nowhere.str())));
}

TEST(Iso8601, FormatsUtcWithMilliseconds) {
  EXPECT_EQ(server::iso8601(0.0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(server::iso8601(1700000000.9996), "2023-11-14T22:13:21.000Z");
  EXPECT_EQ(server::iso8601(std::nan("")), "");
}

TEST(StaticFiles, ServesOnlyInsideTheFolder) {
  TempDir dir;
  const fs::path web = dir.path() / "web";
  fs::create_directories(web / "assets");
  std::ofstream(web / "index.html") << "<html></html>";
  std::ofstream(web / "assets" / "app.js") << "1";
  std::ofstream(dir.path() / "secret.txt") << "secret";
  fs::create_symlink(dir.path() / "secret.txt", web / "leak.txt");
  fs::create_directory_symlink(dir.path(), web / "up");
  fs::create_symlink(web / "assets" / "app.js", web / "alias.js");
  const server::StaticFiles files(web.string());
  server::StaticFile f;
  using server::StaticLookup;
  EXPECT_EQ(files.lookup("/", f), StaticLookup::found);
  EXPECT_EQ(fs::path(f.path).filename(), "index.html");
  EXPECT_EQ(f.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(files.lookup("/assets/app.js", f), StaticLookup::found);
  EXPECT_EQ(f.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(files.lookup("/assets", f), StaticLookup::not_found);  // no index.html there
  EXPECT_EQ(files.lookup("//assets//app.js", f), StaticLookup::found);
  EXPECT_EQ(files.lookup("/alias.js", f), StaticLookup::found);  // a symlink that stays inside
  EXPECT_EQ(files.lookup("/../secret.txt", f), StaticLookup::bad_path);
  EXPECT_EQ(files.lookup("/assets/../../secret.txt", f), StaticLookup::bad_path);
  EXPECT_EQ(files.lookup("/./index.html", f), StaticLookup::bad_path);
  EXPECT_EQ(files.lookup("/assets\\..\\..\\secret.txt", f), StaticLookup::bad_path);
  EXPECT_EQ(files.lookup(std::string("/index.html\0.js", 15), f), StaticLookup::bad_path);
  EXPECT_EQ(files.lookup("relative", f), StaticLookup::bad_path);
  EXPECT_EQ(files.lookup("/leak.txt", f), StaticLookup::not_found);
  EXPECT_EQ(files.lookup("/up/secret.txt", f), StaticLookup::not_found);
  EXPECT_EQ(files.lookup((dir.path() / "secret.txt").string(), f), StaticLookup::not_found);  // absolute: below the root
  EXPECT_EQ(files.lookup("/missing.js", f), StaticLookup::not_found);
  EXPECT_FALSE(server::StaticFiles("").enabled());
  EXPECT_EQ(server::StaticFiles((dir.path() / "none").string()).lookup("/", f), StaticLookup::not_found);
  EXPECT_EQ(server::content_type_for("a.CSS"), "text/css; charset=utf-8");
  EXPECT_EQ(server::content_type_for("a.svg"), "image/svg+xml");
  EXPECT_EQ(server::content_type_for("README"), "application/octet-stream");
}

TEST(Limits, CheckedAtValidationWithThePath) {
  server::Limits limits;
  const auto error_path = [&](server::JobKind kind, const json& spec) -> std::string {
    try {
      server::normalise_spec(kind, spec, limits);
    } catch (const SpecError& e) {
      return e.path();
    }
    return "<accepted>";
  };
  json campaign = short_campaign(4);
  EXPECT_EQ(error_path(JobKind::montecarlo, campaign), "<accepted>");
  campaign["samples"] = 1'000'001;
  EXPECT_EQ(error_path(JobKind::montecarlo, campaign), "/samples");
  campaign["samples"] = 1'000'000;
  EXPECT_EQ(error_path(JobKind::montecarlo, campaign), "<accepted>");
  json slow = short_campaign(4);
  slow["scenario"]["simulation"] = {{"duration", 21.0}, {"dt", 1e-6}};  // 2.1e7 steps
  EXPECT_EQ(error_path(JobKind::montecarlo, slow), "/scenario/simulation/duration");
  json tiny_dt = {{"simulation", {{"duration", 1e-6}, {"dt", 5e-7}}}};
  EXPECT_EQ(error_path(JobKind::simulate, tiny_dt), "/simulation/dt");
  json long_run = {{"simulation", {{"duration", 2e4}, {"dt", 1e-3}}}};  // exactly 2e7 steps
  EXPECT_EQ(error_path(JobKind::simulate, long_run), "<accepted>");
  long_run["simulation"]["duration"] = 2e4 + 1e-3;
  EXPECT_EQ(error_path(JobKind::simulate, long_run), "/simulation/duration");
  // A dispersion that reaches a long duration.
  json dispersed = short_campaign(4);
  dispersed["dispersions"].push_back({{"path", "/simulation/duration"}, {"distribution", "choice"}, {"values", {2.0, 30000.0}}});
  EXPECT_EQ(error_path(JobKind::montecarlo, dispersed), "/dispersions/4/values/1");
  json three;
  std::ifstream(std::string(FTCLAB_EXAMPLES_DIR) + "/scenarios/three-link-degrading.json") >> three;
  EXPECT_EQ(error_path(JobKind::simulate, three), "<accepted>");
  limits.max_links = 2;
  EXPECT_EQ(error_path(JobKind::simulate, three), "/robot/links");
  limits.max_samples = 3;
  EXPECT_EQ(error_path(JobKind::montecarlo, short_campaign(4)), "/samples");
  json with_file = short_campaign(2);
  with_file["scenario_file"] = "/etc/passwd";
  EXPECT_EQ(error_path(JobKind::montecarlo, with_file), "/scenario_file");
}

}  // namespace
}  // namespace ftclab::testing
