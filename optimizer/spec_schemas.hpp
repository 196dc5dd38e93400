// The JSON Schemas (draft 2020-12) of the tune, falsify and compare
// documents, from their field lists (spec_fields.hpp), their normalised
// defaults and the controller registry; the scenario and the campaign block
// are embedded under "$defs". `ftclab schema tune|falsify|compare`.
#pragma once

#include <nlohmann/json.hpp>

namespace ftclab {

nlohmann::json tune_schema();
nlohmann::json falsify_schema();
nlohmann::json compare_schema();

}  // namespace ftclab
