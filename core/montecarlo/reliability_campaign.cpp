#include "core/montecarlo/reliability_campaign.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <omp.h>

#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/ranks.hpp"
#include "core/sim/metrics.hpp"

namespace ftclab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBelowOne = 1.0 - 0x1p-53;

struct Interrupted {};

std::vector<int> varying_columns(const CampaignSpec& spec) {
  std::vector<int> columns;
  for (std::size_t d = 0; d < spec.dispersions.size(); ++d)
    if (is_random(spec.dispersions[d])) columns.push_back(static_cast<int>(d));
  return columns;
}

}  // namespace

double limit_state_response(const CampaignSpec& spec, const EvaluationParams& evaluation, const RunRecord& run) {
  if (!run.ok() || run.metrics.diverged) return kInf;
  const Metrics& m = run.metrics;
  if (!spec.limit_state.is_success()) {
    const double v = metric_value(m, spec.limit_state.metric);
    return std::isnan(v) ? kInf : v;
  }
  double y = m.max_error_after_settle / evaluation.tolerance;
  if (evaluation.within_velocity_limits && !(m.max_velocity_ratio <= y)) y = m.max_velocity_ratio;
  // Exactly "success negated": the margin is above 1 exactly when the run has no success.
  if (m.success) return std::min(y, 1.0);
  return std::isnan(y) ? kInf : std::max(y, std::nextafter(1.0, 2.0));
}

void reliability_codes(const CampaignSpec& spec, const double* z, double* codes) {
  std::size_t j = 0;
  for (std::size_t d = 0; d < spec.dispersions.size(); ++d) {
    const Dispersion& disp = spec.dispersions[d];
    if (!is_random(disp)) {
      codes[d] = 0.0;
      continue;
    }
    const double x = z[j++];
    // Phi(z) in the open unit cube; beyond |z| ~ 8.2 the double rounds to the end points.
    const double u = std::clamp(x > 0 ? 1.0 - normal_ccdf(x) : normal_cdf(x), std::numeric_limits<double>::denorm_min(),
                                kBelowOne);
    codes[d] = draw_code(disp, u);
  }
}

CampaignResult run_reliability_campaign(const CampaignSpec& spec, const RunOptions& options) {
  if (options.shard)
    throw std::invalid_argument(std::string("a ") + to_string(spec.estimator.method) +
                                " estimator cannot be sharded: its levels run one after another");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  CampaignResult result;
  result.spec = spec;
  result.samples_planned = spec.samples;
  const int threads = options.threads > 0 ? options.threads : spec.threads > 0 ? spec.threads : omp_get_max_threads();
  result.threads = threads;
  result.processes = options.ranks ? options.ranks->size() : 1;

  const std::vector<int> columns = varying_columns(spec);
  const int dims = static_cast<int>(columns.size());
  const std::size_t nd = spec.dispersions.size();
  const auto nc = static_cast<long long>(spec.controllers.size());
  long long simulations = 0, resumed = 0, batches = 0;
  Ranks* const ranks = options.ranks && options.ranks->size() > 1 ? options.ranks : nullptr;
  const int nranks = ranks ? ranks->size() : 1, rank = ranks ? ranks->rank() : 0;
  if (options.resume_rows && options.resume_rows->size() > spec.controllers.size())
    throw std::invalid_argument("resume_rows: rows of more controllers than the campaign has");
  const SampleBuilder samples(spec);  // the scenario read once, for every point of every controller
  RunOptions batch_options;
  batch_options.threads = threads;
  batch_options.cancel = options.cancel;
  batch_options.simulator = options.simulator;
  batch_options.count_runs = options.count_runs;

  result.reliability.resize(spec.controllers.size());
  bool interrupted = false;
  for (std::size_t c = 0; c < spec.controllers.size() && !interrupted; ++c) {
    ControllerReliability& out = result.reliability[c];
    const Contender& contender = spec.controllers[c];
    const std::vector<ReliabilityRow>* stored =
        options.resume_rows && c < options.resume_rows->size() ? &(*options.resume_rows)[c] : nullptr;
    const auto scenario_of = [&](const ReliabilityRow& row) {
      return campaign_scenario_for(samples.build(row.codes.data(), 0), contender);
    };
    const LimitStateBatch limit_state = [&](int level, const double* z, std::size_t n, double* y) {
      const std::size_t first = out.rows.size();
      out.rows.resize(first + n);
      std::vector<std::size_t> todo;  // the points of the batch not resumed, in order
      for (std::size_t k = 0; k < n; ++k) {
        ReliabilityRow& row = out.rows[first + k];
        row.index = static_cast<long long>(first + k);
        row.level = level;
        row.codes.assign(nd, 0.0);
        reliability_codes(spec, z + k * static_cast<std::size_t>(dims), row.codes.data());
        if (stored && first + k < stored->size()) {
          const ReliabilityRow& old = (*stored)[first + k];
          if (old.index != row.index || old.level != level || old.codes != row.codes)
            throw std::invalid_argument("resume_rows: row " + std::to_string(old.index) + " of " + contender.name +
                                        " does not fit the campaign");
          row.run = old.run;
          row.response = old.response;
          ++resumed;
        } else {
          todo.push_back(k);
        }
      }
      // This process's share: every nranks-th point to simulate, the first
      // one turning with the batch (a chain step may have fewer points than ranks).
      std::vector<std::size_t> mine;
      std::vector<char> here(n, 0);
      const auto turn = static_cast<std::size_t>(batches++ % nranks);
      for (std::size_t j = (static_cast<std::size_t>(rank) + static_cast<std::size_t>(nranks) - turn) %
                           static_cast<std::size_t>(nranks);
           j < todo.size(); j += static_cast<std::size_t>(nranks)) {
        mine.push_back(todo[j]);
        here[todo[j]] = 1;
      }
      std::vector<EvaluationParams> evaluation(n);
      std::vector<RunRecord> records;
      bool finished = run_scenarios(
          mine.size(),
          [&](std::size_t j) {
            Scenario s = scenario_of(out.rows[first + mine[j]]);
            evaluation[mine[j]] = s.evaluation;
            return s;
          },
          batch_options, records, Validated::yes);
      for (std::size_t j = 0; j < mine.size(); ++j) out.rows[first + mine[j]].run = std::move(records[j]);
      if (ranks) {
        std::vector<SampleOutcome> sent(mine.size());
        for (std::size_t j = 0; j < mine.size(); ++j) {
          sent[j].index = static_cast<long long>(mine[j]);
          sent[j].runs = {out.rows[first + mine[j]].run};
        }
        std::vector<SampleOutcome> got = ranks->all_gather(sent);
        finished = !ranks->any(!finished);
        if (finished)
          for (SampleOutcome& s : got) {
            const auto k = static_cast<std::size_t>(s.index);
            if (k >= n || s.runs.size() != 1) throw std::logic_error("a rank sent a run outside the batch");
            if (here[k]) continue;  // ours
            out.rows[first + k].run = std::move(s.runs[0]);
            try {
              evaluation[k] = scenario_of(out.rows[first + k]).evaluation;
            } catch (const std::exception&) {
              // the rank that ran it recorded the error: the response is +inf whatever the evaluation
            }
          }
      }
      if (!finished) {
        out.rows.resize(first);
        throw Interrupted{};
      }
      for (std::size_t k : todo) {
        ReliabilityRow& row = out.rows[first + k];
        row.response = limit_state_response(spec, evaluation[k], row.run);
        if (options.on_row) {
          try {
            options.on_row(c, row);
          } catch (...) {
          }
        }
      }
      for (std::size_t k = 0; k < n; ++k) y[k] = out.rows[first + k].response;
      simulations += static_cast<long long>(n);
      if (options.progress) {
        try {
          options.progress({simulations / nc, spec.samples, simulations, elapsed()});
        } catch (...) {
        }
      }
    };
    try {
      const double threshold = spec.limit_state.threshold;
      const EstimatorSpec& e = spec.estimator;
      if (e.method == EstimatorMethod::subset) {
        out.estimate = subset_simulation(dims, threshold, {e.p0, e.samples_per_level, e.max_levels, e.cov}, spec.seed, c,
                                         limit_state);
      } else {
        ImportanceOptions o;
        o.samples_per_stage = e.samples_per_stage;
        o.max_stages = e.max_stages;
        o.rho = e.rho;
        o.samples = e.samples;
        o.target_cov = e.cov;
        out.estimate = importance_sampling(dims, threshold, o, spec.seed, c, limit_state);
      }
      if (stored && stored->size() > out.rows.size())
        throw std::invalid_argument("resume_rows: " + contender.name + " has more rows than the campaign simulates");
      out.finished = true;
    } catch (const Interrupted&) {
      interrupted = true;
    }
  }

  // Level 0 (stage 0): the same points for every controller, one sample each.
  const long long common = spec.estimator.method == EstimatorMethod::subset ? spec.estimator.samples_per_level
                                                                            : spec.estimator.samples_per_stage;
  long long complete = common;
  for (const ControllerReliability& r : result.reliability)
    complete = std::min(complete, static_cast<long long>(r.rows.size()));
  for (long long i = 0; i < complete; ++i) {
    SampleOutcome s;
    s.index = i;
    s.codes = result.reliability[0].rows[static_cast<std::size_t>(i)].codes;
    for (const ControllerReliability& r : result.reliability) s.runs.push_back(r.rows[static_cast<std::size_t>(i)].run);
    result.samples.push_back(std::move(s));
  }
  result.resumed_rows = resumed;
  result.termination = interrupted ? Termination::interrupted : Termination::completed;
  result.wall_s = elapsed();
  if (options.progress) {
    try {
      options.progress({simulations / nc, spec.samples, simulations, result.wall_s, true});
    } catch (...) {
    }
  }
  return result;
}

}  // namespace ftclab
