// The tuning objective: a gain vector evaluated on a batch of Monte-Carlo
// samples. The gains are set on the campaign scenario, the campaign is run
// (run_campaign: parallel, bit-identical for any thread count), and the
// objective and constraint aggregates are taken over its samples. The
// training campaign has a fixed seed and sample count, so every evaluation
// sees the same samples (common random numbers) and the objective is a
// deterministic function of the gains.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/montecarlo/runner.hpp"
#include "optimizer/tune_spec.hpp"

namespace ftclab {

// One constraint on one batch (docs/optimizer.md, "Confidence").
struct ConstraintFigures {
  double estimate = 0.0;   // the aggregate
  bool satisfied = false;  // the estimate within the bound
  // Quantile aggregates: the distribution-free one-sided 95% confidence
  // bound of the quantile on the side the bound limits (upper for a max,
  // lower for a min) from the batch's order statistics; NaN when the batch
  // is too small to give one (the 0.99-quantile needs 299 samples), and for
  // the other aggregates, whose point value stands alone.
  double bound_95 = 0.0;
  bool holds_with_confidence = false;  // bound_95 within the bound; other aggregates: = satisfied
  // What the search constrains: bound_95, or when the batch is too small the
  // most conservative order statistic (its max for a max); the estimate for
  // the other aggregates.
  double searched = 0.0;
};

// The figures of one gain vector on one batch.
struct BatchFigures {
  double objective = 0.0;                     // the objective's aggregate
  std::vector<ConstraintFigures> constraints;  // one per spec constraint
  long long samples = 0, successes = 0, diverged = 0, errors = 0;
  double success_rate = 0.0;      // successes / samples (a run with an error is a failure)
  double success_lower_95 = 0.0;  // Clopper-Pearson one-sided 95% lower bound on P(success)
  // With spec.objectives (multi-objective tuning): each one's aggregate and
  // its 95% interval (aggregate_interval_95), in spec order.
  std::vector<double> objectives;
  std::vector<AggregateInterval> objective_intervals;
  std::vector<double> objective_values;  // the penalised objective metric per sample, by sample index
  std::vector<char> success_values;      // per sample, by sample index: 1 when the run succeeded
  bool feasible() const;                     // every constraint satisfied (point estimates)
  bool feasible_with_confidence() const;     // every constraint holds with confidence
};

// The figures of a finished campaign (controller 0 of each sample).
// `intervals`: also each objective's 95 % interval (a cvar's is a bootstrap of
// the samples, so it is computed only where it is reported: the validation).
BatchFigures batch_figures(const TuneSpec& spec, const std::vector<SampleOutcome>& samples, bool intervals = false);

// Runs `campaign` (the training or the validation campaign of `spec`) with
// the gains (one per spec parameter), then the fixed cases: points of the
// robust box (worst_case_spec), which follow the samples in the batch.
// Returns false when the run was cancelled before every sample finished
// (figures then unset). Throws SpecError when the gains make an invalid scenario.
bool evaluate_gains(const TuneSpec& spec, const CampaignSpec& campaign, const std::vector<double>& gains,
                    const RunOptions& options, BatchFigures& figures,
                    const std::vector<std::vector<double>>& fixed_cases = {}, bool intervals = false);

// {"NAME": value} for the spec's parameters, in their order.
nlohmann::json gains_json(const TuneSpec& spec, const std::vector<double>& gains);

// {"objective", "constraints": [{"metric", "aggregate", "alpha", "max"|"min",
// "value", "satisfied", and for quantiles "estimate", "upper_95"|"lower_95",
// "searched"; "holds_with_confidence"}], "feasible", "feasible_with_confidence",
// "runs", "successes", "success_rate", "success_lower_95", "samples",
// "diverged", "errors"}.
nlohmann::json batch_figures_json(const TuneSpec& spec, const BatchFigures& figures);
// The same for multi-objective tuning: "objectives": [{"metric", "aggregate",
// "alpha", "divergence_penalty", "value", and with intervals "ci95": [lo, hi]
// (null ends where none), "interval"}] instead of "objective".
nlohmann::json batch_figures_json(const TuneSpec& spec, const BatchFigures& figures, bool intervals);

// How many samples of campaign `b` draw exactly the dispersion values of some
// sample of campaign `a` (their noise seeds differ anyway when drawn): 0 for
// the training and validation campaigns unless every dispersion takes few
// discrete values (choice, constant) or there is none.
long long duplicate_samples(const CampaignSpec& a, const CampaignSpec& b);

}  // namespace ftclab
