// The JSON Schema (draft 2020-12) of a scenario document, built from the
// field list (scenario_fields.hpp), the defaults of the normalised default
// scenario and the controller registry (one if/then branch per controller
// type, plugins included once loaded). docs/scenario.md, "Schema".
#pragma once

#include <nlohmann/json.hpp>

#include "core/util/document_fields.hpp"

namespace ftclab {

nlohmann::json scenario_schema();

// The schemas of the types a scenario brings (field_schema.hpp's `custom`
// hook) for every document: torque limits, controller names and gains, and
// an embedded scenario ({"$ref": "#/$defs/scenario"}: the document then
// needs with_scenario_defs).
nlohmann::json scenario_type_schema(const FieldDoc& f);
// The gains object of controller `c`: each gain's range, default and
// description, no other key.
struct ControllerDescription;
nlohmann::json controller_gains_schema(const ControllerDescription& c);
// One if/then branch per registered controller on the object's "type" (the
// default controller's when "type" is absent and `type_required` is false),
// giving "gains" that type's schema.
nlohmann::json gains_by_type_schema(bool type_required);
// Adds "$defs": {"scenario": ...} to a document's schema.
void with_scenario_defs(nlohmann::json& schema);

}  // namespace ftclab
