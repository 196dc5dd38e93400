// Multi-objective minimisation with pagmo2 over a box of named variables:
// the engine under multi-objective `ftclab tune` (docs/optimizer.md,
// "Pareto tuning"), beside search.hpp (NLopt, one objective). pagmo stays
// inside optimizer/pareto.cpp: this header names none of its types.
//
// The variables live in the unit cube, as for NLopt (to_unit / from_unit of
// search.hpp); fixed variables are left out of pagmo's vector. Every point
// pagmo asks for goes through one batch function (a whole population or
// offspring at a time, pagmo's batch fitness evaluation), in pagmo's order,
// so a search is a pure function of the settings and of the batch function's
// values: the same for any thread count and, when every MPI rank runs the
// same search, for any rank count.
//
// Constraints are handled by constrained dominance (Deb's rule), written
// into the fitness that pagmo sees: a feasible point keeps its objectives;
// an infeasible one gets kInfeasibleFitness * (1 + v) in every objective, v
// its total violation; feasible objectives are divided by fixed positive
// scales (their ranges over the initial population), which leaves dominance
// as it is. So a feasible point dominates every infeasible one,
// of two infeasible points the smaller violation dominates, and among
// feasible points plain Pareto dominance decides.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimizer/search.hpp"

namespace ftclab {

// random: the baseline of the others, not a search (uniform points of the
// cube, each generation `population` new ones; its population is the
// non-dominated set of everything evaluated so far, an archive).
enum class ParetoAlgorithm { nsga2, moead, nspso, random };
inline constexpr ParetoAlgorithm kParetoAlgorithms[] = {ParetoAlgorithm::nsga2, ParetoAlgorithm::moead,
                                                        ParetoAlgorithm::nspso, ParetoAlgorithm::random};
const char* to_string(ParetoAlgorithm a);
// "nsga2", "moead", "nspso", "random"; false for any other name.
bool pareto_algorithm_by_name(const std::string& name, ParetoAlgorithm& out);

// What an infeasible point's objectives are scaled from (see above); no
// feasible objective may reach it (they are clamped below it for pagmo).
inline constexpr double kInfeasibleFitness = 1e100;

inline constexpr int kMinObjectives = 2, kMaxObjectives = 3;
inline constexpr int kMaxPopulation = 10000;
inline constexpr int kMaxGenerations = 100000;

struct ParetoSettings {
  ParetoAlgorithm algorithm = ParetoAlgorithm::nsga2;
  int population = 24;   // nsga2: a multiple of 4, at least 8; moead, nspso, random: at least 4
  int generations = 20;  // each evaluates `population` new points, after the initial population
  double max_seconds = 0.0;  // 0: no limit; checked before each generation
  std::uint32_t seed = 1;    // the initial population's and the algorithm's random choices
  // Empty: derived from the initial population (reference_rule()).
  std::vector<double> reference_point;
  // The spec's key that set the budget: "/generations" or "/max_evaluations"
  // (a limit's error names the key the user wrote).
  std::string budget_pointer = "/generations";
  // population * (generations + 1).
  long long evaluation_budget() const {
    return static_cast<long long>(population) * (static_cast<long long>(generations) + 1);
  }
};

// The default reference point's rule in words (result.json states it).
std::string reference_rule();

struct ParetoValue {
  std::vector<double> objectives;   // minimised, one per objective
  std::vector<double> constraints;  // c_j; feasible when every c_j <= 0
  nlohmann::json details;           // anything the caller wants to keep with the record
};

// Evaluates a batch of points (natural units, every variable, fixed ones
// included) into `values` (one per point, in order). Returns false when the
// batch was cancelled: nothing of it is recorded and the search stops.
using BatchFunction =
    std::function<bool(const std::vector<std::vector<double>>& points, std::vector<ParetoValue>& values)>;

struct ParetoRecord {
  long long evaluation = 0;  // 0-based, in the order of evaluation
  int generation = 0;        // 0: the initial population
  std::vector<double> values;  // natural units, every variable
  ParetoValue value;
  bool feasible = true;
  double violation = 0.0;  // sum of max(0, c_j)
  double seconds = 0.0;    // wall time since the start, at the end of its batch
};

struct ParetoGeneration {
  int generation = 0;
  long long evaluations = 0;  // evaluated so far
  double hypervolume = 0.0;   // of the population's feasible points, w.r.t. the reference point
  long long front_size = 0;   // the population's non-dominated points (constrained dominance)
  long long feasible = 0;     // of the population
};

struct ParetoProgress {
  int generation = 0, generations = 0;
  long long evaluations = 0, max_evaluations = 0;
  double hypervolume = 0.0;
  long long front_size = 0;
  double elapsed_s = 0.0;
  double eta_s = -1.0;  // -1 when unknown
};

struct ParetoControl {
  const std::atomic<bool>* cancel = nullptr;  // checked before each batch
  std::function<void(const ParetoProgress&)> progress;  // after each generation
  std::function<void(const ParetoRecord&)> on_record;   // each record as soon as its batch is done
  // As SearchControl::agree_stop: every MPI rank stops before the same batch.
  std::function<bool(bool)> agree_stop;
};

struct ParetoResult {
  std::vector<ParetoRecord> history;
  // History indices of the last complete population's non-dominated points
  // (constrained dominance; one per distinct point), in history order.
  std::vector<long long> front;
  std::vector<ParetoGeneration> generations;  // one per complete population, from generation 0
  std::vector<double> reference_point;
  bool reference_given = false;  // from the settings; else reference_rule()
  SearchStop stop = SearchStop::max_evaluations;  // max_evaluations (every generation ran), max_seconds, cancelled
  std::string message;
  double wall_s = 0.0;
  long long evaluations() const { return static_cast<long long>(history.size()); }
};

// Runs the search: the initial population, then settings.generations
// generations, one pagmo evolve of one generation each. Throws SpecError for
// settings pagmo rejects (check_pareto_setup) and rethrows an exception of
// the batch function.
ParetoResult pareto_search(const std::vector<Variable>& variables, int objectives, int constraints,
                           const ParetoSettings& settings, const BatchFunction& evaluate,
                           const ParetoControl& control = {});

// Checks the settings for `free_variables` and `objectives` before any
// evaluation: SpecError at "/population", "/reference_point", "/parameters".
void check_pareto_setup(const ParetoSettings& settings, int free_variables, int objectives);

// pagmo's hypervolume of the points that are strictly better than `reference`
// in every objective (the others add nothing); 0 when there is none.
double hypervolume(const std::vector<std::vector<double>>& points, const std::vector<double>& reference);

// The indices of the points that no other point Pareto-dominates (minimised);
// of equal points only the first.
std::vector<std::size_t> non_dominated(const std::vector<std::vector<double>>& points);

// The point that constrained dominance compares (the rule above): a feasible
// point's objectives, each divided by scale[j] (none: unscaled) and kept
// below kInfeasibleFitness; an infeasible one's kInfeasibleFitness * (1 + v)
// in every objective. Pareto dominance of these is constrained dominance.
std::vector<double> constrained_dominance_point(const std::vector<double>& objectives, bool feasible, double violation,
                                                const std::vector<double>& scale = {});

// The derived reference point of reference_rule() for these (feasible)
// points: per objective the worst value plus 10% of the range (of
// max(|worst|, 1) when the range is 0); empty for no point.
std::vector<double> derived_reference_point(const std::vector<std::vector<double>>& points);

// The knee of a front (its points' objectives): each objective scaled to
// [0, 1] over the front; the point farthest below the line (two objectives)
// or plane (three) through the extreme points, i.e. the ones with the lowest
// value of each objective; when no point lies below it (two points, a
// degenerate plane) the point closest to the ideal point (0, ..., 0).
// -1 for an empty front.
long long knee_index(const std::vector<std::vector<double>>& front);
// That rule in words (result.json states it).
std::string knee_rule();

}  // namespace ftclab
