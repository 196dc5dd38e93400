#include "optimizer/objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/montecarlo/ranks.hpp"
#include "core/montecarlo/statistics.hpp"

#include "core/montecarlo/sampling.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/json_number.hpp"

namespace ftclab {

bool BatchFigures::feasible() const {
  return std::all_of(constraints.begin(), constraints.end(), [](const ConstraintFigures& c) { return c.satisfied; });
}

bool BatchFigures::feasible_with_confidence() const {
  return std::all_of(constraints.begin(), constraints.end(),
                     [](const ConstraintFigures& c) { return c.holds_with_confidence; });
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ConstraintFigures constraint_figures(const TuneConstraint& c, const std::vector<SampleOutcome>& samples) {
  std::vector<double> values = penalised_values(c.value, samples);
  ConstraintFigures f;
  f.estimate = aggregate(c.value.aggregate, c.value.alpha, values);
  f.satisfied = c.slack(f.estimate) <= 0;
  f.bound_95 = kNaN;
  f.holds_with_confidence = f.satisfied;
  f.searched = f.estimate;
  if (c.value.aggregate != AggregateKind::quantile) return f;
  std::sort(values.begin(), values.end());
  const auto n = static_cast<long long>(values.size());
  const long long rank = c.upper ? quantile_upper_rank(n, c.value.alpha) : quantile_lower_rank(n, c.value.alpha);
  if (rank > 0) f.bound_95 = values[static_cast<std::size_t>(rank - 1)];
  f.holds_with_confidence = rank > 0 && c.slack(f.bound_95) <= 0;
  f.searched = rank > 0 ? f.bound_95 : (c.upper ? values.back() : values.front());
  return f;
}

}  // namespace

BatchFigures batch_figures(const TuneSpec& spec, const std::vector<SampleOutcome>& samples, bool intervals) {
  BatchFigures f;
  f.samples = static_cast<long long>(samples.size());
  f.success_values.reserve(samples.size());
  for (const SampleOutcome& s : samples) {
    const RunRecord& r = s.runs.at(0);
    if (!r.ok()) ++f.errors;
    else if (r.metrics.diverged) ++f.diverged;
    const bool success = r.succeeded();
    f.successes += success ? 1 : 0;
    f.success_values.push_back(success ? 1 : 0);
  }
  f.objective_values = penalised_values(spec.objective, samples);
  f.objective = aggregate(spec.objective.aggregate, spec.objective.alpha, f.objective_values);
  for (const MetricAggregate& m : spec.objectives) {
    const std::vector<double> values = penalised_values(m, samples);
    f.objectives.push_back(aggregate(m.aggregate, m.alpha, values));
    if (intervals) f.objective_intervals.push_back(aggregate_interval_95(m.aggregate, m.alpha, values));
  }
  for (const TuneConstraint& c : spec.constraints) f.constraints.push_back(constraint_figures(c, samples));
  f.success_rate = f.samples > 0 ? static_cast<double>(f.successes) / static_cast<double>(f.samples) : 0.0;
  f.success_lower_95 = f.samples > 0 ? clopper_pearson_lower(f.successes, f.samples) : kNaN;
  return f;
}

bool evaluate_gains(const TuneSpec& spec, const CampaignSpec& campaign, const std::vector<double>& gains,
                    const RunOptions& options, BatchFigures& figures, const std::vector<std::vector<double>>& fixed_cases,
                    bool intervals) {
  CampaignSpec c = campaign;
  c.scenario = scenario_to_json(scenario_with_gains(spec, gains));
  CampaignResult result = run_campaign(c, options);
  if (static_cast<long long>(result.samples.size()) != c.samples) return false;  // cancelled part-way
  if (!fixed_cases.empty()) {
    // Every MPI rank runs all of them: a few runs, identical on every rank.
    const FalsifySpec cases = worst_case_spec(spec, gains);
    std::vector<RunRecord> runs;
    RunOptions o = options;
    if (o.threads <= 0) o.threads = c.threads;
    bool complete = run_scenarios(fixed_cases.size(), [&](std::size_t k) { return falsify_scenario(cases, fixed_cases[k]); }, o, runs);
    if (options.ranks) complete = !options.ranks->any(!complete);  // every rank drops the evaluation, or none
    if (!complete) return false;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      SampleOutcome s;
      s.index = c.samples + static_cast<long long>(k);
      s.runs = {std::move(runs[k])};
      result.samples.push_back(std::move(s));
    }
  }
  figures = batch_figures(spec, result.samples, intervals);
  return true;
}

nlohmann::json gains_json(const TuneSpec& spec, const std::vector<double>& gains) {
  nlohmann::json g = nlohmann::json::object();
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) g[spec.parameters[k].name] = gains.at(k);
  return g;
}

nlohmann::json batch_figures_json(const TuneSpec& spec, const BatchFigures& f) {
  nlohmann::json constraints = nlohmann::json::array();
  for (std::size_t k = 0; k < spec.constraints.size(); ++k) {
    const TuneConstraint& c = spec.constraints[k];
    const ConstraintFigures& cf = f.constraints.at(k);
    nlohmann::json j = metric_aggregate_json(c.value);
    j[c.upper ? "max" : "min"] = c.bound;
    j["value"] = cf.estimate;
    j["satisfied"] = cf.satisfied;
    if (c.value.aggregate == AggregateKind::quantile) {
      j["estimate"] = cf.estimate;
      j[c.upper ? "upper_95" : "lower_95"] = finite_or_null(cf.bound_95);
      j["searched"] = cf.searched;
    }
    j["holds_with_confidence"] = cf.holds_with_confidence;
    constraints.push_back(std::move(j));
  }
  return {{"objective", f.objective},
          {"constraints", constraints},
          {"feasible", f.feasible()},
          {"feasible_with_confidence", f.feasible_with_confidence()},
          {"runs", f.samples},
          {"successes", f.successes},
          {"success_rate", f.success_rate},
          {"success_lower_95", finite_or_null(f.success_lower_95)},
          {"samples", f.samples},
          {"diverged", f.diverged},
          {"errors", f.errors}};
}

nlohmann::json batch_figures_json(const TuneSpec& spec, const BatchFigures& f, bool intervals) {
  nlohmann::json j = batch_figures_json(spec, f);
  if (!spec.multi_objective()) return j;
  j.erase("objective");
  nlohmann::json objectives = nlohmann::json::array();
  for (std::size_t k = 0; k < spec.objectives.size(); ++k) {
    nlohmann::json o = metric_aggregate_json(spec.objectives[k]);
    o["value"] = finite_or_null(f.objectives.at(k));
    if (intervals) {
      o["ci95"] = {finite_or_null(f.objective_intervals.at(k).lo), finite_or_null(f.objective_intervals.at(k).hi)};
      o["interval"] = f.objective_intervals.at(k).method;
    }
    objectives.push_back(std::move(o));
  }
  j["objectives"] = std::move(objectives);
  return j;
}

long long duplicate_samples(const CampaignSpec& a, const CampaignSpec& b) {
  using Key = std::vector<double>;  // the draws; noise seeds differ between campaigns anyway
  const auto keys = [](const CampaignSpec& c, auto&& visit) {
    const Sampler sampler = campaign_sampler(c);
    std::vector<double> codes(c.dispersions.size());
    for (long long i = 0; i < c.samples; ++i) {
      draw_sample(c, sampler, i, codes.data());
      visit(Key(codes));
    }
  };
  std::set<Key> seen;
  keys(a, [&](Key k) { seen.insert(std::move(k)); });
  long long duplicates = 0;
  keys(b, [&](const Key& k) { duplicates += seen.count(k) ? 1 : 0; });
  return duplicates;
}

}  // namespace ftclab
