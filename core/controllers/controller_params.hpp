// A scenario's controller (core/scenario/scenario.hpp holds one): its type and
// gains, defined here so that the laws read their gains without the scenario.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ftclab {

// The controller: a type registered in core/controllers/registry.hpp and its
// gains in the order of that type's description, one value for a scalar gain
// and n for a per-joint gain. The default is the registry's default controller
// (the paper's AFTC) with its default gains for 2 links.
struct ControllerParams {
  ControllerParams();
  std::string type;
  std::vector<std::vector<double>> gains;

  // The values of gain `name` of this type; throws std::invalid_argument when
  // the type has no such gain.
  const std::vector<double>& gain(std::string_view name) const;
  std::vector<double>& gain(std::string_view name);
  // Sets every value of gain `name` (each joint of a per-joint gain).
  void set_gain(std::string_view name, double value);
};

}  // namespace ftclab
