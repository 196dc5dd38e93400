#include "core/montecarlo/campaign_schema.hpp"

#include "core/montecarlo/campaign_fields.hpp"
#include "core/scenario/field_schema.hpp"
#include "core/scenario/scenario_schema.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

const json& defaults() {
  static const json d = campaign_to_json(campaign_from_json(json::object()));
  return d;
}

const SchemaSource& source();

// A dispersion's parameters follow its distribution (dispersion_keys); a
// contender is a controller's name or an object whose gains follow its type.
void refine(const FieldDoc& f, json& s) {
  if (f.pointer.empty()) s["not"] = {{"required", {"scenario", "scenario_file"}}};
  if (f.pointer == "/dispersions/*/path") not_the_controller_type(s);
  if (f.pointer == "/controllers") s["items"] = {{"anyOf", {s["items"], field_schema(source(), "/controllers/*")}}};
  if (f.pointer == "/controllers/*") s["allOf"] = gains_by_type_schema(true);
  if (f.pointer == "/controllers/*/name") s["pattern"] = kContenderNamePattern;
  if (f.pointer != "/dispersions/*") return;
  json branches = json::array();
  for (Distribution d : kDistributions) {
    const std::vector<std::string> keys = dispersion_keys(d);
    json required = json::array();
    for (const std::string& k : keys)
      if (d != Distribution::normal || (k != "low" && k != "high")) required.push_back(k);
    json then = {{"required", required}, {"propertyNames", {{"enum", keys}}}};
    if (d == Distribution::uniform || d == Distribution::loguniform)
      then["properties"] = {{"low", {{"type", "number"}}}, {"high", {{"type", "number"}}}};
    if (d == Distribution::loguniform) then["properties"]["low"]["exclusiveMinimum"] = 0;
    branches.push_back({{"if", member_is("distribution", to_string(d))}, {"then", then}});
  }
  s["allOf"] = branches;
}

const SchemaSource& source() {
  static const SchemaSource s{campaign_fields(), &defaults(), scenario_type_schema, refine};
  return s;
}

}  // namespace

json campaign_schema() {
  json s = document_schema(source(), "ftclab campaign");
  with_scenario_defs(s);
  return s;
}

json campaign_block_schema(const std::vector<std::string>& without) {
  json s = field_schema(source(), "");
  for (const std::string& key : without) {
    s["properties"].erase(key);
  }
  return s;
}

}  // namespace ftclab
