// The valid values of a number field: finite, within [low, high] where either
// end may be open or infinite. Gains (the controller registry) and scenario
// fields (core/scenario/scenario_fields.hpp) describe their ranges with it;
// validators, docs and JSON Schemas take their wording from it.
#pragma once

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

namespace ftclab {

struct ValueRange {
  double low = -INFINITY, high = INFINITY;
  bool low_open = false, high_open = false;

  bool contains(double v) const;
  // The validator's wording: "must be > 0", "must be >= 0", "must be in (1, 2)";
  // "" when every finite value is valid.
  std::string requirement() const;
  // The docs' wording: "> 0", "in (0, 1]", "finite".
  std::string text() const;
  // Adds "minimum"/"exclusiveMinimum"/"maximum"/"exclusiveMaximum" to a JSON Schema.
  void add_to_schema(nlohmann::json& schema) const;

  static ValueRange above(double low) { return {low, INFINITY, true, false}; }
  static ValueRange at_least(double low) { return {low, INFINITY, false, false}; }
  static ValueRange closed(double low, double high) { return {low, high, false, false}; }
};

}  // namespace ftclab
