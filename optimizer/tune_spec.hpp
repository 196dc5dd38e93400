// The tune spec: which gains of which controller to tune, over which
// Monte-Carlo campaign, against which objective and constraints, with which
// NLopt algorithm and budget. Mapped to and from JSON here, in one place;
// docs/optimizer.md is the user's reference.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/montecarlo/campaign_spec.hpp"
#include "optimizer/aggregate.hpp"
#include "optimizer/falsify_spec.hpp"
#include "optimizer/pareto.hpp"
#include "optimizer/search.hpp"

namespace ftclab {

struct TuneParameter {
  std::string name;              // a gain of the controller (gains.hpp)
  double low = 0.0, high = 0.0;  // low == high: fixed at that value, not searched
  bool log = false;              // optimise log(gain); default: the gain's registry hint (when low > 0)
  double initial = 0.0;          // default: the scenario's gain
};

// aggregate <= max (upper) or aggregate >= min (!upper).
struct TuneConstraint {
  MetricAggregate value;
  double bound = 0.0;
  bool upper = true;
  // The search aims this far inside the bound (default 1% of |bound|; 0 for
  // a quantile, which is searched on its 95% confidence bound instead), so
  // that a method converging from outside ends feasible; feasibility itself
  // is judged against the bound.
  double margin = 0.0;
  // c(x) for NLopt (<= 0 is feasible), from the aggregate.
  double slack(double aggregate) const { return upper ? aggregate - bound : bound - aggregate; }
};

// Adversarial rounds (docs/optimizer.md, "Adversarial rounds"): after each
// tuning round a worst-case search over `box` on the round's best gains; its
// `add_worst` worst cases join the training set as fixed scenarios and the
// next round tunes from those gains. Round 0 is plain tuning; rounds 1..rounds
// follow unless the worst case found falls below stop_below.
struct RobustSettings {
  int rounds = 1;
  // Default: every uniform, loguniform or normal dispersion of the campaign
  // over its range (a normal: its truncation within mean +- 3 std).
  std::vector<BoxDimension> box;
  SearchSettings search;  // a global algorithm; falsify's defaults
  int add_worst = 1;
  std::optional<double> stop_below;  // absent: always run every round
};

inline constexpr int kMaxRobustRounds = 100;
inline constexpr int kMaxAddWorst = 100;
inline constexpr int kMaxConstraints = 100;  // constraints of a tune, at most

struct TuneSpec {
  // The training campaign: samples = train_samples, controllers = {controller},
  // its scenario's controller block of type `controller`.
  CampaignSpec campaign;
  std::string controller;  // a registered controller; default: the campaign scenario's
  std::vector<TuneParameter> parameters;
  MetricAggregate objective;  // with objectives: objectives[0]
  // Multi-objective (Pareto) tuning, "objectives" instead of "objective":
  // 2 or 3 aggregates, minimised together by pagmo2 with `pareto`'s settings
  // (docs/optimizer.md, "Pareto tuning"). Empty: one objective, NLopt.
  std::vector<MetricAggregate> objectives;
  ParetoSettings pareto;  // used when objectives is not empty
  std::vector<TuneConstraint> constraints;
  SearchSettings search;  // search.constraints == constraints.size()
  long long train_samples = 64;
  long long validation_samples = 1000;  // 0: no validation (no improvement is claimed)
  std::uint64_t validation_seed = 0;    // default: derived from the campaign seed (validation_seed_for)
  std::optional<RobustSettings> robust;  // absent: plain tuning

  // Rounds of NLopt searches (1 without robust) and their evaluation budget
  // together (0: no limit): what the service's progress counts to.
  int tuning_rounds() const { return robust ? robust->rounds + 1 : 1; }
  long long evaluation_budget() const {
    return multi_objective() ? pareto.evaluation_budget() : search.max_evaluations * tuning_rounds();
  }
  bool multi_objective() const { return !objectives.empty(); }
};

// Parses and validates a tune document. Absent keys take defaults
// (docs/optimizer.md). Every error is a SpecError with the JSON Pointer of the
// offending field (campaign errors under "/campaign"). "scenario_file" inside
// the campaign is resolved only by load_tune_document.
TuneSpec tune_from_json(const nlohmann::json& doc);

// The normalised document: every key explicit; tune_from_json of it gives the same spec.
nlohmann::json tune_to_json(const TuneSpec& spec);

// Reads a tune file; "/campaign/scenario_file" is read relative to its folder.
nlohmann::json load_tune_document(const std::string& file);

// The default validation seed: a 53-bit hash of the campaign seed, never equal
// to it. Validation sample i depends on (validation seed, i) and training
// sample i on (campaign seed, i): two different counter-based streams.
std::uint64_t validation_seed_for(std::uint64_t campaign_seed);

// The validation campaign: the training campaign with the validation seed and
// validation_samples samples (requires validation_samples >= 1).
CampaignSpec validation_campaign(const TuneSpec& spec);

// The search variables of the spec's parameters.
std::vector<Variable> tune_variables(const TuneSpec& spec);

// The campaign scenario (parsed) with the gains set, one value per parameter.
// Throws SpecError when the gains make an invalid scenario.
Scenario scenario_with_gains(const TuneSpec& spec, const std::vector<double>& gains);

// The worst-case search of an adversarial round (spec.robust set): the
// campaign scenario with the gains, over the robust box, maximising the
// objective's metric with its divergence penalty. falsify_scenario of it and
// a box point is that point's fixed training case.
FalsifySpec worst_case_spec(const TuneSpec& spec, const std::vector<double>& gains);

}  // namespace ftclab
