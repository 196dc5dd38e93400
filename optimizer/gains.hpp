// The controllers' gains by name, as the tune spec names them: the keys of
// /controller/gains of the type's registry description (docs/controllers.md),
// with a per-joint gain as one scalar applied to every joint.
#pragma once

#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"

namespace ftclab {

// The tunable gain names of a controller type, in its description's order.
// Throws std::invalid_argument for an unregistered type.
std::vector<std::string> gain_names(const std::string& type);

bool is_gain(const std::string& type, const std::string& name);

// The gain's value in `c`. A per-joint gain: the common value of every joint;
// NaN when the joints differ. Throws std::invalid_argument for an unknown name.
double gain_value(const ControllerParams& c, const std::string& name);

// Sets the gain (a per-joint gain: every joint). Throws std::invalid_argument
// for an unknown name. Does not validate: scenario validate() does.
void set_gain(ControllerParams& c, const std::string& name, double value);

}  // namespace ftclab
