#include "optimizer/spec_schemas.hpp"

#include <string>
#include <vector>

#include "core/controllers/registry.hpp"
#include "core/montecarlo/campaign_schema.hpp"
#include "core/scenario/field_schema.hpp"
#include "core/scenario/scenario_schema.hpp"
#include "core/util/error.hpp"
#include "optimizer/compare_spec.hpp"
#include "optimizer/falsify_spec.hpp"
#include "optimizer/spec_fields.hpp"
#include "optimizer/tune_spec.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// A dispersion that gives the robust block's default box something to span.
const json kDispersion = {{"path", "/plant/base_mass_scale"}, {"distribution", "uniform"}, {"low", 0.9}, {"high", 1.1}};

// The normalised tune spec with every default: the default controller's first
// gain that tunes around its default value, and a robust block.
const json& tune_defaults() {
  static const json d = [] {
    const ControllerDescription& c = default_controller();
    for (const GainDescription& g : c.gains) {
      const json doc = {{"campaign", {{"dispersions", {kDispersion}}}},
                        {"parameters", {{{"name", g.name}, {"low", g.default_value / 2}, {"high", g.default_value}}}},
                        {"objective", {{"metric", "max_error_after_settle"}}},
                        {"robust", json::object()}};
      try {
        return tune_to_json(tune_from_json(doc));
      } catch (const SpecError&) {
        // that gain cannot be tuned so: the next
      }
    }
    return json::object();
  }();
  return d;
}

const json& falsify_defaults() {
  static const json d = falsify_to_json(falsify_from_json(
      {{"box", {{{"path", "/plant/base_mass_scale"}, {"low", 0.9}, {"high", 1.1}}}}}));
  return d;
}

json custom(const FieldDoc& f) {
  if (f.type == FieldType::campaign) return {{"$ref", "#/$defs/campaign"}, {"description", described(f)}};
  return scenario_type_schema(f);
}

void add_rule(json& s, json rule) { s["allOf"].push_back(std::move(rule)); }

json parameters_of(const ControllerDescription& c) {
  json names = json::array();
  for (const GainDescription& g : c.gains) names.push_back(g.name);
  return {{"properties", {{"parameters", {{"items", {{"properties", {{"name", {{"enum", names}}}}}}}}}}}};
}

// The condition that the member at `keys` (nested objects, each present) meets `leaf`.
json nested(const std::vector<std::string>& keys, json leaf) {
  for (auto k = keys.rbegin(); k != keys.rend(); ++k)
    leaf = {{"type", "object"}, {"properties", {{*k, leaf}}}, {"required", {*k}}};
  return leaf;
}

// A parameter's name is a gain of the tuned controller: `controller` beside
// `parameters`; in a tune spec without one, the campaign scenario's, else the default.
void gain_names_by_controller(json& s, bool may_default) {
  const std::vector<std::string> scenario_controller = {"campaign", "scenario", "controller"};
  json defaulted = json::array();
  for (const ControllerDescription* c : registered_controllers()) {
    add_rule(s, {{"if", member_is("controller", c->name)}, {"then", parameters_of(*c)}});
    defaulted.push_back(
        {{"if", nested(scenario_controller, member_is("type", c->name))}, {"then", parameters_of(*c)}});
  }
  if (!may_default) return;
  const json no_type = {{"not", nested(scenario_controller, {{"required", {"type"}}})}};
  defaulted.push_back({{"if", no_type}, {"then", parameters_of(default_controller())}});
  // A campaign that names a scenario file: its controller is not in the document.
  const json no_file = {{"not", nested({"campaign"}, {{"required", {"scenario_file"}}})}};
  add_rule(s, {{"if", {{"allOf", {{{"not", {{"required", {"controller"}}}}}, no_file}}}}, {"then", {{"allOf", defaulted}}}});
}

void refine(const FieldDoc& f, json& s) {
  const std::string& p = f.pointer;
  if ((p.empty() || p == "/contenders/*") && s["properties"].contains("parameters")) gain_names_by_controller(s, p.empty());
  if (p == "/objective" || p == "/constraints/*") {  // alpha for quantile and cvar only; cvar's below 1
    add_rule(s, {{"if", {{"properties", {{"aggregate", {{"enum", {"quantile", "cvar"}}}}}}, {"required", {"aggregate"}}}},
                 {"then", {{"required", {"alpha"}}, {"properties", {{"alpha", {{"type", "number"}}}}}}},
                 {"else", {{"properties", {{"alpha", {{"type", "null"}}}}}}}});
    add_rule(s, {{"if", member_is("aggregate", "cvar")}, {"then", {{"properties", {{"alpha", {{"exclusiveMaximum", 1}}}}}}}});
  }
  if (p == "/constraints/*") s["oneOf"] = {{{"required", {"max"}}}, {{"required", {"min"}}}};
  // One objective (NLopt) or several (pagmo2), never both nor neither: tune's and compare's root.
  if (p.empty() && s["properties"].contains("objectives"))
    add_rule(s, {{"oneOf", {{{"required", {"objective"}}}, {{"required", {"objectives"}}}}}});
  if (p.empty() && s["properties"].contains("scenario_file")) s["not"] = {{"required", {"scenario", "scenario_file"}}};
  const bool box = p == "/box/*" || p == "/robust/falsify/box/*";
  if (box || p == "/parameters/*" || p == "/contenders/*/parameters/*")  // a log scale needs low > 0
    add_rule(s, {{"if", member_is("scale", "log")}, {"then", {{"properties", {{"low", {{"exclusiveMinimum", 0}}}}}}}});
  if (p == "/box/*/path" || p == "/robust/falsify/box/*/path") not_the_controller_type(s);
}

json schema_of(const DocumentFields& fields, const json& defaults, const std::string& title, bool has_campaign) {
  const SchemaSource source{fields, &defaults, custom, refine};
  json s = document_schema(source, title);
  with_scenario_defs(s);
  if (has_campaign) {
    std::vector<std::string> owned;
    for (const auto& [key, why] : tune_owned_campaign_keys()) owned.push_back(key);
    s["$defs"]["campaign"] = campaign_block_schema(owned);
  }
  return s;
}

}  // namespace

json tune_schema() { return schema_of(tune_fields(), tune_defaults(), "ftclab tune spec", true); }
json falsify_schema() { return schema_of(falsify_fields(), falsify_defaults(), "ftclab falsify spec", false); }
json compare_schema() { return schema_of(compare_fields(), tune_defaults(), "ftclab compare spec", true); }

}  // namespace ftclab
