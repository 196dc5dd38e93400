// A fair comparison of controllers (`ftclab compare`, docs/optimizer.md):
// the tune spec's shared parts (campaign, objective, constraints, algorithm,
// budget, sample counts) plus `contenders`, each a controller with its own
// tuned parameters. Every contender becomes one tune spec over the same
// campaign, so all are tuned on the same training samples with the same
// budget and validated on the same validation samples. With "objectives"
// every contender is a Pareto tuning (pareto_tune.hpp) with the same pagmo2
// settings, and the fronts are compared (compare_pareto.hpp).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimizer/tune_spec.hpp"

namespace ftclab {

struct CompareSpec {
  std::vector<TuneSpec> contenders;  // at least two, distinct controllers, in the document's order
  // The campaign scenario's "controller" block as given (null when absent):
  // each contender reads the gains of its own type from it, so the
  // normalised document keeps it as it was instead of one contender's.
  nlohmann::json scenario_controller;
  // "objectives": every contender's tuning is multi-objective (they share the key).
  bool multi_objective() const { return !contenders.empty() && contenders.front().multi_objective(); }
};

// Parses and validates a compare document with the tune spec's rules. An
// error in a contender's controller or parameters names its place under
// /contenders/i; an error in a shared field names that field.
CompareSpec compare_from_json(const nlohmann::json& doc);

// The normalised document: the shared fields as tune_to_json writes them,
// and contenders [{controller, parameters}]; compare_from_json of it gives the same spec.
nlohmann::json compare_to_json(const CompareSpec& spec);

// Reads a compare spec file; "scenario_file" inside "campaign" is resolved
// relative to it (as for tune specs).
nlohmann::json load_compare_document(const std::string& file);

}  // namespace ftclab
