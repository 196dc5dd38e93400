// `ftclab compare`: every contender of a compare spec tuned in turn with the
// tune engine (the same training samples, the same budget), then every
// contender's initial and tuned gains on the same validation samples
// (tune() validates both), and each pair of contenders compared sample by
// sample on the objective metric there. With "objectives" every contender
// gets a Pareto tuning instead and the fronts are compared
// (compare_pareto.hpp): no pairs, no ECDFs.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimizer/compare_pareto.hpp"
#include "optimizer/compare_spec.hpp"
#include "optimizer/pareto_tune.hpp"
#include "optimizer/tune.hpp"

namespace ftclab {

struct CompareOptions {
  int threads = 0;                            // > 0 overrides the campaign's threads
  const std::atomic<bool>* cancel = nullptr;  // stops the running contender; the later ones do not start
  std::function<void(std::size_t contender, const TuneProgress&)> progress;
  std::function<void(std::size_t contender, const SearchRecord&)> on_evaluation;
  std::function<void(std::size_t contender, const ParetoRecord&)> on_pareto_evaluation;  // with "objectives"
  Simulator simulator;   // empty: ftclab::simulate (tests inject a plant)
  // Told the number of simulations each time some finish (RunOptions::count_runs).
  std::function<void(long long runs)> count_runs;
  Ranks* ranks = nullptr;  // as for tune: each evaluation's samples split across the ranks
};

// Contender a against contender b on the validation samples, with the
// initial or the tuned gains of both: per sample, the penalised objective
// metric of a minus b's.
struct ComparePair {
  std::size_t a = 0, b = 0;
  bool tuned = true;
  long long samples = 0;
  double a_lower_share = 0.0, b_lower_share = 0.0;  // fractions of samples where one is strictly lower
  MeanInterval difference;                          // mean of a - b with its 95% t interval
  double success_only_a = 0.0, success_only_b = 0.0;  // fractions where only one succeeded
  bool significant() const;                         // the interval excludes 0
};

struct CompareResult {
  CompareSpec spec;
  std::vector<TuneResult> contenders;  // those that ran, in spec order (a cancel leaves the later ones out)
  std::vector<ComparePair> paired;     // every pair of validated contenders, initial then tuned gains
  // With "objectives" (spec.multi_objective()), instead of contenders and paired:
  std::vector<ParetoTuneResult> fronts;  // those that ran, in spec order
  CombinedFront combined;
  bool cancelled = false;
  long long simulations = 0;
  double wall_s = 0.0;

  // One sentence per pair of validated contenders, on the tuned gains (with
  // "objectives": one per contender, combined_front_verdicts); each
  // at 95% on its own (no correction for the number of pairs), with a caveat
  // when the winner's constraints do not hold with 95% confidence.
  std::vector<std::string> verdicts() const;
  // "3 of 3 contenders, 360 evaluations, 21120 simulations in 95.1 s"
  std::string brief() const;
};

CompareResult compare(const CompareSpec& spec, const CompareOptions& options = {});

// result.json: the normalised spec, contenders [{controller, evaluations,
// termination, initial: {gains, train, validation}, tuned: {...}, improvement,
// robust}],
// paired [...], verdict [...], counts and wall time. With "objectives":
// contenders [pareto_contender_json], combined (combined_front_json), paired [].
nlohmann::json compare_result_json(const CompareResult& result);

// The service's one history of a compare job: every contender's evaluations
// in turn, "contender,evaluation,objective,feasible,success_rate,seconds"
// ("round" after "evaluation" with a robust block; the gains are in each contender's history-<controller>.csv and result).
// With "objectives": "contender," and the columns of pareto_history_header without the gains.
std::string compare_history_header(const CompareSpec& spec);
std::string compare_history_row(const CompareSpec& spec, std::size_t contender, const SearchRecord& record);
std::string compare_history_row(const CompareSpec& spec, std::size_t contender, const ParetoRecord& record);
std::string compare_history_csv(const CompareResult& result);

// DIR/history-<controller>.csv for each contender that ran, then
// DIR/result.json, each atomically. Returns the result document.
nlohmann::json write_compare_outputs(const std::string& dir, const CompareResult& result);

}  // namespace ftclab
