#include "core/scenario/scenario_schema.hpp"

#include <stdexcept>

#include "core/controllers/registry.hpp"
#include "core/scenario/field_schema.hpp"
#include "core/scenario/scenario.hpp"
#include "core/scenario/scenario_fields.hpp"
#include "core/scenario/scenario_json.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// The normalised default scenario: every default comes from the parser itself.
const json& defaults() {
  static const json d = scenario_to_json(scenario_from_json({{"faults", {json::object()}}}));  // a fault for its defaults
  return d;
}

// Rules between fields that a schema can say.
void refine(const FieldDoc& f, json& s) {
  if (f.pointer == "/controller") {  // the gains of the named type (the default type when absent)
    s["allOf"] = gains_by_type_schema(false);
  } else if (f.pointer == "/robot") {  // planar or spatial, and a URDF given once
    json nots = json::array();
    for (const char* a : {"urdf", "urdf_file", "actuated_joints", "locked_positions"})
      for (const char* b : {"base", "links"}) nots.push_back({{"not", {{"required", {a, b}}}}});
    nots.push_back({{"not", {{"required", {"urdf", "urdf_file"}}}}});
    s["allOf"] = nots;
  } else if (f.pointer == "/faults/*") {  // a ramp takes time
    s["if"] = member_is("kind", to_string(FaultKind::ramp));
    s["then"] = {{"required", {"duration"}}, {"properties", {{"duration", {{"exclusiveMinimum", 0}}}}}};
  }
}

const SchemaSource& source() {
  static const SchemaSource s{scenario_fields(), &defaults(), scenario_type_schema, refine, true};
  return s;
}

}  // namespace

json controller_gains_schema(const ControllerDescription& c) {
  json props = json::object();
  for (const GainDescription& g : c.gains) {
    json s = g.kind == GainKind::scalar ? number_schema("number", g.range) : per_joint_schema(g.range);
    s["description"] = g.description + (g.kind == GainKind::per_joint ? " One value per joint." : "");
    if (g.unit) s[kUnitKeyword] = *g.unit;
    if (g.kind == GainKind::scalar) s["default"] = g.default_value;
    else s["items"]["default"] = g.default_value;  // every joint's
    props[g.name] = std::move(s);
  }
  return {{"type", "object"}, {"properties", props}, {"additionalProperties", false},
          {"description", "The gains of " + c.name + ": " + c.description}};
}

json gains_by_type_schema(bool type_required) {
  json branches = json::array();
  for (const ControllerDescription* c : registered_controllers())
    branches.push_back({{"if", member_is("type", c->name)}, {"then", {{"properties", {{"gains", controller_gains_schema(*c)}}}}}});
  if (!type_required)
    branches.push_back({{"if", {{"not", {{"required", {"type"}}}}}},
                        {"then", {{"properties", {{"gains", controller_gains_schema(default_controller())}}}}}});
  return branches;
}

json scenario_type_schema(const FieldDoc& f) {
  switch (f.type) {
    case FieldType::torque_limit:
      return {{"anyOf", {{{"type", "null"}}, number_schema("number", f.range), per_joint_schema(f.range), {{"const", "urdf"}}}}};
    case FieldType::controller_gains: return {{"type", "object"}};
    case FieldType::joint_positions:
      return {{"type", "object"}, {"additionalProperties", number_schema("number", f.range)}, {"maxProperties", f.max_items}};
    case FieldType::controller:
    case FieldType::controllers: {
      json names = json::array();
      for (const ControllerDescription* c : registered_controllers()) names.push_back(c->name);
      const json name = {{"type", "string"}, {"enum", names}};
      if (f.type == FieldType::controller) return name;
      json s = {{"type", "array"}, {"items", name}, {"uniqueItems", true}};
      if (f.min_items > 0) s["minItems"] = f.min_items;
      return s;
    }
    case FieldType::scenario: return {{"$ref", "#/$defs/scenario"}, {"description", described(f)}};
    default: throw std::logic_error("scenario_type_schema: no schema for the type of " + f.pointer);
  }
}

void with_scenario_defs(json& schema) {
  json s = field_schema(source(), "");
  s["title"] = "ftclab scenario";
  schema["$defs"]["scenario"] = std::move(s);
}

json scenario_schema() { return document_schema(source(), "ftclab scenario"); }

}  // namespace ftclab
