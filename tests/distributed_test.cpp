// Campaigns beyond one process, without MPI: ranks played by threads of this
// process (the collectives through the same byte codec MPI messages use), and
// shards written to folders and merged. Each must give exactly the
// one-process result; tests/cli/distributed_test.sh runs the real mpirun.
#include <unistd.h>

#include <barrier>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "core/distributed/shard_files.hpp"
#include "core/montecarlo/ranks.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/sample_codec.hpp"
#include "core/util/error.hpp"
#include "montecarlo_fixtures.hpp"
#include "optimizer/pareto_tune.hpp"
#include "optimizer/tune.hpp"

namespace ftclab {
namespace {

using nlohmann::json;
using testing::short_campaign;

// K ranks as K threads: each collective writes this rank's part, waits for
// all, reads every part, and waits again before the parts are reused.
class ThreadRanks {
 public:
  explicit ThreadRanks(int size) : size_(size), sync_(size), parts_(size), flags_(size) {}

  class Rank final : public Ranks {
   public:
    Rank(ThreadRanks& all, int rank) : all_(all), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return all_.size_; }
    std::vector<SampleOutcome> all_gather(const std::vector<SampleOutcome>& mine) override {
      std::vector<std::string>& part = all_.parts_[rank_];
      part.clear();
      for (const SampleOutcome& s : mine) part.push_back(encode_sample(s));
      all_.sync_.arrive_and_wait();
      std::vector<SampleOutcome> out;
      for (const auto& p : all_.parts_)
        for (const std::string& bytes : p) out.push_back(decode_sample(bytes));
      all_.sync_.arrive_and_wait();
      return out;
    }
    bool any(bool flag) override {
      all_.flags_[rank_] = flag ? 1 : 0;
      all_.sync_.arrive_and_wait();
      bool result = false;
      for (char f : all_.flags_) result = result || f != 0;
      all_.sync_.arrive_and_wait();
      return result;
    }

   private:
    ThreadRanks& all_;
    int rank_;
  };

  // Runs job(rank) on every rank at once; returns each rank's value.
  template <class Job>
  auto run(Job job) {
    std::vector<Rank> ranks;
    for (int r = 0; r < size_; ++r) ranks.emplace_back(*this, r);
    std::vector<decltype(job(ranks[0]))> results(size_);
    std::vector<std::thread> threads;
    for (int r = 0; r < size_; ++r) threads.emplace_back([&, r] { results[r] = job(ranks[r]); });
    for (std::thread& t : threads) t.join();
    return results;
  }

 private:
  int size_;
  std::barrier<> sync_;
  std::vector<std::vector<std::string>> parts_;
  std::vector<char> flags_;
};

// The summary without the fields that say how the campaign ran.
json comparable(const CampaignResult& r) {
  json s = summary_json(r);
  for (const char* f : {"threads", "processes", "wall_time_s", "sims_per_second"}) s.erase(f);
  return s;
}

void expect_same_result(const CampaignResult& expected, const CampaignResult& got) {
  EXPECT_EQ(to_string(expected.termination), to_string(got.termination));
  ASSERT_EQ(expected.samples.size(), got.samples.size());
  for (std::size_t k = 0; k < expected.samples.size(); ++k)
    ASSERT_EQ(encode_sample(expected.samples[k]), encode_sample(got.samples[k])) << "sample " << k;
  EXPECT_EQ(samples_csv(expected), samples_csv(got));
  EXPECT_EQ(comparable(expected), comparable(got));
}

// Enough samples for several rounds of two ranks, with an early stop after
// some of them: the stop point must not depend on the split.
CampaignSpec stopping_campaign() {
  json doc = short_campaign(200);
  doc["scenario"]["simulation"] = {{"duration", 1.2}, {"dt", 0.002}};
  doc["scenario"]["evaluation"]["settle_time"] = 0.6;
  doc["scenario"]["evaluation"]["tolerance"] = 0.0735;  // AFTC succeeds on about half of the samples
  doc["stop"] = {{"ci_halfwidth", 0.082}, {"check_every", 16}};  // met after 144 samples
  return campaign_from_json(doc);
}

RunOptions one_thread() {
  RunOptions o;
  o.threads = 1;
  return o;
}

TEST(Ranks, GiveTheOneProcessResultForAnyRankCount) {
  const CampaignSpec spec = stopping_campaign();
  const CampaignResult one = run_campaign(spec, one_thread());
  ASSERT_EQ(one.termination, Termination::stopped_early) << "the fixture must stop early, after more than one round";
  ASSERT_GT(static_cast<long long>(one.samples.size()), 5 * spec.stop.check_every);
  for (int size : {2, 3}) {
    ThreadRanks ranks(size);
    const auto results = ranks.run([&](Ranks& r) {
      RunOptions o = one_thread();
      o.ranks = &r;
      return run_campaign(spec, o);
    });
    for (const CampaignResult& r : results) {
      SCOPED_TRACE("ranks " + std::to_string(size));
      EXPECT_EQ(r.processes, size);
      expect_same_result(one, r);
    }
  }
}

// Subset and importance campaigns: each batch of the estimator's points is
// split across the ranks (each runs only its share) and every rank returns
// the one-process result.
TEST(Ranks, EstimatorCampaignsSplitEachBatchAndGiveTheOneProcessResult) {
  for (const json& estimator : {json{{"method", "subset"}, {"samples_per_level", 20}, {"max_levels", 3}},
                                json{{"method", "importance"}, {"samples_per_stage", 12}, {"max_stages", 2}, {"samples", 16}}}) {
    SCOPED_TRACE(estimator.dump());
    json doc = short_campaign();
    doc.erase("samples");
    doc["estimator"] = estimator;
    doc["limit_state"] = {{"metric", "max_error_after_settle"}, {"threshold", 0.5}};  // beyond level 0: chain steps
    const CampaignSpec spec = campaign_from_json(doc);
    const CampaignResult one = run_campaign(spec, one_thread());
    ASSERT_EQ(one.termination, Termination::completed);
    for (int size : {2, 3}) {
      SCOPED_TRACE("ranks " + std::to_string(size));
      ThreadRanks ranks(size);
      std::vector<std::atomic<long long>> ran(static_cast<std::size_t>(size));
      const auto results = ranks.run([&](Ranks& r) {
        RunOptions o = one_thread();
        o.ranks = &r;
        o.count_runs = [&ran, &r](long long n) { ran[static_cast<std::size_t>(r.rank())] += n; };
        return run_campaign(spec, o);
      });
      long long total = 0;
      for (int k = 0; k < size; ++k) {
        const CampaignResult& r = results[static_cast<std::size_t>(k)];
        EXPECT_EQ(r.processes, size);
        EXPECT_EQ(samples_csv(one), samples_csv(r));
        EXPECT_EQ(comparable(one), comparable(r));
        // A rank's share of every batch: at most one point more than an even split of it.
        EXPECT_LT(ran[static_cast<std::size_t>(k)].load(), one.runs() / size + one.runs() / 4) << "rank " << k;
        total += ran[static_cast<std::size_t>(k)].load();
      }
      EXPECT_EQ(total, one.runs()) << "every simulation runs on exactly one rank";
    }
  }
}

TEST(Ranks, ProgressCountsEveryRanksSamples) {
  json doc = short_campaign(3 * static_cast<int>(kRoundPerRank));
  doc["scenario"]["simulation"]["duration"] = 0.3;
  doc["scenario"]["evaluation"]["settle_time"] = 0.1;
  const CampaignSpec spec = campaign_from_json(doc);
  ThreadRanks ranks(2);
  const auto seen = ranks.run([&](Ranks& r) {
    std::vector<long long> counts;
    RunOptions o = one_thread();
    o.ranks = &r;
    o.progress = [&](const CampaignProgress& p) { counts.push_back(p.samples_done); };
    run_campaign(spec, o);
    return counts;
  });
  // One report per round (rounds of 2 * kRoundPerRank samples) and the final one.
  const std::vector<long long> expected = {2 * kRoundPerRank, 3 * kRoundPerRank, 3 * kRoundPerRank};
  EXPECT_EQ(seen[0], expected);
  EXPECT_EQ(seen[1], expected);
}

TEST(Ranks, ACancelOnOneRankStopsEveryRankAtTheSamePoint) {
  const CampaignSpec spec = stopping_campaign();
  std::atomic<bool> yes{true}, no{false};
  ThreadRanks ranks(2);
  const auto results = ranks.run([&](Ranks& r) {
    RunOptions o = one_thread();
    o.ranks = &r;
    o.cancel = r.rank() == 1 ? &yes : &no;
    return run_campaign(spec, o);
  });
  EXPECT_EQ(results[0].termination, Termination::interrupted);
  // Rank 0 ran its half of the first round (cut at the first stop check);
  // rank 1 ran nothing.
  const long long first_round = std::min<long long>(2 * kRoundPerRank, spec.stop.check_every);
  EXPECT_EQ(static_cast<long long>(results[0].samples.size()), first_round / 2);
  for (const SampleOutcome& s : results[0].samples) EXPECT_EQ(s.index % 2, 0);
  expect_same_result(results[0], results[1]);
}

// --- shards ----------------------------------------------------------------

class Shards : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("ftclab-shards-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  // Runs shard i of n of the spec into its own folder; returns the folder.
  std::string write_shard(const CampaignSpec& spec, long long i, long long n, const std::string& name = "") {
    RunOptions o = one_thread();
    o.shard = Shard{i, n};
    const CampaignResult r = run_campaign(spec, o);
    const std::string dir = (root_ / (name.empty() ? "shard" + std::to_string(i) : name)).string();
    write_shard_outputs(dir, r, *o.shard);
    return dir;
  }
  std::vector<std::string> write_all(const CampaignSpec& spec, long long n) {
    std::vector<std::string> dirs;
    for (long long i = n - 1; i >= 0; --i) dirs.push_back(write_shard(spec, i, n));  // any order
    return dirs;
  }
  static std::string merge_error(const std::vector<std::string>& dirs) {
    try {
      merge_shards(dirs);
    } catch (const SpecError& e) {
      return e.message();
    }
    ADD_FAILURE() << "the merge was accepted";
    return "";
  }

  std::filesystem::path root_;
};

TEST_F(Shards, MergeGivesTheOneProcessResult) {
  const CampaignSpec spec = campaign_from_json(short_campaign(23));
  const CampaignResult one = run_campaign(spec, one_thread());
  for (long long n : {1, 3, 5}) {
    SCOPED_TRACE("shards " + std::to_string(n));
    const CampaignResult merged = merge_shards(write_all(spec, n));
    EXPECT_EQ(merged.processes, n);
    expect_same_result(one, merged);
    std::filesystem::remove_all(root_);
  }
}

// Contender objects (two of one type) go through the shard files' spec and
// rows, and through the ranks' exchange, with their names and gains.
CampaignSpec contender_campaign(int samples) {
  json doc = short_campaign(samples);
  doc["controllers"] = {"aftc", {{"name", "ctc_stiff"}, {"type", "ctc"}, {"gains", {{"kp", 2.0}}}},
                        {{"name", "ctc_soft"}, {"type", "ctc"}, {"gains", {{"kp", 0.2}}}}};
  return campaign_from_json(doc);
}

TEST_F(Shards, ContendersMergeAndSplitAcrossRanksAsOneProcess) {
  const CampaignSpec spec = contender_campaign(7);
  const CampaignResult one = run_campaign(spec, one_thread());
  const CampaignResult merged = merge_shards(write_all(spec, 3));
  expect_same_result(one, merged);
  ASSERT_EQ(merged.spec.controllers.size(), 3u);
  EXPECT_EQ(merged.spec.controllers[2].name, "ctc_soft");
  EXPECT_EQ(merged.spec.controllers[2].gains->gain("kp")[0], 0.2);
  EXPECT_NE(samples_csv(merged).find("\n6,ctc_stiff,"), std::string::npos);
  ThreadRanks ranks(2);
  const auto results = ranks.run([&](Ranks& r) {
    RunOptions o = one_thread();
    o.ranks = &r;
    return run_campaign(spec, o);
  });
  for (const CampaignResult& r : results) expect_same_result(one, r);
}

TEST_F(Shards, MergeAppliesTheEarlyStopOfAOneProcessRun) {
  const CampaignSpec spec = stopping_campaign();
  const CampaignResult one = run_campaign(spec, one_thread());
  ASSERT_EQ(one.termination, Termination::stopped_early);
  // One shard alone (a job array of one task) is a shard too.
  expect_same_result(one, merge_shards(write_all(spec, 1)));
  std::filesystem::remove_all(root_);

  const std::vector<std::string> dirs = write_all(spec, 2);
  // Each shard ran all its samples: the stop rule needs every shard.
  const json meta = json::parse(std::ifstream(std::filesystem::path(dirs[0]) / "shard.json"));
  EXPECT_EQ(meta.at("samples_run").get<long long>(), spec.samples / 2);
  expect_same_result(one, merge_shards(dirs));
}

TEST_F(Shards, MergeRefusesShardsThatDoNotMakeOneCampaign) {
  const CampaignSpec spec = campaign_from_json(short_campaign(9));
  const std::vector<std::string> dirs = write_all(spec, 3);  // shards 2, 1, 0

  EXPECT_EQ(merge_error({dirs[0], dirs[1]}), "shard 0/3 is missing");
  EXPECT_EQ(merge_error({dirs[0], dirs[1], dirs[2], dirs[1]}),
            "shard 1/3 is given twice: '" + dirs[1] + "' and '" + dirs[1] + "'");

  json other = short_campaign(9);
  other["seed"] = 8;
  const std::string reseeded = write_shard(campaign_from_json(other), 0, 3, "reseeded");
  EXPECT_EQ(merge_error({dirs[0], dirs[1], reseeded}),
            "'" + reseeded + "' is a shard of a different campaign than '" + dirs[0] + "': /seed is 8 here and 7 in "
            "the first shard");

  const std::string split_in_two = write_shard(spec, 0, 2, "two");
  EXPECT_NE(merge_error({dirs[0], dirs[1], split_in_two}).find("the campaign was split differently"), std::string::npos);

  // Thread counts are how a shard ran, not what it is: they may differ.
  json threaded = short_campaign(9);
  threaded["threads"] = 2;
  const std::string with_threads = write_shard(campaign_from_json(threaded), 2, 3, "threaded");
  EXPECT_NO_THROW(merge_shards({with_threads, dirs[1], dirs[2]}));
}

TEST_F(Shards, MergeRefusesAnUnfinishedOrDamagedShard) {
  const CampaignSpec spec = campaign_from_json(short_campaign(9));
  const std::vector<std::string> dirs = write_all(spec, 3);

  RunOptions o = one_thread();
  o.shard = Shard{0, 3};
  std::atomic<bool> cancel{true};
  o.cancel = &cancel;
  const std::string interrupted = (root_ / "interrupted").string();
  write_shard_outputs(interrupted, run_campaign(spec, o), *o.shard);
  EXPECT_NE(merge_error({dirs[0], dirs[1], interrupted}).find("did not finish (interrupted, 0 of 3 samples): run shard 0/3 again"),
            std::string::npos);

  const std::filesystem::path bin = std::filesystem::path(dirs[2]) / "shard.bin";
  std::filesystem::resize_file(bin, std::filesystem::file_size(bin) - 1);
  EXPECT_NE(merge_error(dirs).find("does not match '" + bin.string() + "'"), std::string::npos);

  EXPECT_NE(merge_error({root_.string()}).find("cannot read shard description"), std::string::npos);
  std::ofstream(std::filesystem::path(dirs[1]) / "shard.json") << R"({"format": "something else"})";
  EXPECT_NE(merge_error(dirs).find("is not a shard description"), std::string::npos);
}

TEST(ParseShard, AcceptsIndexOverCountOnly) {
  const Shard s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"5/5", "-1/5", "1", "1/0", "a/b", "1/3x", "/3", "1/", ""})
    EXPECT_THROW(parse_shard(bad), SpecError) << bad;
}

// --- tuning across ranks -------------------------------------------------------

// A plant with a known optimum (as in optimizer_tune_test): the path of the
// search is the thing compared, not the physics.
SimResult bowl(const Scenario& s, const SimOptions&) {
  SimResult r;
  const double a = std::log(s.controller.gain("k1")[0] / 0.8), b = s.controller.gain("lambda")[0] - 2.5;
  r.metrics.max_error_after_settle = a * a + 0.1 * b * b + 0.01 * s.disturbance.amplitude[0];
  r.metrics.success = r.metrics.max_error_after_settle <= s.evaluation.tolerance;
  return r;
}

TuneSpec bowl_spec() {
  return tune_from_json(json::parse(R"({
    "campaign": {
      "scenario": {"simulation": {"duration": 0.01}, "evaluation": {"settle_time": 0.0}},
      "seed": 5,
      "dispersions": [{"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}]
    },
    "controller": "aftc",
    "parameters": [{"name": "k1", "low": 0.01, "high": 5, "scale": "log"}, {"name": "lambda", "low": 0.5, "high": 10}],
    "objective": {"metric": "max_error_after_settle", "aggregate": "cvar", "alpha": 0.75},
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 40,
    "train_samples": 300,
    "validation_samples": 64
  })"));
}

json comparable(const TuneResult& r) {
  json doc = tune_result_json(r);
  doc.erase("wall_s");
  for (json& h : doc.at("history")) h.erase("seconds");
  return doc;
}

TEST(Ranks, TuneFollowsTheOneProcessPath) {
  const TuneSpec spec = bowl_spec();
  TuneOptions base;
  base.simulator = bowl;
  base.threads = 1;
  const TuneResult one = tune(spec, base);
  ASSERT_GT(one.search.evaluations(), 5);
  ThreadRanks ranks(2);
  const auto results = ranks.run([&](Ranks& r) {
    TuneOptions o = base;
    o.ranks = &r;
    return tune(spec, o);
  });
  for (const TuneResult& r : results) EXPECT_EQ(comparable(one), comparable(r));
}

TEST(Ranks, TuneCancelledOnOneRankStopsEveryRankAtTheSameEvaluation) {
  const TuneSpec spec = bowl_spec();
  std::atomic<bool> yes{true}, no{false};
  ThreadRanks ranks(2);
  const auto results = ranks.run([&](Ranks& r) {
    TuneOptions o;
    o.simulator = bowl;
    o.threads = 1;
    o.ranks = &r;
    o.cancel = r.rank() == 1 ? &yes : &no;
    return tune(spec, o);
  });
  for (const TuneResult& r : results) {
    EXPECT_TRUE(r.cancelled);
    EXPECT_EQ(r.search.evaluations(), 0);
  }
  EXPECT_EQ(comparable(results[0]), comparable(results[1]));
}

// Multi-objective tuning across ranks: every rank runs the same pagmo search
// on the gathered values, so history, front and validation equal one process's.
SimResult tradeoff(const Scenario& s, const SimOptions& o) {
  SimResult r = bowl(s, o);
  r.metrics.max_torque = 100 * s.controller.gain("k1")[0] + s.disturbance.amplitude[0];
  return r;
}

TEST(Ranks, ParetoTuneFollowsTheOneProcessPath) {
  json doc = tune_to_json(bowl_spec());
  for (const char* key : {"objective", "algorithm", "max_evaluations", "local_algorithm", "xtol_abs", "ftol_rel",
                          "gradient_step", "algorithm_seed", "robust", "max_seconds"})
    doc.erase(key);
  doc["objectives"] = json::parse(R"([{"metric": "max_error_after_settle", "aggregate": "mean"},
                                      {"metric": "max_torque", "aggregate": "mean"}])");
  doc["population"] = 8;
  doc["generations"] = 3;
  doc["train_samples"] = 100;
  const TuneSpec spec = tune_from_json(doc);
  TuneOptions base;
  base.simulator = tradeoff;
  base.threads = 1;
  const auto comparable = [](const ParetoTuneResult& r) {
    json d = pareto_tune_result_json(r);
    d.erase("wall_s");
    for (json& h : d.at("history")) h.erase("seconds");
    return d;
  };
  const ParetoTuneResult one = pareto_tune(spec, base);
  ASSERT_TRUE(one.validated);
  ThreadRanks ranks(2);
  const auto results = ranks.run([&](Ranks& r) {
    TuneOptions o = base;
    o.ranks = &r;
    return pareto_tune(spec, o);
  });
  for (const ParetoTuneResult& r : results) EXPECT_EQ(comparable(one), comparable(r));
}

}  // namespace
}  // namespace ftclab
