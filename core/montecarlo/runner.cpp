#include "core/montecarlo/runner.hpp"

#include <algorithm>
#include <cstdio>
#include <mutex>

#include <omp.h>

#include "core/loop/lane_simulate.hpp"
#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/ranks.hpp"
#include "core/montecarlo/reliability_campaign.hpp"
#include "core/montecarlo/sample_slots.hpp"
#include "core/montecarlo/statistics.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

// A sample that failed outside any run (should not happen: run_sample records
// its errors; this is the last line so that nothing leaves the OpenMP region).
SampleOutcome failed_sample(const CampaignSpec& spec, long long i, const std::string& message) {
  SampleOutcome out;
  out.index = i;
  out.codes.assign(spec.dispersions.size(), 0.0);
  out.runs.resize(spec.controllers.size());
  for (RunRecord& r : out.runs) r.error = message;
  return out;
}

// Whether every controller's success interval over samples[0, end) is narrow enough:
// the interval summary.json reports, where a run with an error is no success.
// `slots[i]` for i < end: every sample finished (a vector by index, or SampleSlots).
template <class Slots>
bool stop_rule_met(const CampaignSpec& spec, const Slots& slots, long long end) {
  for (std::size_t c = 0; c < spec.controllers.size(); ++c) {
    long long successes = 0;
    for (long long i = 0; i < end; ++i) {
      const RunRecord& r = slots[i].runs[c];
      successes += r.succeeded() ? 1 : 0;
    }
    const Interval ci = wilson_interval(successes, end);
    if (!(ci.halfwidth() <= spec.stop.ci_halfwidth)) return false;
  }
  return true;
}

}  // namespace

const char* to_string(Termination t) {
  switch (t) {
    case Termination::completed: return "completed";
    case Termination::stopped_early: return "stopped_early";
    case Termination::interrupted: return "interrupted";
  }
  return "unknown";
}

long long CampaignResult::runs() const {
  if (spec.estimator.reliability()) {
    long long n = 0;
    for (const ControllerReliability& c : reliability) n += static_cast<long long>(c.rows.size());
    return n;
  }
  return static_cast<long long>(samples.size() * spec.controllers.size());
}

long long CampaignResult::runs_this_attempt() const {
  if (spec.estimator.reliability()) return runs() - resumed_rows;
  return runs() - resumed_samples * static_cast<long long>(spec.controllers.size());
}

long long CampaignResult::errors() const {
  long long e = 0;
  if (spec.estimator.reliability()) {
    for (const ControllerReliability& c : reliability)
      for (const ReliabilityRow& r : c.rows) e += r.run.ok() ? 0 : 1;
    return e;
  }
  for (const SampleOutcome& s : samples)
    for (const RunRecord& r : s.runs) e += r.ok() ? 0 : 1;
  return e;
}

std::string CampaignResult::brief() const {
  char buf[256];
  const double rate = wall_s > 0 ? static_cast<double>(runs_this_attempt()) / wall_s : 0.0;
  const std::string where = processes > 1 ? std::to_string(processes) + " processes x " + std::to_string(threads) + " threads"
                                          : std::to_string(threads) + " threads";
  if (spec.estimator.reliability()) {
    std::snprintf(buf, sizeof buf, "%s: %s estimator, %zu controllers, %lld runs (budget %lld per controller) in %.1f s (%.0f sims/s, %s), %lld errors",
                  to_string(termination), to_string(spec.estimator.method), spec.controllers.size(), runs(), samples_planned,
                  wall_s, rate, where.c_str(), errors());
    return buf;
  }
  char resumed[96] = "";
  if (resumed_samples > 0)
    std::snprintf(resumed, sizeof resumed, " (%lld resumed, %lld run now)", runs() - runs_this_attempt(), runs_this_attempt());
  std::snprintf(buf, sizeof buf, "%s: %zu of %lld samples x %zu controllers = %lld runs%s in %.1f s (%.0f sims/s, %s), %lld errors",
                to_string(termination), samples.size(), samples_planned, spec.controllers.size(), runs(), resumed, wall_s,
                rate, where.c_str(), errors());
  return buf;
}

Scenario sample_scenario(const CampaignSpec& spec, const double* codes, std::uint64_t noise_seed) {
  return SampleBuilder(spec).build(codes, noise_seed);
}

SampleOutcome run_sample(const CampaignSpec& spec, const Sampler& sampler, long long i, const SimOptions& options,
                         const Simulator& simulator, std::vector<SimResult>* results) {
  return run_sample(spec, SampleBuilder(spec), sampler, i, options, simulator, results);
}

SampleOutcome run_sample(const CampaignSpec& spec, const SampleBuilder& samples, const Sampler& sampler, long long i,
                         const SimOptions& options, const Simulator& simulator, std::vector<SimResult>* results) {
  SampleOutcome out;
  out.index = i;
  out.codes.assign(spec.dispersions.size(), 0.0);
  out.runs.resize(spec.controllers.size());
  if (results) results->assign(spec.controllers.size(), SimResult{});
  std::string build_error;
  Scenario base;
  try {
    draw_sample(spec, sampler, i, out.codes.data());
    if (spec.draws_noise_seed()) out.noise_seed = sample_noise_seed(spec.seed, i);
    base = samples.build(out.codes.data(), out.noise_seed);
  } catch (const std::exception& e) {
    build_error = message_of(e);
  }
  for (std::size_t c = 0; c < spec.controllers.size(); ++c) {
    RunRecord& rec = out.runs[c];
    if (!build_error.empty()) {
      rec.error = build_error;
      continue;
    }
    try {
      const Scenario s = campaign_scenario_for(base, spec.controllers[c]);
      SimResult r = simulator ? simulator(s, options) : simulate_validated(s, options);
      if (r.interrupted) {
        out.interrupted = true;
        return out;
      }
      rec.metrics = r.metrics;
      if (results) (*results)[c] = std::move(r);
    } catch (const std::exception& e) {
      rec.error = message_of(e);
    } catch (...) {
      rec.error = "unknown exception";
    }
  }
  return out;
}

std::vector<SampleOutcome> run_samples(const CampaignSpec& spec, const Sampler& sampler,
                                       const std::vector<long long>& indices, const SimOptions& options,
                                       const Simulator& simulator) {
  return run_samples(spec, SampleBuilder(spec), sampler, indices, options, simulator);
}

std::vector<SampleOutcome> run_samples(const CampaignSpec& spec, const SampleBuilder& samples, const Sampler& sampler,
                                       const std::vector<long long>& indices, const SimOptions& options,
                                       const Simulator& simulator) {
  std::vector<SampleOutcome> outs;
  if (simulator) {
    for (long long i : indices) outs.push_back(run_sample(spec, samples, sampler, i, options, simulator));
    return outs;
  }
  const std::size_t count = indices.size();
  outs.resize(count);
  std::vector<Scenario> bases(count);
  std::vector<std::string> build_errors(count);
  for (std::size_t j = 0; j < count; ++j) {
    SampleOutcome& out = outs[j];
    out.index = indices[j];
    out.codes.assign(spec.dispersions.size(), 0.0);
    out.runs.resize(spec.controllers.size());
    try {
      draw_sample(spec, sampler, out.index, out.codes.data());
      if (spec.draws_noise_seed()) out.noise_seed = sample_noise_seed(spec.seed, out.index);
      bases[j] = samples.build(out.codes.data(), out.noise_seed);
    } catch (const std::exception& e) {
      build_errors[j] = message_of(e);
    }
  }
  for (std::size_t c = 0; c < spec.controllers.size(); ++c) {
    std::vector<Scenario> scenarios;
    std::vector<std::size_t> of;  // scenarios[k] is sample of[k]'s
    scenarios.reserve(count);
    for (std::size_t j = 0; j < count; ++j) {
      RunRecord& rec = outs[j].runs[c];
      if (!build_errors[j].empty()) {
        rec.error = build_errors[j];
        continue;
      }
      try {
        scenarios.push_back(campaign_scenario_for(bases[j], spec.controllers[c]));
        of.push_back(j);
      } catch (const std::exception& e) {
        rec.error = message_of(e);
      }
    }
    std::vector<const Scenario*> pointers;
    for (const Scenario& s : scenarios) pointers.push_back(&s);
    // Each sample was validated when built; a contender changes only its
    // controller, whose gains campaign_scenario_for checked.
    std::vector<BatchRun> runs = simulate_batch(pointers, options, active_simd_target(), Validated::yes);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      SampleOutcome& out = outs[of[k]];
      if (runs[k].result.interrupted) out.interrupted = true;
      out.runs[c].error = std::move(runs[k].error);
      out.runs[c].metrics = std::move(runs[k].result.metrics);
    }
  }
  return outs;
}

namespace {

// Samples [begin, end) of which every `step`-th (from begin) runs here, cut
// into batches of at most kBatchLanes such samples, small enough that every
// thread gets work. Batch b is computed when it runs: nothing is allocated
// per sample.
struct BatchPlan {
  long long begin = 0, end = 0, step = 1, size = 1;
  long long count() const { return (end - begin + size * step - 1) / (size * step); }
  long long first(long long b) const { return begin + b * size * step; }
  long long last(long long b) const { return std::min(end, first(b) + size * step); }  // exclusive
};

BatchPlan plan_batches(long long begin, long long end, long long step, int threads) {
  BatchPlan p{begin, end, std::max(1LL, step), 1};
  const long long here = (end - begin + p.step - 1) / p.step;
  const long long per_thread = (here + threads - 1) / std::max(1, threads);
  p.size = std::clamp<long long>(per_thread, 1, kBatchLanes);
  return p;
}

void report_runs(const RunOptions& options, long long runs) {
  if (!options.count_runs || runs == 0) return;
  try {
    options.count_runs(runs);
  } catch (...) {
  }
}

}  // namespace

bool run_scenarios(std::size_t count, const std::function<Scenario(std::size_t)>& scenario, const RunOptions& options,
                   std::vector<RunRecord>& out, Validated validated) {
  out.assign(count, RunRecord{});
  std::vector<char> finished(count, 0);
  SimOptions sim;
  sim.cancel = options.cancel;
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const BatchPlan plan = plan_batches(0, static_cast<long long>(count), 1, threads);
  const long long nb = plan.count();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long long b = 0; b < nb; ++b) {
    if (options.cancel && options.cancel->load()) continue;
    try {  // nothing may leave the parallel region: a failure here leaves its cases unfinished
      std::vector<Scenario> scenarios;
      std::vector<std::size_t> of;
      for (long long i = plan.first(b); i < plan.last(b); ++i) {
        const auto k = static_cast<std::size_t>(i);
        try {
          scenarios.push_back(scenario(k));
          of.push_back(k);
        } catch (const std::exception& e) {
          out[k].error = message_of(e);
          finished[k] = 1;
        } catch (...) {
          out[k].error = "unknown exception";
          finished[k] = 1;
        }
      }
      long long runs = 0;
      if (options.simulator) {
        for (std::size_t j = 0; j < scenarios.size(); ++j) {
          RunRecord& rec = out[of[j]];
          try {
            const SimResult r = options.simulator(scenarios[j], sim);
            if (r.interrupted) continue;
            rec.metrics = r.metrics;
          } catch (const std::exception& e) {
            rec.error = message_of(e);
          } catch (...) {
            rec.error = "unknown exception";
          }
          finished[of[j]] = 1;
          ++runs;
        }
      } else {
        std::vector<const Scenario*> pointers;
        for (const Scenario& s : scenarios) pointers.push_back(&s);
        std::vector<BatchRun> results = simulate_batch(pointers, sim, active_simd_target(), validated);
        for (std::size_t j = 0; j < results.size(); ++j) {
          if (results[j].result.interrupted) continue;
          out[of[j]].metrics = std::move(results[j].result.metrics);
          out[of[j]].error = std::move(results[j].error);
          finished[of[j]] = 1;
          ++runs;
        }
      }
      report_runs(options, runs);
    } catch (...) {
    }
  }
  return std::all_of(finished.begin(), finished.end(), [](char f) { return f != 0; });
}

long long early_stop_end(const CampaignSpec& spec, const std::vector<SampleOutcome>& by_index) {
  const auto n = static_cast<long long>(by_index.size());
  if (spec.stop.ci_halfwidth <= 0) return n;
  for (long long end = spec.stop.check_every; end < n; end += spec.stop.check_every)
    if (stop_rule_met(spec, by_index, end)) return end;
  return n;
}

CampaignResult run_campaign(const CampaignSpec& spec, const RunOptions& options) {
  if (spec.estimator.reliability()) return run_reliability_campaign(spec, options);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  CampaignResult result;
  result.spec = spec;
  result.samples_planned = spec.samples;
  const Sampler sampler = campaign_sampler(spec);
  const SampleBuilder samples(spec);  // the scenario read once, for every sample
  const int threads = options.threads > 0 ? options.threads : spec.threads > 0 ? spec.threads : omp_get_max_threads();
  result.threads = threads;

  const Shard shard = options.shard.value_or(Shard{});
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw std::invalid_argument("shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                                ": needs 0 <= index < count");
  if (options.shard && options.ranks) throw std::invalid_argument("a campaign is either sharded or split across ranks");
  Ranks* const ranks = options.ranks && options.ranks->size() > 1 ? options.ranks : nullptr;
  const long long nranks = ranks ? ranks->size() : 1, rank = ranks ? ranks->rank() : 0;
  const auto runs_here = [&](long long i) { return shard.holds(i) && i % nranks == rank; };
  result.processes = static_cast<int>(nranks);

  const long long total = spec.samples;
  const auto nc = static_cast<long long>(spec.controllers.size());
  SampleSlots slots(total);  // one slot per sample: no shared push_back
  std::atomic<long long> samples_done{0};
  if (options.resume_from) {
    for (const SampleOutcome& s : *options.resume_from) {
      if (s.index < 0 || s.index >= total || slots.done(s.index) || !shard.holds(s.index) ||
          s.runs.size() != spec.controllers.size() || s.codes.size() != spec.dispersions.size())
        throw std::invalid_argument("resume_from: sample " + std::to_string(s.index) + " does not fit the campaign");
      slots.put(s.index, s, SampleSlots::resumed);
      samples_done.fetch_add(1);
    }
  }
  const long long planned = shard.whole() ? total : (total - shard.index + shard.count - 1) / shard.count;
  std::mutex progress_mutex, sample_mutex;
  const auto cancelled = [&] { return options.cancel && options.cancel->load(std::memory_order_relaxed); };
  const auto report = [&](long long n) {
    if (!options.progress) return;
    std::unique_lock<std::mutex> lock(progress_mutex, std::try_to_lock);
    if (!lock) return;  // someone is reporting already; the next sample will
    try {
      options.progress({n, planned, n * nc, elapsed()});
    } catch (...) {
    }
  };

  // Without a stop rule (or in a shard) the whole campaign is one block: no
  // barrier to wait on. Across ranks the blocks are cut into rounds, whose
  // length does not depend on anything that may differ between ranks.
  const bool stop_rule = spec.stop.ci_halfwidth > 0 && !options.shard;
  const long long block = stop_rule ? spec.stop.check_every : total;
  Termination termination = Termination::completed;
  bool stopped = false;
  for (long long b0 = 0; b0 < total && !stopped; b0 += block) {
    const long long b1 = std::min(total, b0 + block);
    for (long long r0 = b0, r1 = b0; r0 < b1 && !stopped; r0 = r1) {
      r1 = ranks ? std::min(b1, r0 + kRoundPerRank * nranks) : b1;
      std::vector<char> fresh(ranks ? static_cast<std::size_t>(r1 - r0) : 0, 0);  // this rank's, to exchange
      // The samples of this process are every (shards x ranks)-th from its own first one.
      long long first_here = r0;
      while (first_here < r1 && !runs_here(first_here)) ++first_here;
      const BatchPlan plan = plan_batches(first_here, r1, shard.count * nranks, threads);
      const long long nb = plan.count();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
      for (long long bi = 0; bi < nb; ++bi) {
        if (cancelled()) continue;
        std::vector<long long> batch;
        for (long long i = plan.first(bi); i < plan.last(bi); i += plan.step)
          if (!slots.done(i) && runs_here(i)) batch.push_back(i);
        if (batch.empty()) continue;
        std::vector<SampleOutcome> outcomes;
        try {
          // A cancel request also ends the simulations in flight (within
          // kCancelCheckSteps steps); their samples stay unfinished.
          SimOptions sim;
          sim.cancel = options.cancel;
          outcomes = run_samples(spec, samples, sampler, batch, sim, options.simulator);
        } catch (const std::exception& e) {
          outcomes.clear();
          for (long long i : batch) {
            try {
              outcomes.push_back(failed_sample(spec, i, message_of(e)));
            } catch (...) {
              // out of memory even for the error row: leave the sample unfinished
            }
          }
        }
        for (SampleOutcome& outcome : outcomes) {
          if (outcome.interrupted) continue;
          const long long i = outcome.index;
          try {
            slots.put(i, std::move(outcome), SampleSlots::run_now);
          } catch (...) {
            continue;
          }
          report_runs(options, nc);
          if (ranks) fresh[i - r0] = 1;
          if (options.on_sample) {
            const std::lock_guard<std::mutex> lock(sample_mutex);
            try {
              options.on_sample(slots[i]);
            } catch (...) {
            }
          }
          const long long n = samples_done.fetch_add(1) + 1;
          if (!ranks) report(n);
        }
      }
      if (ranks) {
        std::vector<SampleOutcome> mine;
        for (long long i = r0; i < r1; ++i)
          if (fresh[i - r0]) mine.push_back(slots[i]);
        for (SampleOutcome& s : ranks->all_gather(mine)) {
          if (s.index < r0 || s.index >= r1 || slots.done(s.index)) continue;  // ours, or not of this round
          const long long index = s.index;
          slots.put(index, std::move(s), SampleSlots::run_now);
          samples_done.fetch_add(1);
        }
        report(samples_done.load());
        stopped = ranks->any(cancelled());
      } else {
        stopped = cancelled();
      }
    }
    if (stopped) {
      bool all_done = true;
      for (long long i = 0; i < total; ++i) all_done = all_done && (slots.done(i) || !shard.holds(i));
      if (!all_done) termination = Termination::interrupted;
      break;
    }
    if (stop_rule && b1 < total && stop_rule_met(spec, slots, b1)) {
      termination = Termination::stopped_early;
      break;
    }
  }

  for (long long i = 0; i < total; ++i) {
    if (!slots.done(i)) continue;
    if (slots.state(i) == SampleSlots::resumed) ++result.resumed_samples;
    result.samples.push_back(slots.take(i));
  }
  result.termination = termination;
  result.wall_s = elapsed();
  if (options.progress) {
    try {
      const auto n = static_cast<long long>(result.samples.size());
      options.progress({n, planned, n * nc, result.wall_s, true});
    } catch (...) {
    }
  }
  return result;
}

}  // namespace ftclab
