// JSON Schema (draft 2020-12) from a document's field list
// (core/util/document_fields.hpp): types, ranges, enums, required keys,
// descriptions with units, and defaults from the document's normalised
// default. The types only a document knows (a controller's gains, an
// embedded scenario) come from its `custom` hook; `refine` adds the rules
// between fields that a schema can say (if/then).
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/util/document_fields.hpp"

namespace ftclab {

// The keyword of a numeric field's unit in its schema ("rad", "N m"; "" for a
// pure number): every number, integer, seed and per-joint field of a document
// whose source says `units` has it (the scenario's), and a controller gain
// where the law fixes a unit. The page labels tables, axes and hovers from
// it. Other documents' numbers take the unit of what they name (a
// dispersion's path, an aggregate's metric), so their schemas carry none.
inline constexpr const char* kUnitKeyword = "x-unit";

struct SchemaSource {
  const DocumentFields& fields;
  const nlohmann::json* defaults = nullptr;  // the normalised default document, if any
  std::function<nlohmann::json(const FieldDoc&)> custom;  // the schema of a document-specific type
  std::function<void(const FieldDoc&, nlohmann::json&)> refine;  // extra rules on a field's schema
  bool units = false;  // numeric fields carry kUnitKeyword
};

// The schema of the field at `pattern`, with its members.
nlohmann::json field_schema(const SchemaSource& source, const std::string& pattern);
// The whole document's schema: field_schema("") with "$schema" and "title".
nlohmann::json document_schema(const SchemaSource& source, const std::string& title);

// The description with the unit and the worded default.
std::string described(const FieldDoc& f);
// A number or an integer within `range`.
nlohmann::json number_schema(const char* type, const ValueRange& range);
// An array of one number per joint, each within `range`.
nlohmann::json per_joint_schema(const ValueRange& range);
// An object schema's "if" on a member: {"properties": {key: {"const": value}}, "required": [key]}.
nlohmann::json member_is(const std::string& key, const nlohmann::json& value);
// A scenario field's JSON Pointer (a dispersion's, a box's path): not "" and
// not the controller type, which no draw may change.
void not_the_controller_type(nlohmann::json& path_schema);

}  // namespace ftclab
