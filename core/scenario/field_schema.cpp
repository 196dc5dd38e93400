#include "core/scenario/field_schema.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "core/scenario/scenario.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// The default at a field pattern ("*" read as the first element), if any.
const json* default_at(const json* defaults, const std::string& pattern) {
  if (!defaults) return nullptr;
  std::string pointer;
  for (std::size_t i = 0; i < pattern.size();) {
    const std::size_t next = pattern.find('/', i + 1);
    const std::string token = pattern.substr(i + 1, (next == std::string::npos ? pattern.size() : next) - i - 1);
    pointer += '/';
    pointer += token == "*" ? std::string("0") : token;
    i = next == std::string::npos ? pattern.size() : next;
  }
  const json::json_pointer p(pointer);
  return defaults->contains(p) ? &(*defaults)[p] : nullptr;
}

json items_bounded(json s, const FieldDoc& f) {
  if (f.min_items > 0) s["minItems"] = f.min_items;
  if (f.max_items > 0) s["maxItems"] = f.max_items;
  return s;
}

json string_schema(const FieldDoc& f) {
  json s = {{"type", "string"}};
  if (!f.values.empty()) s["enum"] = f.values;
  return s;
}

json object_schema(const SchemaSource& source, const FieldDoc& f) {
  json props = json::object();
  json required = json::array();
  for (const std::string& key : source.fields.keys(f.pointer)) {
    const std::string member = f.pointer + "/" + key;
    props[key] = field_schema(source, member);
    if (source.fields.field(member).required) required.push_back(key);
  }
  json s = {{"type", "object"}, {"properties", props}, {"additionalProperties", false}};
  if (!required.empty()) s["required"] = required;
  return s;
}

json plain_schema(const SchemaSource& source, const FieldDoc& f) {
  switch (f.type) {
    case FieldType::object: return object_schema(source, f);
    case FieldType::objects:
      return items_bounded({{"type", "array"}, {"items", field_schema(source, f.pointer + "/*")}}, f);
    case FieldType::number: return number_schema("number", f.range);
    case FieldType::integer: return number_schema("integer", f.range);
    case FieldType::boolean: return {{"type", "boolean"}};
    case FieldType::seed:
      return {{"type", "integer"}, {"minimum", 0}, {"maximum", std::numeric_limits<std::uint64_t>::max()}};
    case FieldType::string: return string_schema(f);
    case FieldType::strings:
      return items_bounded({{"type", "array"}, {"items", string_schema(f)}, {"uniqueItems", true}}, f);
    case FieldType::scalar: return {{"type", json::array({"number", "string", "boolean"})}};
    case FieldType::scalars:
      return items_bounded({{"type", "array"}, {"items", {{"type", json::array({"number", "string", "boolean"})}}}}, f);
    case FieldType::per_joint: return per_joint_schema(f.range);
    default:
      if (!source.custom) throw std::logic_error("field_schema: no schema for the type of " + f.pointer);
      return source.custom(f);
  }
}

// Fields whose values are numbers carry their unit ("" for a pure number).
bool has_unit(FieldType t) {
  switch (t) {
    case FieldType::number:
    case FieldType::integer:
    case FieldType::seed:
    case FieldType::per_joint:
    case FieldType::torque_limit:
    case FieldType::joint_positions: return true;
    default: return false;
  }
}

void allow_null(json& s) {
  if (s.contains("type") && s["type"].is_string()) {
    s["type"] = json::array({s["type"], "null"});
    if (s.contains("enum")) s["enum"].push_back(nullptr);
  } else {
    s = {{"anyOf", json::array({s, {{"type", "null"}}})}};
  }
}

}  // namespace

std::string described(const FieldDoc& f) {
  std::string d = f.description;
  if (!f.unit.empty()) d += " Unit: " + f.unit + ".";
  if (!f.default_text.empty()) d += " Default: " + f.default_text + ".";
  return d;
}

json number_schema(const char* type, const ValueRange& range) {
  json s = {{"type", type}};
  range.add_to_schema(s);
  return s;
}

json per_joint_schema(const ValueRange& range) {
  return {{"type", "array"}, {"items", number_schema("number", range)}, {"minItems", 1}, {"maxItems", kMaxLinks}};
}

json member_is(const std::string& key, const json& value) {
  return {{"properties", {{key, {{"const", value}}}}}, {"required", {key}}};
}

void not_the_controller_type(json& s) {
  s["minLength"] = 1;
  s["not"] = {{"pattern", "^/controller/type(/|$)"}};
}

json field_schema(const SchemaSource& source, const std::string& pattern) {
  const FieldDoc& f = source.fields.field(pattern);
  json s = plain_schema(source, f);
  if (source.refine) source.refine(f, s);
  if (f.nullable) allow_null(s);
  if (!s.contains("description")) s["description"] = described(f);
  if (source.units && has_unit(f.type)) s[kUnitKeyword] = f.unit;
  if (f.cli_only) s["x-ftclab-cli-only"] = true;  // the page leaves it out
  const json* d = default_at(source.defaults, f.pointer);
  // A required field's "default" would be the placeholder the default document was made with.
  if (!d || (d->is_null() && !f.nullable) || f.required || !f.default_text.empty() || f.type == FieldType::object ||
      f.type == FieldType::objects || f.type == FieldType::scenario || f.type == FieldType::campaign ||
      f.type == FieldType::controller_gains)
    return s;
  if (f.type != FieldType::per_joint) {
    s["default"] = *d;
  } else if (std::all_of(d->begin(), d->end(), [&](const json& v) { return v == d->front(); })) {
    s["items"]["default"] = d->front();  // every joint's
  } else {
    s["description"] = s["description"].get<std::string>() + " Default for 2 links: " + d->dump() + ".";
  }
  return s;
}

json document_schema(const SchemaSource& source, const std::string& title) {
  json s = field_schema(source, "");
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  s["title"] = title;
  return s;
}

}  // namespace ftclab
