// The JSON Schema of a campaign document, from its field list
// (campaign_fields.hpp), the normalised default campaign and the scenario's
// schema (embedded under "$defs"). `ftclab schema campaign`.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ftclab {

nlohmann::json campaign_schema();

// The campaign object without the keys a host document owns (a tune spec's
// samples, controllers, ...), for that host's "$defs"; it refers to
// "#/$defs/scenario" (with_scenario_defs).
nlohmann::json campaign_block_schema(const std::vector<std::string>& without);

}  // namespace ftclab
