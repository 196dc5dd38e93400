// A document's fields, described once: JSON Pointer pattern, type, unit,
// meaning, valid range. A parser takes each object's keys and each plain
// number's range from its document's list; `ftclab schema KIND` builds the
// JSON Schema from the same list (core/util/field_schema.hpp). Rules between
// fields stay in the parsers; docs/scenario.md, "Schema", lists them.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/util/value_range.hpp"

namespace ftclab {

enum class FieldType {
  object,      // keys: the fields below it
  objects,     // an array of objects: the fields below "<pointer>/*"
  number,      // finite
  integer,
  boolean,
  seed,        // an integer in [0, 2^64)
  string,      // one of `values` when given
  strings,     // an array of strings, each one of `values` when given
  scalars,     // an array of numbers, strings or booleans
  scalar,      // a number, string or boolean
  per_joint,   // an array of n numbers (n = the number of links)
  // The rest are described by the document's own schema (field_schema.hpp's hook):
  torque_limit,      // null, a number or per-joint
  joint_positions,   // an object: a URDF joint's name -> a number
  controller_gains,  // the active controller type's gains (the registry)
  controller,        // a registered controller's name
  controllers,       // an array of distinct registered controller names
  scenario,          // an embedded scenario document
  campaign,          // an embedded campaign document (without the keys its host owns)
};

// What a document's own code does with a value of the field: a scenario's
// fields carry the setter a Monte-Carlo draw goes through
// (core/scenario/scenario_setters.hpp). Each document defines its kind.
struct FieldTarget {
  virtual ~FieldTarget() = default;
};

struct FieldDoc {
  std::string pointer;  // "/robot/links/*/mass": "*" stands for an array index
  FieldType type = FieldType::number;
  std::string unit;     // "" for a pure number
  std::string description;
  ValueRange range;     // numbers, integers and each per-joint entry
  std::vector<std::string> values;  // strings: the allowed values (empty: any)
  std::string default_text;         // where the default needs words ("length / 2"); else the normalised default
  int min_items = 0, max_items = 0;  // arrays: 0 = no bound
  bool required = false;
  bool nullable = false;  // null is a value with a meaning (docs say which)
  bool cli_only = false;  // a key only the CLI takes (a file name); the service refuses it
  std::shared_ptr<const FieldTarget> target;  // null: no value can be set here but by the document's parser
};

class DocumentFields {
 public:
  // Objects before their members, in document order.
  explicit DocumentFields(std::vector<FieldDoc> fields);

  const std::vector<FieldDoc>& all() const { return fields_; }
  // The field at `pattern` ("/robot/links/*/mass"); std::logic_error when none.
  const FieldDoc& field(std::string_view pattern) const;
  // The field at `pattern`, or null.
  const FieldDoc* find(std::string_view pattern) const;
  // The keys of the object at `pattern` ("" for the document), in order.
  const std::vector<std::string>& keys(std::string_view pattern) const;
  // The field at a document path ("/robot/links/1/mass"): field(field_pattern(path)).
  const FieldDoc& at(std::string_view path) const;

  // read_number / read_integer (below) of the field at `path`.
  double number(const nlohmann::json& v, const std::string& path) const;
  long long integer(const nlohmann::json& v, const std::string& path) const;

 private:
  std::vector<FieldDoc> fields_;
  // Indexed once: a document's every object and number is looked up here
  // (a scenario of 1,000 faults, validated once per dispersion's support point).
  std::map<std::string, std::size_t, std::less<>> index_;
  std::map<std::string, std::vector<std::string>, std::less<>> keys_;
};

// A field's description; the flags by the two below.
FieldDoc field(std::string pointer, FieldType type, std::string unit, std::string description, ValueRange range = {},
               std::vector<std::string> values = {}, std::string default_text = "", int min_items = 0, int max_items = 0);
inline FieldDoc required(FieldDoc f) {
  f.required = true;
  return f;
}
inline FieldDoc nullable(FieldDoc f) {
  f.nullable = true;
  return f;
}
inline FieldDoc targeting(FieldDoc f, std::shared_ptr<const FieldTarget> target) {
  f.target = std::move(target);
  return f;
}

// The fields several documents have: "/$schema", and a CLI-only
// "/scenario_file" instead of "/scenario".
FieldDoc schema_key_field();
FieldDoc scenario_file_field();

// Typed reads of `v` at document path `path` within field f's range
// (SpecError at the path otherwise).
double read_number(const FieldDoc& f, const nlohmann::json& v, const std::string& path);
long long read_integer(const FieldDoc& f, const nlohmann::json& v, const std::string& path);

// `path` ("/robot/links/1/mass") with every array index replaced by "*".
std::string field_pattern(std::string_view path);
// The fields of `list` with `prefix` before each pointer: a block that several
// documents share (the search settings, a metric aggregate).
std::vector<FieldDoc> prefixed(std::vector<FieldDoc> list, const std::string& prefix);

}  // namespace ftclab
