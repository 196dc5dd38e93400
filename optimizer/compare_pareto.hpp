// `ftclab compare` with "objectives" (docs/optimizer.md, "Comparing
// fronts"): every contender's Pareto tuning (pareto_tune.hpp) ran on the
// same training samples with the same pagmo2 settings and was validated on
// the same validation samples; here their fronts are put together: the
// combined non-dominated set, which contender each of its points belongs to,
// and every front's hypervolume w.r.t. one reference point.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimizer/pareto_tune.hpp"

namespace ftclab {

struct CombinedPoint {
  std::size_t contender = 0;  // index into the fronts
  std::size_t point = 0;      // index into that contender's front
};

struct CombinedFront {
  // The non-dominated set of the union of every contender's front under
  // constrained dominance (pareto.hpp) on the training objectives (the same
  // training samples for all), one per distinct point, in contender order,
  // then front order.
  std::vector<CombinedPoint> points;
  // The spec's reference_point, else derived_reference_point() of the
  // union's feasible training objectives (one for every contender).
  std::vector<double> reference_point;
  bool reference_given = false;
  std::vector<double> hypervolume;  // per contender: its front's feasible training points
  double combined_hypervolume = 0.0;  // the combined set's feasible points
  // Every front validated: per front point, whether no point of the union
  // dominates it on the validation objectives (the same validation samples for all).
  bool validated = false;
  std::vector<std::vector<bool>> non_dominated_on_validation;  // [contender][point]
};

// Puts the fronts of the contenders that ran together.
CombinedFront combine_fronts(const std::vector<ParetoTuneResult>& fronts);

// result.json's "combined": {on, rule, reference_point, reference,
// reference_rule, hypervolume, validated, points: [{contender, contender_index,
// point, evaluation, gains, objectives, validation, feasible,
// non_dominated_on_validation}], per_contender: [{controller, front_points,
// combined_points, hypervolume, non_dominated_on_validation}]}.
nlohmann::json combined_front_json(const std::vector<ParetoTuneResult>& fronts, const CombinedFront& combined);

// One contender of result.json's "contenders": {controller, algorithm,
// evaluations, generations, simulations, termination, pareto (the per-point
// keys of a tune's), knee, hypervolume, validation, wall_s}.
nlohmann::json pareto_contender_json(const ParetoTuneResult& front);

// One sentence per contender: its share of the combined set, its
// hypervolume against the others', what is left of it on validation.
std::vector<std::string> combined_front_verdicts(const std::vector<ParetoTuneResult>& fronts,
                                                 const CombinedFront& combined);

}  // namespace ftclab
