// The controllers' gains by name, as the tune spec names them: the keys of
// /controller/gains in the scenario schema (docs/scenario.md), with AFTC's
// per-joint chi0 as one scalar applied to every joint.
#pragma once

#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"

namespace ftclab {

// The tunable gain names of a controller type, in the schema's order.
const std::vector<std::string>& gain_names(ControllerType type);

bool is_gain(ControllerType type, const std::string& name);

// The gain's value in `c` (of type `type`). chi0: the common value of every
// joint; returns NaN when the joints differ. Throws std::invalid_argument for
// an unknown name.
double gain_value(const ControllerParams& c, ControllerType type, const std::string& name);

// Sets the gain (chi0: every joint). Throws std::invalid_argument for an
// unknown name. Does not validate: scenario validate() does.
void set_gain(ControllerParams& c, ControllerType type, const std::string& name, double value);

}  // namespace ftclab
