// The campaign runner: every sample's scenario is the campaign scenario with
// the sample's draws set at their JSON Pointers (SampleBuilder, through typed
// setters: no JSON round trip per sample), run once per controller
// (common random numbers: the controllers see the same samples). Samples run
// in parallel (OpenMP, dynamic schedule); each (sample, controller) result has
// its own pre-sized slot, so the results are bit-identical for any number of
// threads and any order.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/montecarlo/reliability.hpp"
#include "core/montecarlo/sample_builder.hpp"
#include "core/montecarlo/sampling.hpp"
#include "core/sim/simulate.hpp"

namespace ftclab {

class Ranks;  // core/montecarlo/ranks.hpp

// One (sample, controller) run. A sample whose scenario cannot be built, or a
// run that throws, has `error` set (its metrics are then meaningless).
struct RunRecord {
  Metrics metrics;
  std::string error;
  bool ok() const { return error.empty(); }
  // The one success rule of every statistic: a run with an error is no
  // success, so a controller whose runs fail can never look good.
  bool succeeded() const { return ok() && metrics.success; }
};

// Everything about sample i: its draws and one record per controller.
struct SampleOutcome {
  long long index = 0;
  std::vector<double> codes;  // draw codes, one per dispersion (dispersion.hpp)
  std::uint64_t noise_seed = 0;  // its /simulation/seed when the campaign draws one
  std::vector<RunRecord> runs;   // one per spec.controllers entry
  bool interrupted = false;      // a run was cut short by a cancel request: not a finished sample, never kept
};

// One simulated point of a subset or importance estimator: its row of
// samples.csv. index counts the controller's simulations in the order the
// estimator asked for them (level 0 / stage 0, indices [0, N), are the same
// points for every controller).
struct ReliabilityRow {
  long long index = 0;
  int level = 0;              // subset level, or importance stage (the final stage: max_stages)
  std::vector<double> codes;  // draw codes, one per dispersion
  RunRecord run;
  double response = 0;        // the limit state's metric (+inf: failure without a value)
};

// A subset or importance row's place among all the campaign's rows (the job
// store's key): controller-major, the controller's rows spec.samples (its
// budget) apart, so that key order is samples.csv's order.
inline long long reliability_row_key(const CampaignSpec& spec, std::size_t controller, long long index) {
  return static_cast<long long>(controller) * spec.samples + index;
}

struct CampaignProgress {
  long long samples_done = 0;
  long long samples_total = 0;  // spec.samples (an early stop ends sooner)
  long long runs_done = 0;
  double elapsed_s = 0.0;
  bool finished = false;  // the last call, after the campaign ended
};

enum class Termination { completed, stopped_early, interrupted };
const char* to_string(Termination t);

// Shard i of N holds the samples whose index is i modulo N (batch schedulers:
// one job per shard, then core/distributed/shard_files.hpp merges them).
struct Shard {
  long long index = 0, count = 1;
  bool whole() const { return count == 1; }
  bool holds(long long sample) const { return sample % count == index; }
};

// The simulator the runner calls (simulate by default); tests inject faults.
using Simulator = std::function<SimResult(const Scenario&, const SimOptions&)>;

struct RunOptions {
  int threads = 0;                          // > 0 overrides spec.threads; both 0: OpenMP's default
  const std::atomic<bool>* cancel = nullptr;  // checked before each sample starts and every kCancelCheckSteps steps of a run
  // Called after samples finish, from a worker thread, never concurrently,
  // and skipped while another call is running; then once with `finished`
  // from the calling thread. Exceptions are swallowed.
  std::function<void(const CampaignProgress&)> progress;
  // Empty: the lane batches of core/loop (simulate_batch), whose results
  // are those of ftclab::simulate. A simulator given here runs every
  // scenario alone.
  Simulator simulator;
  // Told the number of simulations each time some finish (the service's
  // counters), from worker threads, possibly concurrently. Exceptions are swallowed.
  std::function<void(long long runs)> count_runs;
  // Resuming: samples finished by an earlier run of the same spec (each index
  // in [0, spec.samples) at most once, any order). They are not run again and
  // enter the result, the progress counts and the early-stop rule as if they
  // had just run, so the result equals an uninterrupted run's. An entry that
  // does not fit the spec makes run_campaign throw std::invalid_argument.
  const std::vector<SampleOutcome>* resume_from = nullptr;
  // Called once per newly finished sample (not the resumed ones), from the
  // worker thread that ran it, never concurrently. Exceptions are swallowed.
  std::function<void(const SampleOutcome&)> on_sample;
  // Only this shard's samples run, all of them (also for a shard 0/1): the
  // early-stop rule is left to the merge, which sees every shard (early_stop_end).
  std::optional<Shard> shard;
  // subset, importance: the rows an earlier run of the same spec simulated,
  // per controller (rows[c]: a prefix of controller c's rows, in index
  // order). The estimator gets their stored responses instead of running them
  // again (each row's draws are checked against the point asked for), so the
  // estimate equals an uninterrupted run's; a row that does not fit makes
  // run_campaign throw std::invalid_argument. resume_from is not used then.
  const std::vector<std::vector<ReliabilityRow>>* resume_rows = nullptr;
  // subset, importance: called once per newly simulated row (not the resumed
  // ones), in index order, from the calling thread, once its batch finished.
  // Exceptions are swallowed.
  std::function<void(std::size_t controller, const ReliabilityRow&)> on_row;
  // Split the samples across these processes (every rank calls run_campaign
  // with the same spec and options; each returns the whole result). Samples
  // are exchanged in rounds of kRoundPerRank samples per rank; progress is
  // then reported once per round, with every rank's samples counted. A
  // subset or importance campaign splits each batch of points its estimator
  // asks for (point k of batch b on rank (k + b) % size) and exchanges the
  // runs before the estimator sees them.
  Ranks* ranks = nullptr;
};

constexpr long long kRoundPerRank = 128;

// A controller's estimate and every row it simulated.
struct ControllerReliability {
  ReliabilityEstimate estimate;
  std::vector<ReliabilityRow> rows;
  bool finished = false;  // false: interrupted before its estimate
};

struct CampaignResult {
  CampaignSpec spec;
  std::vector<SampleOutcome> samples;  // the finished samples, by index
  Termination termination = Termination::completed;
  long long samples_planned = 0;  // spec.samples
  int threads = 1;                // threads used (per process)
  int processes = 1;              // MPI ranks, or the shards merged
  double wall_s = 0.0;
  long long resumed_samples = 0;  // of `samples`, taken from RunOptions::resume_from (not run by this attempt)
  long long resumed_rows = 0;     // subset, importance: rows taken from RunOptions::resume_rows
  // subset, importance: one per controller. `samples` then holds level 0's
  // (stage 0's) points, common to the controllers, for the plain statistics.
  std::vector<ControllerReliability> reliability;
  bool partial() const { return termination == Termination::interrupted; }
  long long runs() const;    // finished (sample, controller) runs
  long long errors() const;  // runs with an error
  long long runs_this_attempt() const;  // runs() less the resumed samples' runs: what wall_s was spent on
  // "completed: 1000 of 1000 samples x 3 controllers = 3000 runs in 12.3 s (243 sims/s, 2 threads), 2 errors";
  // a resumed run says how many runs it resumed and rates only its own.
  std::string brief() const;
};

// Builds sample i's scenario (without running it): the normalised scenario
// with the draws set and, when drawn, its noise seed, validated. Throws
// SpecError when the combination of draws is not a valid scenario. Reads the
// campaign's scenario each call: a campaign builds its samples with one
// SampleBuilder (sample_builder.hpp).
Scenario sample_scenario(const CampaignSpec& spec, const double* codes, std::uint64_t noise_seed);

// Draws and runs sample i for every controller of the spec; never throws for
// a bad sample: errors are recorded per run. The draws do not depend on the
// controllers, so a copy of the spec with fewer controllers replays the same
// sample. When `results` is given it receives each run's full SimResult (with
// the trace when options.record_trace), empty for a run with an error.
SampleOutcome run_sample(const CampaignSpec& spec, const Sampler& sampler, long long i,
                         const SimOptions& options = {}, const Simulator& simulator = {},
                         std::vector<SimResult>* results = nullptr);
// The same with the spec's samples built by `samples` (SampleBuilder(spec)).
SampleOutcome run_sample(const CampaignSpec& spec, const SampleBuilder& samples, const Sampler& sampler, long long i,
                         const SimOptions& options = {}, const Simulator& simulator = {},
                         std::vector<SimResult>* results = nullptr);

// run_sample for several samples at once: their runs go through
// simulate_batch (SIMD lanes) unless a simulator is given. The outcomes are
// those of run_sample, sample by sample.
std::vector<SampleOutcome> run_samples(const CampaignSpec& spec, const Sampler& sampler,
                                       const std::vector<long long>& indices, const SimOptions& options = {},
                                       const Simulator& simulator = {});
std::vector<SampleOutcome> run_samples(const CampaignSpec& spec, const SampleBuilder& samples, const Sampler& sampler,
                                       const std::vector<long long>& indices, const SimOptions& options = {},
                                       const Simulator& simulator = {});

// Runs `count` scenarios once each (scenario(i) builds the i-th), in
// parallel like a campaign's samples, with options.threads (0: OpenMP's
// default), options.cancel and options.simulator. A scenario that cannot be
// built, or a run that throws, has its error set. Returns false when a cancel
// request came before every run finished (`out` is then incomplete). With
// Validated::yes every scenario(i) has passed validate() (SampleBuilder's) and
// is not checked again.
bool run_scenarios(std::size_t count, const std::function<Scenario(std::size_t)>& scenario, const RunOptions& options,
                   std::vector<RunRecord>& out, Validated validated = Validated::no);

// Where a campaign whose samples [0, n) all finished stops under the
// early-stop rule: the first block end where the rule is met (or n). Samples
// at and after it are not part of the result.
long long early_stop_end(const CampaignSpec& spec, const std::vector<SampleOutcome>& by_index);

// Runs the campaign. Early stop (spec.stop.ci_halfwidth > 0) is decided after
// blocks of spec.stop.check_every samples, once every controller's Wilson 95%
// success interval (over its runs without error) has a half-width at most the
// target, so the stop point does not depend on timing. A cancel request
// finishes the samples in flight and returns the finished ones (partial).
// Throws only for an invalid spec (std::invalid_argument from the sampler).
CampaignResult run_campaign(const CampaignSpec& spec, const RunOptions& options = {});

}  // namespace ftclab
