#include "server/jobs.hpp"
#include "core/util/json_text.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <iostream>
#include <thread>

#include "core/controllers/controller.hpp"
#include "core/controllers/registry.hpp"
#include "core/model/robot_geometry.hpp"
#include "core/montecarlo/campaign_spec.hpp"
#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/montecarlo/sample_codec.hpp"
#include "core/montecarlo/sampling.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"
#include "core/util/storage_error.hpp"
#include "server/limits_check.hpp"
#include "server/memory_estimate.hpp"
#include "server/optimizer_jobs.hpp"
#include "server/slurm_campaign.hpp"

namespace ftclab::server {

using nlohmann::json;

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

int default_threads(const CampaignSpec& spec, const RunSettings& settings) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (spec.threads > 0) return std::min(spec.threads, cores);  // more threads than cores only costs
  return settings.threads > 0 ? settings.threads : cores;
}

JobError internal_error(const JobRecord& job, const std::exception& e) {
  std::cerr << "ftclab serve: job " << job.id << " (" << to_string(job.kind) << ") failed: " << e.what() << std::endl;
  return {"internal", "the job failed inside the server (details in the server log)", ""};
}

JobOutcome run_simulate(const JobRecord& job, JobControl& control, const RunSettings& settings) {
  const Scenario scenario = scenario_from_json(json::parse(job.spec));
  SimOptions options;
  options.cancel = &control.stop;  // checked every kCancelCheckSteps steps: cancel and shutdown stop a long run
  const SimResult r = simulate(scenario, options);
  if (settings.metrics) settings.metrics->add_simulations(1);
  control.add_done(1);
  if (r.interrupted || control.stop.load()) {  // a run stopped halfway has no result: it is dropped
    if (control.shutdown.load()) return {JobStatus::queued, "", "", {}};
    return {JobStatus::cancelled, "", "cancelled", {}};
  }
  JobOutcome out;
  out.status = JobStatus::succeeded;
  out.result = json_text(simulate_result_json(r.metrics), 2) + "\n";
  char brief[160];
  std::snprintf(brief, sizeof brief, "%s: %s, max error after settle %s rad", scenario.controller.type.c_str(),
                r.metrics.diverged ? "diverged" : r.metrics.success ? "success" : "no success",
                std::isfinite(r.metrics.max_error_after_settle) ? fmt(r.metrics.max_error_after_settle).c_str() : "-");
  out.brief = brief;
  return out;
}

// A campaign's rows waiting to be committed, in batches with the job's
// progress (at least every flush_samples rows or flush_seconds), from the
// one thread at a time that the runner lets report a row. A failed commit
// stops the job; finish() rethrows it, with the file the disk refused.
class PendingRows {
 public:
  PendingRows(JobStore& store, const JobRecord& job, JobControl& control, const RunSettings& settings)
      : store_(store), job_(job.id), control_(control), settings_(settings), last_flush_(std::chrono::steady_clock::now()) {}

  void add(long long key, const std::function<std::string()>& encode, long long progress_done) {
    if (failure_) return;
    try {
      pending_.emplace_back(key, encode());
      progress_ = progress_done;
      const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_flush_).count();
      if (static_cast<int>(pending_.size()) >= settings_.flush_samples || since >= settings_.flush_seconds) flush();
    } catch (...) {
      failure_ = std::current_exception();
      control_.stop.store(true);
    }
  }

  void finish() {
    try {
      if (failure_) std::rethrow_exception(failure_);
      flush();
    } catch (const StorageError& e) {  // the disk refused the rows: say so, with the file
      throw StorageError(e.file(), e.no_space(), "storing the campaign's rows: " + std::string(e.what()));
    } catch (const StoreCorrupt&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error("storing campaign rows: " + std::string(e.what()));
    }
  }

 private:
  void flush() {
    if (pending_.empty()) return;
    store_.append_samples(job_, pending_, progress_);
    pending_.clear();
    last_flush_ = std::chrono::steady_clock::now();
  }

  JobStore& store_;
  long long job_;
  JobControl& control_;
  const RunSettings& settings_;
  std::vector<std::pair<long long, std::string>> pending_;
  long long progress_ = 0;
  std::chrono::steady_clock::time_point last_flush_;
  std::exception_ptr failure_;  // the first failed flush, rethrown as it was
};

// A subset or importance campaign's run options: its stored rows (key
// reliability_row_key, so in samples.csv's order) are resumed, new rows are
// stored as their batch of the estimator finishes, and progress counts
// simulations per controller against the worst-case budget, spec.samples.
void resume_and_store_rows(const JobRecord& job, const CampaignSpec& spec, JobStore& store, JobControl& control,
                           const RunSettings& settings, PendingRows& pending,
                           std::vector<std::vector<ReliabilityRow>>& prior, RunOptions& options) {
  const auto nc = static_cast<long long>(spec.controllers.size());
  prior.assign(spec.controllers.size(), {});
  long long rows = 0;
  store.read_samples(job.id, 0, LLONG_MAX, [&](long long key, const std::string& data) {
    ReliabilityRow row = decode_reliability_row(data);
    const long long c = key / spec.samples;
    if (c >= nc || key != reliability_row_key(spec, static_cast<std::size_t>(c), row.index))
      throw StoreCorrupt("job " + std::to_string(job.id) + ": stored row " + std::to_string(key) +
                             " is not a row of its campaign", job.id);
    prior[static_cast<std::size_t>(c)].push_back(std::move(row));
    ++rows;
  });
  control.set_resumed(rows / nc);
  options.resume_from = nullptr;
  options.on_sample = nullptr;
  options.resume_rows = &prior;
  auto simulated = std::make_shared<long long>(rows);  // rows stored or pending: the progress they commit
  options.on_row = [&pending, &spec, simulated, nc](std::size_t c, const ReliabilityRow& row) {
    ++*simulated;
    pending.add(reliability_row_key(spec, c, row.index), [&] { return encode_reliability_row(row); }, *simulated / nc);
  };
  options.progress = [&control](const CampaignProgress& p) { control.set_done(p.samples_done); };
  if (ServiceMetrics* metrics = settings.metrics) options.count_runs = [metrics](long long n) { metrics->add_simulations(n); };
}

JobOutcome run_montecarlo(const JobRecord& job, JobStore& store, JobControl& control, const RunSettings& settings) {
  const CampaignSpec spec = campaign_from_json(json::parse(job.spec));
  PendingRows pending(store, job, control, settings);
  RunOptions options;
  options.threads = default_threads(spec, settings);
  options.cancel = &control.stop;
  std::vector<SampleOutcome> prior;
  std::vector<std::vector<ReliabilityRow>> prior_rows;
  if (spec.estimator.reliability()) {
    resume_and_store_rows(job, spec, store, control, settings, pending, prior_rows, options);
  } else {
    store.read_samples(job.id, 0, LLONG_MAX, [&](long long, const std::string& data) {
      prior.push_back(decode_sample(data));
    });
    control.set_done(static_cast<long long>(prior.size()));
    options.resume_from = &prior;
    // Rows are committed with the job's progress from the worker that
    // finished the batch's last sample (the runner serialises on_sample).
    auto stored = std::make_shared<long long>(static_cast<long long>(prior.size()));
    options.on_sample = [&, stored](const SampleOutcome& s) {
      control.add_done(1);
      if (settings.metrics) settings.metrics->add_simulations(static_cast<long long>(s.runs.size()));
      pending.add(s.index, [&] { return encode_sample(s); }, ++*stored);
    };
  }
  const CampaignResult r = run_campaign(spec, options);
  pending.finish();

  if (r.partial()) {
    if (control.shutdown.load()) return {JobStatus::queued, "", "", {}};
    // Cancelled by the user: the finished samples and a partial summary, as
    // `ftclab mc` writes on SIGINT.
    return {JobStatus::cancelled, json_text(summary_json(r), 2) + "\n", r.brief(), {}};
  }
  return {JobStatus::succeeded, json_text(summary_json(r), 2) + "\n", r.brief(), {}};
}

}  // namespace

std::string relative_to_data(std::string message, const std::string& data_dir) {
  if (data_dir.empty()) return message;
  const auto replace_all = [&message](const std::string& from, const std::string& to) {
    for (std::size_t at = message.find(from); at != std::string::npos; at = message.find(from, at + to.size()))
      message.replace(at, from.size(), to);
  };
  std::string folder = data_dir;
  while (folder.size() > 1 && folder.back() == '/') folder.pop_back();
  replace_all(folder + "/", "");
  replace_all(folder, "the data folder");
  return message;
}

bool kind_available(JobKind kind) {
  return kind == JobKind::simulate || kind == JobKind::montecarlo || optimizer_available();
}

const char* work_unit(JobKind kind) {
  switch (kind) {
    case JobKind::simulate: return "simulations";
    case JobKind::montecarlo: return "samples";
    case JobKind::tune:
    case JobKind::compare:
    case JobKind::falsify: return "evaluations";
  }
  return "";
}

namespace {

NormalisedSpec normalise_spec_of_kind(JobKind kind, const json& spec, const Limits& limits) {
  switch (kind) {
    case JobKind::simulate: {
      const Scenario s = scenario_from_json(spec);
      check_total_work(check_worst_simulation(s, "", {}, limits), {{{1, "simulation", ""}}}, limits);
      return {scenario_to_json(s), 1, work_unit(kind)};
    }
    case JobKind::montecarlo: {
      if (spec.is_object() && spec.contains("scenario_file"))
        throw SpecError("/scenario_file",
                        "refused over HTTP: no request reads a path on the server; send the scenario document "
                        "inline as \"scenario\"");
      const CampaignSpec c = campaign_from_json(spec);
      check_total_work(check_campaign_limits(c, limits),
                       {{{static_cast<double>(c.samples),
                          c.estimator.reliability() ? "samples (the estimator's worst case)" : "samples", c.samples_pointer()},
                         {static_cast<double>(c.controllers.size()), "controllers", "/controllers"}}},
                       limits);
      check_job_memory(campaign_memory(c, ""), limits);
      return {campaign_to_json(c), c.samples, work_unit(kind)};
    }
    case JobKind::tune:
    case JobKind::compare:
    case JobKind::falsify: return normalise_optimizer_spec(kind, spec, limits);
  }
  throw SpecError("", std::string(to_string(kind)) + " jobs are not available in this build");
}

}  // namespace

NormalisedSpec normalise_spec(JobKind kind, const json& spec, const Limits& limits) {
  NormalisedSpec n = normalise_spec_of_kind(kind, spec, limits);
  // Every GET of the job returns it: its size is bounded like a body's.
  const std::size_t bytes = n.doc.dump().size();
  if (bytes > limits.max_spec_bytes)
    throw SpecError("", "the spec with its defaults written out is " + std::to_string(bytes) +
                            " bytes, this service stores at most " + std::to_string(limits.max_spec_bytes) +
                            " (fewer fault events, dispersions or a smaller robot document)");
  return n;
}

JobControl::Snapshot JobControl::snapshot() const {
  const long long done = done_.load(std::memory_order_relaxed);
  const double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done - done_at_start_.load(std::memory_order_relaxed)) / elapsed : 0.0;
  return {done, total_.load(std::memory_order_relaxed), rate};
}

JobOutcome run_job(const JobRecord& job, JobStore& store, JobControl& control, const RunSettings& settings) {
  try {
    switch (job.kind) {
      case JobKind::simulate: return run_simulate(job, control, settings);
      case JobKind::montecarlo:
        return settings.slurm ? run_montecarlo_on_slurm(job, store, control, *settings.slurm, settings.metrics)
                              : run_montecarlo(job, store, control, settings);
      case JobKind::tune:
      case JobKind::compare:
      case JobKind::falsify: return run_optimizer_job(job, store, control, settings);
    }
    return {JobStatus::failed, "", "", {"unavailable", std::string(to_string(job.kind)) + " jobs are not available in this build", ""}};
  } catch (const SpecError& e) {
    // The spec was validated when it was stored; this build disagrees.
    return {JobStatus::failed, "", "", {"invalid_spec", e.message(), "/spec" + e.path()}};
  } catch (const StoreCorrupt& e) {
    std::cerr << "ftclab serve: job " << job.id << " (" << to_string(job.kind) << "): store damaged: " << e.what() << std::endl;
    return {JobStatus::failed, "", "", {"store_corrupt", e.what(), ""}};
  } catch (const ControllerFailure& e) {
    return {JobStatus::failed, "", "", {"controller_failed", e.what(), ""}};
  } catch (const StorageError& e) {  // disk full or an I/O error: the machine's state, not a fault of ours
    std::cerr << "ftclab serve: job " << job.id << " (" << to_string(job.kind) << ") failed: " << e.what() << std::endl;
    return {JobStatus::failed, "", "", {e.code(), relative_to_data(e.what(), settings.data_dir), ""}};
  } catch (const std::exception& e) {
    return {JobStatus::failed, "", "", internal_error(job, e)};
  }
}

void write_samples_csv(const JobRecord& job, JobStore& store, const std::function<bool(const std::string&)>& write) {
  if (job.kind != JobKind::montecarlo)
    throw ApiError(404, "not_found", std::string("a ") + to_string(job.kind) + " job has no samples.csv");
  const CampaignSpec spec = campaign_from_json(json::parse(job.spec));
  if (!write(samples_csv_header(spec))) return;
  constexpr long long kPage = 2000;
  long long next = 0;
  for (;;) {
    std::string chunk;
    long long rows = 0;
    store.read_samples(job.id, next, kPage, [&](long long index, const std::string& data) {
      if (spec.estimator.reliability())  // key order is the controllers' rows in turn, as `ftclab mc` writes them
        chunk += reliability_row_csv(spec, static_cast<std::size_t>(index / spec.samples), decode_reliability_row(data));
      else
        chunk += sample_csv_rows(spec, decode_sample(data));
      next = index + 1;
      ++rows;
    });
    if (rows > 0 && !write(chunk)) return;
    if (rows < kPage) return;
  }
}

struct ReplayCache::Entry {
  CampaignSpec spec;
  Sampler sampler;
};

std::shared_ptr<const ReplayCache::Entry> ReplayCache::get(const JobRecord& job) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == job.id) {
        auto e = it->second;
        entries_.erase(it);
        entries_.emplace_back(job.id, e);
        return e;
      }
  }
  CampaignSpec spec = campaign_from_json(json::parse(job.spec));
  Sampler sampler = campaign_sampler(spec);
  auto e = std::make_shared<const Entry>(Entry{std::move(spec), std::move(sampler)});
  const std::lock_guard<std::mutex> lock(mutex_);
  entries_.emplace_back(job.id, e);
  if (entries_.size() > capacity_) entries_.erase(entries_.begin());
  return e;
}

void ReplayCache::forget(long long id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::erase_if(entries_, [id](const auto& e) { return e.first == id; });
}

json replay_trace(const JobRecord& job, long long sample, const std::string& controller, int every,
                  const Limits& limits, ReplayCache& cache) {
  SimOptions options;
  options.record_trace = true;
  // Refuses a trace above the row limit before it is computed.
  const auto check_rows = [&](const Scenario& s) {
    const long long rows = s.steps() / s.simulation.record_every + 2;
    if (rows > limits.max_trace_rows)
      throw ApiError(400, "limit_exceeded",
                     "the trace would have " + std::to_string(rows) + " rows, this service returns at most " +
                         std::to_string(limits.max_trace_rows) + "; ask for fewer with ?every=N (a row every N steps)");
    const double bytes = trace_memory(rows, static_cast<int>(trace_column_count(s)));
    if (bytes > static_cast<double>(limits.max_job_memory))
      throw ApiError(400, "limit_exceeded",
                     "the trace of " + std::to_string(rows) + " rows would take about " + bytes_text(bytes) +
                         " to send, this service takes at most " +
                         bytes_text(static_cast<double>(limits.max_job_memory)) +
                         " per job (--max-job-memory); ask for fewer rows with ?every=N (a row every N steps)");
  };

  if (job.kind == JobKind::simulate) {
    if (sample != 0)
      throw ApiError(404, "not_found", "a simulate job has one sample, 0; got " + std::to_string(sample));
    Scenario s = scenario_from_json(json::parse(job.spec));
    if (!controller.empty()) {  // that controller with its default gains
      const ControllerDescription* c = find_controller(controller);
      if (!c) throw ApiError(400, "invalid_parameter", "controller must be one of " + controller_names_text() + ", got '" + controller + "'");
      s.controller = default_controller_params(*c, s.n());
    }
    if (every > 0) s.simulation.record_every = every;
    check_rows(s);
    const SimResult r = simulate(s, options);
    json out = {{"sample", 0},
                {"controller", s.controller.type},
                {"metrics", metrics_to_json(r.metrics)},
                {"diverged_reason", diverged_reason_json(r.metrics)},
                {"error", nullptr}};
    json t = trace_to_json(r.trace);
    out["columns"] = std::move(t["columns"]);
    out["data"] = std::move(t["data"]);
    out["robot"] = robot_geometry(s.robot);
    return out;
  }
  if (job.kind != JobKind::montecarlo)
    throw ApiError(404, "not_found", std::string("a ") + to_string(job.kind) + " job has no samples to replay");

  const auto entry = cache.get(job);
  CampaignSpec spec = entry->spec;
  if (spec.estimator.reliability())  // its draws come from the estimator's chains: the job's rows, not (seed, i)
    throw ApiError(400, "invalid_parameter", std::string("a ") + to_string(spec.estimator.method) +
                                                 " campaign's samples are replayed by `ftclab mc --replay I --controller C "
                                                 "--rows samples.csv` with the job's samples.csv, not by the service");
  if (sample < 0 || sample >= spec.samples)
    throw ApiError(404, "not_found", "the campaign has samples 0 to " + std::to_string(spec.samples - 1) + ", got " +
                                         std::to_string(sample));
  if (controller.empty()) {
    if (spec.controllers.size() != 1)
      throw ApiError(400, "invalid_parameter",
                     "the campaign has several controllers: choose one with ?controller=C");
  } else {
    const std::optional<std::size_t> chosen = spec.find_contender(controller);
    if (!chosen)
      throw ApiError(400, "invalid_parameter", "controller " + controller + " is not one of the campaign's controllers");
    spec.controllers = {spec.controllers[*chosen]};  // the draws do not depend on the controllers
  }
  if (every > 0) spec.scenario["simulation"]["record_every"] = every;
  std::vector<SimResult> results;
  std::optional<ApiError> refused;
  json robot;  // the sample's own: dispersions may change the robot
  const Simulator checked = [&](const Scenario& s, const SimOptions& o) {
    try {
      check_rows(s);
    } catch (const ApiError& e) {
      refused = e;
      throw;
    }
    robot = robot_geometry(s.robot);
    return simulate(s, o);
  };
  const SampleOutcome out = run_sample(spec, entry->sampler, sample, options, checked, &results);
  if (refused) throw *refused;
  const RunRecord& run = out.runs.at(0);
  json doc = {{"sample", sample},
              {"controller", spec.controllers[0].name},
              {"values", sample_values_json(spec, out)},
              {"metrics", run.ok() ? metrics_to_json(run.metrics) : json(nullptr)},
              {"error", run.ok() ? json(nullptr) : json(run.error)}};
  if (!run.ok()) throw ApiError(409, "sample_failed", "sample " + std::to_string(sample) + " has no trace: " + run.error);
  doc["diverged_reason"] = diverged_reason_json(results.at(0).metrics);
  json t = trace_to_json(results.at(0).trace);
  doc["columns"] = std::move(t["columns"]);
  doc["data"] = std::move(t["data"]);
  doc["robot"] = std::move(robot);
  return doc;
}

}  // namespace ftclab::server
