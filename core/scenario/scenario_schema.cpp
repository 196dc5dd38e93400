#include "core/scenario/scenario_schema.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

#include "core/controllers/registry.hpp"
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

// The default at a field pattern ("*" read as the first element), if any.
const json* default_at(const std::string& pattern) {
  std::string pointer;
  for (std::size_t i = 0; i < pattern.size();) {
    const std::size_t next = pattern.find('/', i + 1);
    std::string token = pattern.substr(i + 1, (next == std::string::npos ? pattern.size() : next) - i - 1);
    pointer += '/';
    pointer += token == "*" ? std::string("0") : token;
    i = next == std::string::npos ? pattern.size() : next;
  }
  const json::json_pointer p(pointer);
  return defaults().contains(p) ? &defaults()[p] : nullptr;
}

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

json gains_schema(const ControllerDescription& c) {
  json props = json::object();
  for (const GainDescription& g : c.gains) {
    json s = g.kind == GainKind::scalar ? number_schema("number", g.range) : per_joint_schema(g.range);
    s["description"] = g.description + (g.kind == GainKind::per_joint ? " One value per joint." : "");
    if (g.kind == GainKind::scalar) s["default"] = g.default_value;
    else s["items"]["default"] = g.default_value;  // every joint's
    props[g.name] = std::move(s);
  }
  return {{"type", "object"}, {"properties", props}, {"additionalProperties", false},
          {"description", "The gains of " + c.name + ": " + c.description}};
}

// /controller: the type, and the gains of that type (the default type when absent).
json controller_schema(const FieldDoc& f) {
  json names = json::array();
  for (const ControllerDescription* c : registered_controllers()) names.push_back(c->name);
  json type = {{"type", "string"}, {"enum", names}, {"default", default_controller().name},
               {"description", described(scenario_field("/controller/type"))}};
  json branches = json::array();
  for (const ControllerDescription* c : registered_controllers())
    branches.push_back({{"if", {{"properties", {{"type", {{"const", c->name}}}}}, {"required", {"type"}}}},
                        {"then", {{"properties", {{"gains", gains_schema(*c)}}}}}});
  branches.push_back({{"if", {{"not", {{"required", {"type"}}}}}},
                      {"then", {{"properties", {{"gains", gains_schema(default_controller())}}}}}});
  return {{"type", "object"},
          {"description", described(f)},
          {"properties", {{"type", type}, {"gains", {{"type", "object"}, {"description", described(scenario_field("/controller/gains"))}}}}},
          {"additionalProperties", false},
          {"allOf", branches}};
}

json field_schema(const FieldDoc& f) {
  json s;
  switch (f.type) {
    case FieldType::object: {
      if (f.pointer == "/controller") return controller_schema(f);
      json props = json::object();
      const std::string base = f.pointer;
      for (const std::string& key : scenario_keys(base)) props[key] = field_schema(scenario_field(base + "/" + key));
      s = {{"type", "object"}, {"properties", props}, {"additionalProperties", false}};
      if (base == "/faults/*") {  // the one rule between fields a schema can say: a ramp takes time
        s["if"] = {{"properties", {{"kind", {{"const", to_string(FaultKind::ramp)}}}}}, {"required", {"kind"}}};
        s["then"] = {{"required", {"duration"}}, {"properties", {{"duration", {{"exclusiveMinimum", 0}}}}}};
      }
      break;
    }
    case FieldType::objects:
      s = {{"type", "array"}, {"items", field_schema(scenario_field(f.pointer + "/*"))}};
      if (f.min_items > 0) s["minItems"] = f.min_items;
      if (f.max_items > 0) s["maxItems"] = f.max_items;
      break;
    case FieldType::number: s = number_schema("number", f.range); break;
    case FieldType::integer: s = number_schema("integer", f.range); break;
    case FieldType::seed:
      s = {{"type", "integer"}, {"minimum", 0}, {"maximum", std::numeric_limits<std::uint64_t>::max()}};
      break;
    case FieldType::string:
      s = {{"type", "string"}};
      if (!f.values.empty()) s["enum"] = f.values;
      break;
    case FieldType::per_joint: s = per_joint_schema(f.range); break;
    case FieldType::torque_limit:
      s = {{"anyOf", {{{"type", "null"}}, number_schema("number", f.range), per_joint_schema(f.range)}}};
      break;
    case FieldType::controller_gains: s = {{"type", "object"}}; break;
  }
  s["description"] = described(f);
  const json* d = default_at(f.pointer);
  if (!d || f.type == FieldType::object || f.type == FieldType::objects || !f.default_text.empty()) return s;
  if (f.type != FieldType::per_joint) {
    s["default"] = *d;
  } else if (std::all_of(d->begin(), d->end(), [&](const json& v) { return v == d->front(); })) {
    s["items"]["default"] = d->front();  // every joint's
  } else {
    s["description"] = s["description"].get<std::string>() + " Default for 2 links: " + d->dump() + ".";
  }
  return s;
}

}  // namespace

json scenario_field_schema(const std::string& pattern) { return field_schema(scenario_field(pattern)); }

json scenario_schema() {
  json s = field_schema(scenario_field(""));
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  s["title"] = "ftclab scenario";
  return s;
}

}  // namespace ftclab
