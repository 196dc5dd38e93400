// The scenario's fields, described once. The reader takes every object's keys
// from this list and validate() every field's own range; `ftclab schema
// scenario` builds the JSON Schema from it (with the defaults of the
// normalised default scenario and the controller registry's gains). Rules
// between fields (com <= length, duration a multiple of dt, ...) stay in
// validate(); docs/scenario.md, "Schema", lists them and
// tests/cli/schema_check.py checks that list. (The key tables of
// docs/scenario.md are still written by hand.)
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/util/value_range.hpp"

namespace ftclab {

enum class FieldType {
  object,      // keys: the fields below it
  objects,     // an array of objects: the fields below "<pointer>/*"
  number,      // finite
  integer,
  seed,        // an integer in [0, 2^64)
  string,      // one of `values` when given
  per_joint,   // an array of n numbers (n = the number of links)
  torque_limit,  // null, a number or per-joint
  controller_gains,  // the active controller type's gains (the registry)
};

struct FieldDoc {
  std::string pointer;  // "/robot/links/*/mass": "*" stands for an array index
  FieldType type = FieldType::number;
  std::string unit;     // "" for a pure number
  std::string description;
  ValueRange range;     // numbers, integers and each per-joint entry
  std::vector<std::string> values;  // strings: the allowed values (empty: any)
  std::string default_text;         // where the default needs words ("length / 2"); else the normalised default
  int min_items = 0, max_items = 0;  // objects arrays: 0 = no bound
};

// Every field, objects before their members, in document order.
const std::vector<FieldDoc>& scenario_fields();
// The field at `pattern` ("/robot/links/*/mass"); std::logic_error when none.
const FieldDoc& scenario_field(std::string_view pattern);
// The keys of the object at `pattern` ("" for the document), in order.
std::vector<std::string> scenario_keys(std::string_view pattern);
// `path` ("/robot/links/1/mass") with every array index replaced by "*".
std::string field_pattern(std::string_view path);

}  // namespace ftclab
