// A double as a JSON value: JSON has no NaN or infinity, so a value that is
// undefined (NaN) or unbounded (an open interval end) is written as null.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace ftclab {

inline nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace ftclab
