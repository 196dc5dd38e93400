// Multi-objective gain tuning (`ftclab tune` with "objectives"): pagmo2
// (pareto.hpp) searches the gains on the training samples (common random
// numbers: every evaluation runs the same samples), then every point of the
// final non-dominated set is re-run on the same validation samples, a
// disjoint stream, where its objectives get 95% intervals and its
// constraints their confidence verdicts (docs/optimizer.md, "Pareto tuning").
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimizer/objective.hpp"
#include "optimizer/pareto.hpp"
#include "optimizer/tune.hpp"

namespace ftclab {

struct ParetoTunePoint {
  long long evaluation = -1;  // its history index
  std::vector<double> gains;  // one per spec parameter
  BatchFigures train;
  bool has_validation = false;
  BatchFigures validation;
  // No other front point's validation objectives Pareto-dominate its own.
  bool non_dominated_on_validation = false;
};

struct ParetoTuneResult {
  TuneSpec spec;
  ParetoResult search;
  std::vector<ParetoTunePoint> front;  // the final non-dominated set, in history order
  long long knee = -1;                 // index into front (knee_index of the training objectives)
  bool validated = false;              // every front point ran on the validation samples
  std::string validation_note;         // why not, when not
  long long validation_duplicates = 0;  // validation samples whose draws equal a training sample's
  long long validation_non_dominated = 0;  // front points with non_dominated_on_validation
  long long validation_confident = 0;      // front points whose constraints all hold with 95% confidence
  bool cancelled = false;  // during the search or the validation
  long long simulations = 0;
  double wall_s = 0.0;

  // "nsga2: every generation ran (20 generations, 504 evaluations), 33256 simulations in 41.0 s; front 12 points,
  // hypervolume 0.0123; on validation 10 non-dominated, 12 keep every constraint with 95% confidence"
  std::string brief() const;
};

// Runs the search, then the validation of the front. spec.multi_objective()
// must hold. A cancel stops the search (the last complete population's
// front is kept) and skips the validation. Uses options.threads, cancel,
// simulator, count_runs, ranks, progress and on_pareto_evaluation.
ParetoTuneResult pareto_tune(const TuneSpec& spec, const TuneOptions& options = {});

// The result document: spec, pareto (the front: gains, train, validation),
// knee, hypervolume (reference point, per generation), validation,
// termination, counts, history (docs/optimizer.md).
nlohmann::json pareto_tune_result_json(const ParetoTuneResult& result);

// history.csv: evaluation, generation, one column per parameter, one per
// objective (objective<k>_<metric>), one per constraint (constraint<k>_<metric>,
// the searched value), success_rate, feasible, violation, seconds. Without
// `gains` the parameters' columns are left out (a compare's one history,
// whose contenders tune different gains).
std::string pareto_history_header(const TuneSpec& spec, bool gains = true);
std::string pareto_history_row(const TuneSpec& spec, const ParetoRecord& record, bool gains = true);
std::string pareto_history_csv(const ParetoTuneResult& result);

// The campaign's nominal scenario with the knee point's gains (normalised document).
nlohmann::json pareto_knee_scenario_json(const ParetoTuneResult& result);

// Writes DIR/history.csv, then DIR/result.json, each atomically. Returns the result document.
nlohmann::json write_pareto_tune_outputs(const std::string& dir, const ParetoTuneResult& result);

}  // namespace ftclab
