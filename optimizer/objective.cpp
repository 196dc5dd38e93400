#include "optimizer/objective.hpp"

#include <algorithm>
#include <set>

#include "core/montecarlo/sampling.hpp"
#include "core/scenario/scenario_json.hpp"

namespace ftclab {

bool BatchFigures::feasible() const {
  return std::all_of(satisfied.begin(), satisfied.end(), [](bool s) { return s; });
}

BatchFigures batch_figures(const TuneSpec& spec, const std::vector<SampleOutcome>& samples) {
  BatchFigures f;
  f.samples = static_cast<long long>(samples.size());
  long long successes = 0;
  f.objective_values.reserve(samples.size());
  for (const SampleOutcome& s : samples) {
    const RunRecord& r = s.runs.at(0);
    if (!r.ok()) ++f.errors;
    else if (r.metrics.diverged) ++f.diverged;
    if (r.ok() && r.metrics.success) ++successes;
    f.objective_values.push_back(penalised_value(spec.objective, r));
  }
  f.objective = aggregate(spec.objective.aggregate, spec.objective.alpha, f.objective_values);
  for (const TuneConstraint& c : spec.constraints) {
    const double v = aggregate_runs(c.value, samples);
    f.constraints.push_back(v);
    f.satisfied.push_back(c.slack(v) <= 0);
  }
  f.success_rate = f.samples > 0 ? static_cast<double>(successes) / static_cast<double>(f.samples) : 0.0;
  return f;
}

bool evaluate_gains(const TuneSpec& spec, const CampaignSpec& campaign, const std::vector<double>& gains,
                    const RunOptions& options, BatchFigures& figures) {
  CampaignSpec c = campaign;
  c.scenario = scenario_to_json(scenario_with_gains(spec, gains));
  const CampaignResult result = run_campaign(c, options);
  if (static_cast<long long>(result.samples.size()) != c.samples) return false;  // cancelled part-way
  figures = batch_figures(spec, result.samples);
  return true;
}

nlohmann::json batch_figures_json(const TuneSpec& spec, const BatchFigures& f) {
  nlohmann::json constraints = nlohmann::json::array();
  for (std::size_t k = 0; k < spec.constraints.size(); ++k) {
    const TuneConstraint& c = spec.constraints[k];
    nlohmann::json j = metric_aggregate_json(c.value);
    j[c.upper ? "max" : "min"] = c.bound;
    j["value"] = f.constraints.at(k);
    j["satisfied"] = static_cast<bool>(f.satisfied.at(k));
    constraints.push_back(std::move(j));
  }
  return {{"objective", f.objective},   {"constraints", constraints}, {"feasible", f.feasible()},
          {"success_rate", f.success_rate}, {"samples", f.samples},     {"diverged", f.diverged},
          {"errors", f.errors}};
}

long long duplicate_samples(const CampaignSpec& a, const CampaignSpec& b) {
  using Key = std::vector<double>;  // the draws; noise seeds differ between campaigns anyway
  const auto keys = [](const CampaignSpec& c, auto&& visit) {
    const Sampler sampler(c.sampler, c.seed, c.samples, static_cast<int>(c.dispersions.size()));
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
