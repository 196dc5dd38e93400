// The JSON Schema (draft 2020-12) of a scenario document, built from the
// field list (scenario_fields.hpp), the defaults of the normalised default
// scenario and the controller registry (one if/then branch per controller
// type, plugins included once loaded). docs/scenario.md, "Schema".
#pragma once

#include <nlohmann/json.hpp>

namespace ftclab {

nlohmann::json scenario_schema();

// The schema of one field (scenario_fields.hpp) with its description, unit
// and default, for the documents that embed a scenario.
nlohmann::json scenario_field_schema(const std::string& pattern);

}  // namespace ftclab
