// Gain tuning (`ftclab tune`): NLopt searches the gains that minimise the
// objective on the training samples (common random numbers); then the
// initial and the best gains are both evaluated on the validation samples, a
// disjoint stream, and an improvement is claimed only there.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/montecarlo/runner.hpp"
#include "core/montecarlo/statistics.hpp"
#include "optimizer/falsify.hpp"
#include "optimizer/objective.hpp"
#include "optimizer/search.hpp"
#include "optimizer/tune_spec.hpp"

namespace ftclab {

struct TuneProgress {
  enum class Phase { search, worst_case, validation } phase = Phase::search;
  // Phase search: the tuning, evaluations counted over every round so far
  // and max_evaluations the whole budget (TuneSpec::evaluation_budget).
  // Phase worst_case: the round's worst-case search (best_objective: the worst value so far).
  SearchProgress search;
  // Multi-objective tuning, phase search: the generation just completed (its
  // evaluations, budget and ETA also in `search`; best_objective unused).
  bool multi_objective = false;
  ParetoProgress pareto;
  int round = 0;                         // phases search and worst_case
  std::string validating;                // phase validation: "initial" or "best"
  long long samples_done = 0, samples_total = 0;  // phase validation
  double elapsed_s = 0.0;
};

struct TuneOptions {
  int threads = 0;                            // > 0 overrides the campaign's threads
  const std::atomic<bool>* cancel = nullptr;  // checked between simulations
  // Search progress comes from the calling thread, validation progress from
  // a runner thread; never two calls at once.
  std::function<void(const TuneProgress&)> progress;
  Simulator simulator;                        // empty: ftclab::simulate (tests inject a plant)
  // Told the number of simulations each time some finish (RunOptions::count_runs).
  std::function<void(long long runs)> count_runs;
  std::function<void(const SearchRecord&)> on_evaluation;  // SearchControl::on_record
  std::function<void(const ParetoRecord&)> on_pareto_evaluation;  // multi-objective tuning: ParetoControl::on_record
  // Every rank runs the same search; each evaluation's samples are split
  // across the ranks and gathered, so every rank sees the same objective
  // values and the search path equals a one-process run's.
  Ranks* ranks = nullptr;

  // The runner's options of every campaign the tuner evaluates (training and validation).
  RunOptions run_options() const;
};

struct TunePoint {
  std::vector<double> gains;  // one per spec parameter
  long long evaluation = -1;  // its history index
  bool has_train = false, has_validation = false;
  BatchFigures train, validation;
};

// Best minus initial, per validation sample, of the penalised objective metric.
struct PairedDifference {
  long long samples = 0;
  MeanInterval difference;  // mean with its 95% interval; < 0: the best gains do better
  double best_better = 0.0, initial_better = 0.0, tie = 0.0;  // fractions of samples
};

// One round of adversarial tuning (spec.robust): its tuning on the training
// samples plus the fixed cases added so far, then a worst-case search on its
// best gains.
struct RobustRound {
  int round = 0;
  long long train_cases = 0;     // training samples + fixed cases it tuned on
  long long evaluations = 0;     // of its tuning
  std::vector<double> gains;     // its best
  double train_objective = 0.0;  // of its best gains on its training cases
  FalsifyCase worst;             // the worst case its gains leave (worst.found: the search found one)
  bool searched = false;         // that search ran to its end (not cancelled)
  long long worst_case_evaluations = 0;
  std::vector<std::vector<double>> added;  // box points added to the next round's training set
};

struct TuneResult {
  TuneSpec spec;
  // Every round's evaluations in order (one round without robust), numbered
  // on from round to round; search.best is the last round's best.
  SearchResult search;
  std::vector<RobustRound> rounds;  // spec.robust: one per round that tuned
  // Why the rounds ended: "rounds" (all ran), "stop_below", "no_case_found"
  // (the search found no valid case), "no_new_case" (every case it found is
  // in the training set already), "cancelled".
  std::string robust_stop;
  long long worst_case_simulations = 0;  // the worst-case searches' (also in `simulations`)
  TunePoint initial, best;
  bool validated = false;        // both points evaluated on the validation samples
  std::string validation_note;   // why not, when not
  long long validation_duplicates = 0;  // validation samples whose draws equal a training sample's
  PairedDifference paired;
  bool cancelled = false;        // during the search or the validation
  long long simulations = 0;
  double wall_s = 0.0;

  // (initial - best) / |initial| of the validation objective; NaN without validation.
  double validation_improvement() const;
  // The same on training; NaN when the best gains were tuned on another
  // training set than round 0's (adversarial rounds added cases).
  double train_improvement() const;
  // The paired 95% interval of best - initial on validation lies below 0.
  bool improvement_significant() const;
  // Lower validation objective, a significant paired improvement, and every
  // constraint of the best gains holding with 95% confidence on validation.
  bool improved_on_validation() const;
  // "20.3% better", or why no improvement is claimed ("no improvement",
  // "lower, but a constraint is violated on validation", ...).
  std::string validation_verdict() const;
  // "xtol: 87 evaluations, 5568 simulations in 41.2 s; validation cvar 0.0123 -> 0.0098 (20.3% better)"
  std::string brief() const;
};

// Runs the search, then the validation. A cancel request stops the search
// (the best point so far is kept) and skips the validation. Throws SpecError
// for a spec NLopt rejects and rethrows failures of the runner.
TuneResult tune(const TuneSpec& spec, const TuneOptions& options = {});

// The result document (docs/optimizer.md): the normalised spec, initial and
// best (gains, train, validation), the improvement, the termination, the
// evaluation count, the wall time and the history.
nlohmann::json tune_result_json(const TuneResult& result);

// history.csv: evaluation, (round: with spec.robust), one column per
// parameter, objective, one column per constraint aggregate, success_rate,
// feasible, gradient_probe, seconds.
std::string tune_history_csv(const TuneResult& result);
// Its header line and one record's line (each with its '\n'), as the job
// store keeps them while the search runs.
std::string tune_history_header(const TuneSpec& spec);
std::string tune_history_row(const TuneSpec& spec, const SearchRecord& record);

// The campaign's nominal scenario with the best gains (normalised document).
nlohmann::json tuned_scenario_json(const TuneResult& result);
// The best gains as a campaign contender, ready to paste into a campaign's
// "controllers": {"name": "<controller>_tuned", "type": controller, "gains":
// every gain of the type, the tuned ones at their best values}.
nlohmann::json tuned_contender_json(const TuneResult& result);

// Writes DIR/history.csv, then DIR/result.json, each atomically. Returns the result document.
nlohmann::json write_tune_outputs(const std::string& dir, const TuneResult& result);

}  // namespace ftclab
