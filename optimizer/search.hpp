// Bounded minimisation with NLopt over a box of named variables, for
// objectives that are expensive, have no gradient and may be stopped at any
// time: the engine under `ftclab tune` (gains) and `ftclab falsify` (scenario
// fields).
//
// The NLopt vector is the unit cube: variable v in [low, high] on a linear
// or log scale is z = (t(v) - t(low)) / (t(high) - t(low)), t = identity or
// log. Variables with low == high are fixed and left out of the vector (NLopt
// 2.7.1 ignores a forced stop when a bound pair is equal). The initial point
// is evaluated first; every evaluation is recorded; the best point is kept
// here (feasible first, then lowest objective), not taken from NLopt (older
// COBYLA can return its last point). Points NLopt asks for twice are not
// re-evaluated. Algorithms that use gradients get forward differences of step
// gradient_step in the cube, each probe an evaluation.
//
// Budget, time limit and cancellation are ftclab's, checked before each
// evaluation; the objective may also throw nlopt::forced_stop (a cancel
// noticed mid-evaluation). Either way NLopt is stopped with nlopt_force_stop
// and the result keeps what was evaluated.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <nlopt.h>

namespace ftclab {

struct Variable {
  std::string name;
  double low = 0.0, high = 1.0;  // finite, low <= high; log scale: low > 0
  bool log = false;
  double initial = 0.0;          // in [low, high]
  bool fixed() const { return low == high; }
};

struct SearchSettings {
  nlopt_algorithm algorithm = NLOPT_LN_BOBYQA;
  bool has_local = false;  // local_algorithm is used (AUGLAG, MLSL)
  nlopt_algorithm local_algorithm = NLOPT_LN_BOBYQA;
  long long max_evaluations = 200;  // 0: no limit (local algorithms only)
  double max_seconds = 0.0;         // 0: no limit
  double xtol_abs = 1e-4;           // stop when a step moves less than this in every cube coordinate; 0: off
  double ftol_rel = 0.0;            // stop when the objective changes by less than this fraction; 0: off
  double gradient_step = 1e-3;      // forward-difference step in the cube (gradient algorithms)
  std::uint64_t seed = 1;           // nlopt_srand, on the calling thread
  int constraints = 0;              // number of inequality constraints c_j(x) <= 0
  // NLopt sees c_j + margin_j (empty: no margins): methods that approach the
  // boundary from outside (COBYLA, AUGLAG) then end inside it. Feasibility
  // and the best point use c_j itself.
  std::vector<double> constraint_margins;
};

struct PointValue {
  double objective = 0.0;           // minimised
  std::vector<double> constraints;  // c_j; feasible when every c_j <= 0
  nlohmann::json details;           // anything the caller wants to keep with the record
};

// Evaluates the variables' values (natural units, one per variable, fixed
// ones included). May throw nlopt::forced_stop to stop the search (the point
// is then not recorded); any other exception stops the search and is
// rethrown by minimize_box.
using PointFunction = std::function<PointValue(const std::vector<double>& values)>;

struct SearchRecord {
  long long evaluation = 0;    // 0-based; 0 is the initial point
  std::vector<double> values;  // natural units, every variable
  PointValue value;
  bool feasible = true;
  bool gradient_probe = false;  // a finite-difference probe
  double seconds = 0.0;         // wall time since the start, at the end of this evaluation
};

enum class SearchStop {
  ftol,              // NLOPT_FTOL_REACHED
  xtol,              // NLOPT_XTOL_REACHED
  success,           // NLOPT_SUCCESS (generic) or NLOPT_STOPVAL_REACHED
  max_evaluations,   // ftclab's budget
  max_seconds,       // ftclab's time limit
  cancelled,         // the cancel flag (SIGINT, the server's cancel)
  roundoff_limited,  // NLOPT_ROUNDOFF_LIMITED
  failure,           // NLOPT_FAILURE and friends
  fixed              // nothing to optimise: every variable is fixed
};
const char* to_string(SearchStop s);

struct SearchProgress {
  long long evaluations = 0;
  long long max_evaluations = 0;  // 0: no limit
  double best_objective = 0.0;    // of the best record so far
  bool best_feasible = true;
  double elapsed_s = 0.0;
  double eta_s = -1.0;  // from the budget or the time limit; -1 when unknown
};

struct SearchControl {
  const std::atomic<bool>* cancel = nullptr;  // checked before each evaluation
  std::function<void(const SearchProgress&)> progress;  // after each evaluation, on the calling thread
  // Each new record as soon as it is in the history (before `progress`), on
  // the calling thread: a job store keeps the history of a run that dies.
  std::function<void(const SearchRecord&)> on_record;
  // Searches run in lockstep by several processes (MPI ranks): combines each
  // process's stop wish (cancel, time limit) before an evaluation, so that
  // all stop at the same one. Empty: this process decides alone.
  std::function<bool(bool)> agree_stop;
};

struct SearchResult {
  std::vector<SearchRecord> history;
  long long best = -1;  // index into history (-1 only when nothing was evaluated)
  SearchStop stop = SearchStop::success;
  nlopt_result nlopt_code = NLOPT_SUCCESS;  // what nlopt_optimize returned
  std::string message;                      // the termination in words
  double wall_s = 0.0;
  long long evaluations() const { return static_cast<long long>(history.size()); }
  const SearchRecord& best_record() const { return history.at(static_cast<std::size_t>(best)); }
};

// Runs the search. Throws SpecError for settings NLopt rejects (see
// check_search_setup), std::invalid_argument for inconsistent variables, and
// rethrows an exception of the objective other than nlopt::forced_stop.
SearchResult minimize_box(const std::vector<Variable>& variables, const SearchSettings& settings,
                          const PointFunction& objective, const SearchControl& control = {});

// Checks the settings against NLopt before any expensive evaluation: the
// algorithm is compiled in, takes the constraints (SpecError at
// "/constraints") and the local algorithm (at "/local_algorithm"), global
// algorithms have a budget (at "/max_evaluations"), and NLopt accepts the
// whole setup for `free_variables` dimensions (a dry run on a dummy
// objective; SpecError at "/algorithm" with NLopt's message).
void check_search_setup(const SearchSettings& settings, int free_variables);

// The unit-cube coordinate of v and back (exact at the ends).
double to_unit(const Variable& var, double v);
double from_unit(const Variable& var, double z);

// "evaluation budget used (200 evaluations)" and the like.
std::string describe_stop(SearchStop stop, const SearchSettings& settings, nlopt_result code);

// The best record's index: feasible before infeasible, then the lowest
// objective (infeasible: the smallest total violation), then the earliest.
long long best_index(const std::vector<SearchRecord>& history);

}  // namespace ftclab
