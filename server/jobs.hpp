// Job kinds: what a job's spec is (exactly the CLI's document for that kind),
// how it is checked against the service's limits and normalised, how it runs
// on a worker, and how one of its samples is replayed for a trace.
//
//   simulate    spec: a scenario document        result: {"metrics": {...}} as `ftclab simulate` prints
//   montecarlo  spec: a campaign document        result: summary.json as `ftclab mc` writes, plus samples.csv
//   tune, compare, falsify: the optimizer's documents (available when the optimizer is built in)
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "server/errors.hpp"
#include "server/job_store.hpp"
#include "server/metrics.hpp"
#include "server/slurm_client.hpp"

namespace ftclab::server {

// The service's limits, checked when a spec is validated (and, for the body
// size and nesting, when a request is read). Configurable from `ftclab serve`.
struct Limits {
  long long max_samples = 1'000'000;      // campaign samples
  long long max_steps = 20'000'000;       // duration / dt of one simulation
  long long max_total_steps = 20'000'000'000;  // steps of all the simulations of one job, at the worst case
  double min_dt = 1e-6;                   // [s]
  int max_links = 20;                     // manipulator links
  long long max_evaluations = 100'000;    // tuning and falsification evaluations
  std::size_t max_body_bytes = 1 << 20;   // request body (413 above)
  std::size_t max_spec_bytes = 4 << 20;   // a normalised spec as stored and returned (its defaults written out)
  int max_json_depth = 64;                // nesting of a request body
  int max_queued = 100;                   // queued jobs (429 above)
  long long max_trace_rows = 200'000;     // rows of a replayed trace
  int max_concurrent_replays = 2;         // trace replays computing at once (429 above)
  std::size_t max_name_length = 200;      // a job's name
  long long max_job_memory = 4LL << 30;   // [bytes] a job's estimated peak (memory_estimate.hpp), and a trace replay's
};

// Whether this build can run jobs of the kind (tune, compare and falsify need the optimizer).
bool kind_available(JobKind kind);

// A validated, normalised spec: every key explicit, so that running it again
// gives the same result; `work_total` is what progress counts to, in `unit`s.
struct NormalisedSpec {
  nlohmann::json doc;
  long long work_total = 1;
  std::string unit;  // "simulations", "samples", "evaluations"
};

// Parses, validates (the core's rules and the limits) and normalises a spec.
// Throws SpecError with the JSON Pointer of the offending field of the spec.
// A campaign's "scenario_file" is refused: no request reads a server path.
NormalisedSpec normalise_spec(JobKind kind, const nlohmann::json& spec, const Limits& limits);

// The progress unit of a kind ("samples", ...).
const char* work_unit(JobKind kind);

// A running job's control block, shared by its worker and the HTTP handlers.
class JobControl {
 public:
  using Clock = std::chrono::steady_clock;
  JobControl(long long done_at_start, long long total)
      : done_(done_at_start), total_(total), done_at_start_(done_at_start), started_(Clock::now()) {}

  std::atomic<bool> stop{false};      // checked between simulations
  std::atomic<bool> shutdown{false};  // why it stops: the server stops (else the user cancelled)

  void add_done(long long n) { done_.fetch_add(n, std::memory_order_relaxed); }
  void set_done(long long n) { done_.store(n, std::memory_order_relaxed); }
  void set_total(long long n) { total_.store(n, std::memory_order_relaxed); }
  // The work an attempt found done (a campaign's resumed rows, in progress
  // units): the rate counts only what comes after it.
  void set_resumed(long long n) {
    done_at_start_.store(n, std::memory_order_relaxed);
    done_.store(n, std::memory_order_relaxed);
  }

  struct Snapshot {
    long long done, total;
    double rate;  // units per second over this attempt (resumed work not counted); 0 before any
  };
  Snapshot snapshot() const;

 private:
  std::atomic<long long> done_, total_, done_at_start_;
  Clock::time_point started_;
};

// About a minute of refusals at the workers' wake-ups (every 2 s at least).
constexpr int kEndRefusalsBeforeFailing = 30;

struct RunSettings {
  int threads = 0;              // OpenMP threads of a job whose spec says 0 (0: all cores)
  double flush_seconds = 0.25;  // campaign rows are committed at least this often
  int flush_samples = 256;      // and at least every this many samples
  ServiceMetrics* metrics = nullptr;  // counts the simulations run
  const SlurmClient* slurm = nullptr;  // montecarlo jobs run on Slurm (ftclab serve --executor slurm)
  // Refusals of a job's end by the store (WorkerPool::UnrecordedEnd) before
  // the job is recorded failed (store_error) instead, if the store takes that.
  int end_refusals_before_failing = kEndRefusalsBeforeFailing;
  // The data folder, whose path job-visible messages do not show (files in
  // it are named relative to it; the log has the whole path).
  std::string data_dir;
};

// `message` with the data folder's path taken out: "DIR/ftclab.db" becomes
// "ftclab.db", the folder itself "the data folder".
std::string relative_to_data(std::string message, const std::string& data_dir);

// How a run ended. `status` queued means: stopped by the server's shutdown,
// to be resumed at the next start.
struct JobOutcome {
  JobStatus status = JobStatus::failed;
  std::string result;  // the result document's exact text ("" for none)
  std::string brief;
  JobError error;
};

// Runs a claimed job to its end on the calling thread. Never throws: a
// failure is an outcome (the details of an unexpected one go to stderr).
JobOutcome run_job(const JobRecord& job, JobStore& store, JobControl& control, const RunSettings& settings);

// samples.csv of a campaign job: the header, then the stored rows in sample
// order, produced page by page through `write` (false from it stops).
// Throws ApiError 404 when the job is not a campaign.
void write_samples_csv(const JobRecord& job, JobStore& store, const std::function<bool(const std::string&)>& write);

// Replays sample `sample` of a job (simulate: sample 0, the scenario itself)
// with one controller ("" : the only one, or the scenario's) and returns
// {"sample", "controller", "metrics", "error", "columns", "data"}: the
// columnar trace of core/sim/trace.hpp. `every` > 0 overrides the scenario's
// record_every (the dynamics do not depend on it). Throws ApiError.
class ReplayCache;
nlohmann::json replay_trace(const JobRecord& job, long long sample, const std::string& controller, int every,
                            const Limits& limits, ReplayCache& cache);

// Parsed campaign specs and their samplers, kept for a few jobs so that
// successive replays of one campaign do not rebuild them.
class ReplayCache {
 public:
  explicit ReplayCache(std::size_t capacity = 4) : capacity_(capacity) {}
  struct Entry;
  std::shared_ptr<const Entry> get(const JobRecord& job);
  void forget(long long id);

 private:
  std::mutex mutex_;
  std::size_t capacity_;
  std::vector<std::pair<long long, std::shared_ptr<const Entry>>> entries_;  // most recent last
};

}  // namespace ftclab::server
