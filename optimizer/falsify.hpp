// Worst-case search (`ftclab falsify`): a global NLopt algorithm looks for
// the point of the box where the fixed controller does worst (the metric is
// maximised; a diverged run counts as the divergence penalty). Then, with the
// same number of simulations, plain random sampling over the box, so that the
// user sees whether the search beat sampling. The worst case found is re-run
// with its trace and can be saved as a scenario that `ftclab simulate` replays.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/montecarlo/runner.hpp"
#include "optimizer/falsify_spec.hpp"
#include "optimizer/search.hpp"

namespace ftclab {

struct FalsifyOptions {
  int threads = 0;                            // > 0 overrides the spec's (random baseline)
  const std::atomic<bool>* cancel = nullptr;  // checked between simulations and every kCancelCheckSteps steps of one
  std::function<void(const SearchProgress&)> progress;  // after each search evaluation
  Simulator simulator;                        // empty: ftclab::simulate (tests plant a worst case)
  // Told the number of simulations each time some finish (RunOptions::count_runs).
  std::function<void(long long runs)> count_runs;
  std::function<void(const SearchRecord&)> on_evaluation;  // SearchControl::on_record
  std::function<bool(bool)> agree_stop;  // SearchControl::agree_stop (MPI ranks searching in lockstep)
};

// One case: where in the box, what the metric was.
struct FalsifyCase {
  bool found = false;
  long long index = -1;        // search: history index; random: sample index
  std::vector<double> values;  // one per box dimension
  double value = 0.0;          // the metric with the divergence penalty
  Metrics metrics;
};

struct FalsifyResult {
  FalsifySpec spec;
  SearchResult search;      // objective = -(metric value); +inf for an invalid combination
  FalsifyCase worst;        // of the search
  FalsifyCase nominal;      // the search's first point
  FalsifyCase random_worst; // of the random baseline
  long long random_samples = 0, random_errors = 0;
  bool random_done = false;
  SimResult worst_run;          // the worst case re-run with its trace
  bool replay_matches = false;  // the re-run's metric equals the search's (determinism)
  nlohmann::json worst_scenario;  // the worst case as a normalised scenario document
  bool cancelled = false;
  double wall_s = 0.0;

  bool search_beat_sampling() const { return worst.found && random_worst.found && worst.value > random_worst.value; }
  // "max_evaluations: worst max_error_after_settle 0.31 (search) vs 0.12 (random, 200 samples)"
  std::string brief() const;
};

// Runs the search, the baseline (skipped when cancelled) and the re-run.
FalsifyResult falsify(const FalsifySpec& spec, const FalsifyOptions& options = {});

// The search alone (search, worst, nominal and cancelled set; no baseline, no
// re-run): what an adversarial tuning round runs.
FalsifyResult search_worst_case(const FalsifySpec& spec, const FalsifyOptions& options = {});

// Up to k found cases of the search, worst first, each at least
// kDistinctCases apart (largest unit-cube coordinate difference) from the
// cases picked before it and from `taken`, so that k cases are k places in
// the box rather than one place k times.
inline constexpr double kDistinctCases = 0.05;
std::vector<FalsifyCase> worst_cases(const FalsifyResult& search, int k, const std::vector<std::vector<double>>& taken = {});

nlohmann::json falsify_result_json(const FalsifyResult& result);

// history.csv: evaluation, one column per box path, the metric, diverged, error, seconds.
std::string falsify_history_csv(const FalsifyResult& result);
// Its header line and one record's line (each with its '\n').
std::string falsify_history_header(const FalsifySpec& spec);
std::string falsify_history_row(const SearchRecord& record);

// Writes DIR/history.csv, DIR/worst_trace.csv, DIR/worst_scenario.json, then
// DIR/result.json, each atomically. Returns the result document.
nlohmann::json write_falsify_outputs(const std::string& dir, const FalsifyResult& result);

}  // namespace ftclab
