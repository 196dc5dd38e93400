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

// The figures of one gain vector on one batch.
struct BatchFigures {
  double objective = 0.0;               // the objective's aggregate
  std::vector<double> constraints;      // each constraint's aggregate (not its slack)
  std::vector<bool> satisfied;          // aggregate within its bound
  double success_rate = 0.0;            // successful runs / samples (a run with an error is a failure)
  long long samples = 0, diverged = 0, errors = 0;
  std::vector<double> objective_values;  // the penalised objective metric per sample, by sample index
  bool feasible() const;
};

// The figures of a finished campaign (controller 0 of each sample).
BatchFigures batch_figures(const TuneSpec& spec, const std::vector<SampleOutcome>& samples);

// Runs `campaign` (the training or the validation campaign of `spec`) with
// the gains (one per spec parameter). Returns false when the run was
// cancelled before every sample finished (figures then unset). Throws
// SpecError when the gains make an invalid scenario.
bool evaluate_gains(const TuneSpec& spec, const CampaignSpec& campaign, const std::vector<double>& gains,
                    const RunOptions& options, BatchFigures& figures);

// {"objective", "constraints": [{"metric", "aggregate", "alpha", "max"|"min",
// "value", "satisfied"}], "feasible", "success_rate", "samples", "diverged", "errors"}.
nlohmann::json batch_figures_json(const TuneSpec& spec, const BatchFigures& figures);

// How many samples of campaign `b` draw exactly the dispersion values of some
// sample of campaign `a` (their noise seeds differ anyway when drawn): 0 for
// the training and validation campaigns unless every dispersion takes few
// discrete values (choice, constant) or there is none.
long long duplicate_samples(const CampaignSpec& a, const CampaignSpec& b);

}  // namespace ftclab
