#include "server/slurm_campaign.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "core/distributed/shard_files.hpp"
#include "core/montecarlo/campaign_spec.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/sample_codec.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_text.hpp"
#include "core/util/storage_error.hpp"

namespace ftclab::server {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kArtifact = "slurm";
constexpr std::size_t kImportBatch = 512;

// What the server knows of a job's Slurm work; stored as the "slurm" artifact
// after every change, so that a restarted server carries on from it.
struct State {
  std::string dir;                  // the job's folder in the workdir, new for every fresh start
  std::string name;                 // the Slurm job name of all its jobs (scancel --name finds strays)
  int shards = 0;
  std::vector<std::string> tasks;   // each shard's current Slurm id ("123_4")
  std::vector<int> submissions;     // each shard's submissions so far
  std::string merge;                // the merge job's id ("" until submitted)
  int merge_failures = 0;
  std::vector<std::string> jobs;    // every Slurm job id submitted, in order

  json to_json() const {
    return {{"dir", dir},     {"name", name},   {"shards", shards},
            {"tasks", tasks}, {"submissions", submissions}, {"merge", merge},
            {"merge_failures", merge_failures}, {"jobs", jobs}};
  }
  static State from_json(const json& j) {
    State s;
    s.dir = j.at("dir");
    s.name = j.at("name");
    s.shards = j.at("shards");
    s.tasks = j.at("tasks").get<std::vector<std::string>>();
    s.submissions = j.at("submissions").get<std::vector<int>>();
    s.merge = j.at("merge");
    s.merge_failures = j.at("merge_failures");
    s.jobs = j.at("jobs").get<std::vector<std::string>>();
    return s;
  }
};

std::string shard_dir(const State& s, int i) { return (fs::path(s.dir) / ("shard-" + std::to_string(i))).string(); }
std::string merged_dir(const State& s) { return (fs::path(s.dir) / "merged").string(); }
// shard.json is written last: it says whether the shard ran every sample of
// its own (a shard stopped by SIGTERM writes "interrupted"); -1 while it has
// none or is not complete, else its sample count.
long long completed_shard_samples(const State& s, int i) {
  const fs::path meta = fs::path(shard_dir(s, i)) / "shard.json";
  std::error_code ec;
  if (!fs::exists(meta, ec)) return -1;
  try {
    std::ifstream f(meta);
    const json j = json::parse(f);
    if (j.at("termination").get<std::string>() != "completed") return -1;
    return j.at("samples_run").get<long long>();
  } catch (const std::exception&) {
    return -1;
  }
}
bool shard_done(const State& s, int i) { return completed_shard_samples(s, i) >= 0; }
// summary.json is written last: its presence means the merged folder is whole.
bool merge_done(const State& s) { return fs::exists(fs::path(merged_dir(s)) / "summary.json"); }

std::string log_tail(const std::string& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) return "";
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (text.size() > 400) text = "..." + text.substr(text.size() - 400);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

class Campaign {
 public:
  Campaign(const JobRecord& job, JobStore& store, JobControl& control, const SlurmClient& slurm, ServiceMetrics* metrics)
      : job_(job),
        store_(store),
        control_(control),
        slurm_(slurm),
        metrics_(metrics),
        spec_(campaign_from_json(json::parse(job.spec))) {}

  JobOutcome run() {
    try {
      return follow();
    } catch (const StorageError&) {  // reported by its own code (run_job); what runs is cancelled first
      slurm_.cancel(state_.jobs);
      throw;
    } catch (const std::exception& e) {  // sbatch refused, a shard folder unreadable, the store: cancel what runs
      return failed(e.what());
    }
  }

 private:
  JobOutcome follow() {
    if (const auto saved = store_.artifact(job_.id, kArtifact)) state_ = State::from_json(json::parse(*saved));
    else start();
    submit_missing();
    control_.set_total(spec_.samples);
    for (;;) {
      if (control_.stop.load()) return stopped();
      long long samples_done = 0;
      std::vector<int> waiting;
      for (int i = 0; i < state_.shards; ++i) {
        const long long n = completed_shard_samples(state_, i);
        if (n >= 0) {
          samples_done += n;
        } else {
          waiting.push_back(i);
        }
      }
      control_.set_done(samples_done);
      if (!waiting.empty()) {
        if (auto failure = follow_shards(waiting)) return failed(*failure);
      } else if (merge_done(state_)) {
        return import();
      } else if (auto failure = follow_merge()) {
        return failed(*failure);
      }
      pause();
    }
  }

  // The poll period, cut short by a cancel or a shutdown.
  void pause() const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(slurm_.options().poll_seconds);
    while (!control_.stop.load() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  // A new folder (a retried job's old one may still be written by strays) with
  // the spec; the state is stored before the first sbatch, so that a server
  // killed during it finds the name to cancel strays by.
  void start() {
    const auto stamp = std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::system_clock::now().time_since_epoch()).count();
    const std::string base = store_.store_id() + "-job-" + std::to_string(job_.id) + "-" + std::to_string(stamp);
    const fs::path dir = fs::path(slurm_.options().workdir) / base;
    fs::create_directories(dir / "logs");
    write_file_atomic((dir / "spec.json").string(), json_text(campaign_to_json(spec_), 2) + "\n");
    state_.dir = dir.string();
    state_.name = "ftclab-" + base;
    state_.shards = static_cast<int>(std::max<long long>(1, std::min<long long>(slurm_.options().shards, spec_.samples)));
    save();
  }

  // The array and the merge, unless stored already. No array stored: a server
  // killed inside that sbatch may have submitted one anyway; cancel it by name.
  void submit_missing() {
    if (state_.tasks.empty()) {
      slurm_.cancel_named(state_.name);
      const std::string array = slurm_.submit(shard_args("0-" + std::to_string(state_.shards - 1)), shard_command());
      state_.jobs.push_back(array);
      for (int i = 0; i < state_.shards; ++i) state_.tasks.push_back(array + "_" + std::to_string(i));
      state_.submissions.assign(static_cast<std::size_t>(state_.shards), 1);
      save();
    }
    if (state_.merge.empty()) submit_merge();
  }

  std::vector<std::string> shard_args(const std::string& indices) const {
    const SlurmOptions& o = slurm_.options();
    return {"--job-name=" + state_.name, "--array=" + indices,
            "--cpus-per-task=" + std::to_string(o.cpus_per_task),
            "--output=" + (fs::path(state_.dir) / "logs" / "shard-%a.log").string()};
  }

  // SLURM_ARRAY_TASK_ID is the shard index, also in a one-task resubmission (--array=i).
  std::string shard_command() const {
    const SlurmOptions& o = slurm_.options();
    return shell_quote(o.executable) + " mc " + shell_quote(state_.dir + "/spec.json") + " --shard \"$SLURM_ARRAY_TASK_ID\"/" +
           std::to_string(state_.shards) + " --out " + shell_quote(state_.dir) + "/shard-\"$SLURM_ARRAY_TASK_ID\" --threads " +
           std::to_string(o.cpus_per_task) + " --quiet";
  }

  // The merge waits for the shards still to finish (a finished one may be forgotten by Slurm already).
  void submit_merge() {
    std::string after;
    for (int i = 0; i < state_.shards; ++i)
      if (!shard_done(state_, i)) after += ":" + state_.tasks[static_cast<std::size_t>(i)];
    std::string command = shell_quote(slurm_.options().executable) + " merge";
    for (int i = 0; i < state_.shards; ++i) command.append(" ").append(shell_quote(shard_dir(state_, i)));
    command.append(" --out ").append(shell_quote(merged_dir(state_)));
    // A shard that fails makes the dependency unsatisfiable: Slurm then cancels the merge.
    std::vector<std::string> args = {"--job-name=" + state_.name, "--cpus-per-task=1", "--kill-on-invalid-dep=yes",
                                     "--output=" + (fs::path(state_.dir) / "logs" / "merge.log").string()};
    if (!after.empty()) args.push_back("--dependency=afterok" + after);
    state_.merge = slurm_.submit(args, command);
    state_.jobs.push_back(state_.merge);
    save();
  }

  void save() { store_.put_artifact(job_.id, kArtifact, json_text(state_.to_json(), 2)); }

  // Resubmits the waiting shards Slurm has given up on; a failure message when one is out of retries.
  std::optional<std::string> follow_shards(const std::vector<int>& waiting) {
    std::vector<std::string> ids;
    for (int i : waiting) ids.push_back(state_.tasks[static_cast<std::size_t>(i)]);
    const auto states = slurm_.states(ids);
    bool resubmitted = false;
    for (int i : waiting) {
      const SlurmJobState& st = states.at(state_.tasks[static_cast<std::size_t>(i)]);
      if (st.state == SlurmState::pending || st.state == SlurmState::running) continue;
      if (shard_done(state_, i)) continue;  // finished between the two looks
      const std::string why = "shard " + std::to_string(i) + "/" + std::to_string(state_.shards) + " (Slurm job " +
                              state_.tasks[static_cast<std::size_t>(i)] + ") " +
                              (st.state == SlurmState::completed ? "ended without its outputs" : st.detail);
      int& n = state_.submissions[static_cast<std::size_t>(i)];
      if (n > slurm_.options().max_retries) {
        const std::string tail = log_tail((fs::path(state_.dir) / "logs" / ("shard-" + std::to_string(i) + ".log")).string());
        return why + " after " + std::to_string(n) + " submissions" + (tail.empty() ? "" : "; its log ends: " + tail);
      }
      std::error_code ec;
      fs::remove_all(shard_dir(state_, i), ec);  // an interrupted shard's outputs
      const std::string id = slurm_.submit(shard_args(std::to_string(i)), shard_command());
      state_.tasks[static_cast<std::size_t>(i)] = id + "_" + std::to_string(i);
      state_.jobs.push_back(id);
      ++n;
      save();
      resubmitted = true;
    }
    if (resubmitted) {  // the old merge waits on a shard that failed: never runs
      slurm_.cancel({state_.merge});
      submit_merge();
    }
    return std::nullopt;
  }

  // Every shard is done: the merge runs, or (failed, or cancelled by Slurm
  // because a shard it waited for failed after writing whole outputs) is submitted again.
  std::optional<std::string> follow_merge() {
    const SlurmJobState st = slurm_.states({state_.merge}).at(state_.merge);
    const bool stuck = st.state == SlurmState::pending && st.detail.find("DependencyNeverSatisfied") != std::string::npos;
    if ((st.state == SlurmState::pending && !stuck) || st.state == SlurmState::running || merge_done(state_))
      return std::nullopt;
    if (stuck) slurm_.cancel({state_.merge});
    if (++state_.merge_failures > slurm_.options().max_retries) {
      const std::string tail = log_tail((fs::path(state_.dir) / "logs" / "merge.log").string());
      return "the merge (Slurm job " + state_.merge + ") " + st.detail + (tail.empty() ? "" : "; its log ends: " + tail);
    }
    submit_merge();
    return std::nullopt;
  }

  std::vector<std::string> shard_dirs() const {
    std::vector<std::string> dirs;
    for (int i = 0; i < state_.shards; ++i) dirs.push_back(shard_dir(state_, i));
    return dirs;
  }

  // Stores the rows not stored yet (a server killed while importing stored some).
  void store_rows(const std::vector<SampleOutcome>& samples) {
    std::set<long long> stored;
    store_.read_samples(job_.id, 0, LLONG_MAX, [&](long long index, const std::string&) { stored.insert(index); });
    long long count = static_cast<long long>(stored.size());
    std::vector<std::pair<long long, std::string>> batch;
    for (const SampleOutcome& s : samples) {
      if (stored.count(s.index)) continue;
      batch.emplace_back(s.index, encode_sample(s));
      if (metrics_) metrics_->add_simulations(static_cast<long long>(s.runs.size()));
      if (batch.size() >= kImportBatch) {
        count += static_cast<long long>(batch.size());
        store_.append_samples(job_.id, batch, count);
        batch.clear();
      }
    }
    if (!batch.empty()) store_.append_samples(job_.id, batch, count + static_cast<long long>(batch.size()));
  }

  // The shards merged as `ftclab merge` merges them (early stop included).
  JobOutcome import() {
    const CampaignResult r = merge_shards(shard_dirs());
    store_rows(r.samples);
    control_.set_done(static_cast<long long>(r.samples.size()));
    return {JobStatus::succeeded, json_text(summary_json(r), 2) + "\n", r.brief() + " (Slurm, " + std::to_string(state_.shards) + " shards)", {}};
  }

  // The server stops: the Slurm jobs run on and the next start re-attaches.
  // The user cancels: scancel, and the finished shards' rows are kept.
  JobOutcome stopped() {
    if (control_.shutdown.load()) return {JobStatus::queued, "", "", {}};
    const bool cancelled = slurm_.cancel(state_.jobs);
    CampaignResult r;
    r.spec = spec_;
    r.samples_planned = spec_.samples;
    r.termination = Termination::interrupted;
    r.processes = state_.shards;
    for (int i = 0; i < state_.shards; ++i)
      if (shard_done(state_, i))
        try {
          for (SampleOutcome& s : read_shard_samples(shard_dir(state_, i))) r.samples.push_back(std::move(s));
        } catch (const std::exception&) {
          // a shard folder that does not read back: its rows are not kept
        }
    std::sort(r.samples.begin(), r.samples.end(), [](const SampleOutcome& a, const SampleOutcome& b) { return a.index < b.index; });
    store_rows(r.samples);
    return {JobStatus::cancelled, json_text(summary_json(r), 2) + "\n",
            r.brief() + (cancelled ? "" : " (scancel did not answer: its Slurm jobs may still run)"), {}};
  }

  JobOutcome failed(const std::string& why) {
    const bool cancelled = slurm_.cancel(state_.jobs);
    return {JobStatus::failed, "", "",
            {"slurm_failed", why + (cancelled ? "" : " (scancel did not answer: its Slurm jobs may still run)"), ""}};
  }

  const JobRecord& job_;
  JobStore& store_;
  JobControl& control_;
  const SlurmClient& slurm_;
  ServiceMetrics* metrics_;
  CampaignSpec spec_;
  State state_;
};

}  // namespace

JobOutcome run_montecarlo_on_slurm(const JobRecord& job, JobStore& store, JobControl& control, const SlurmClient& slurm,
                                   ServiceMetrics* metrics) {
  return Campaign(job, store, control, slurm, metrics).run();
}

json slurm_executor_json(JobStore& store, long long job_id) {
  const auto saved = store.artifact(job_id, kArtifact);
  if (!saved) return nullptr;
  const State s = State::from_json(json::parse(*saved));
  return {{"kind", "slurm"}, {"jobs", s.jobs}, {"workdir", s.dir}, {"shards", s.shards}};
}

}  // namespace ftclab::server
