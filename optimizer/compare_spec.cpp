#include "optimizer/compare_spec.hpp"

#include <set>

#include "core/controllers/registry.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"
#include "core/util/json_reader.hpp"
#include "optimizer/spec_fields.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// The keys of a contender; everything else of a tune spec is shared.
std::vector<std::string> contender_keys() { return compare_fields().keys("/contenders/*"); }

bool is_contender_path(const std::string& path) {
  for (const std::string& key : contender_keys()) {
    const std::string k = "/" + key;
    if (path == k || path.rfind(k + "/", 0) == 0) return true;
  }
  return false;
}

}  // namespace

CompareSpec compare_from_json(const json& doc) {
  if (!doc.is_object()) throw SpecError("", std::string("expected an object, got ") + doc.type_name(), true);
  for (const std::string& key : contender_keys())
    if (doc.contains(key))
      throw SpecError("/" + key, "a compare spec gives \"controller\" and \"parameters\" per contender, in \"contenders\"");
  const auto it = doc.find("contenders");
  if (it == doc.end()) throw SpecError("/contenders", "required: the controllers to compare, [{\"controller\", \"parameters\"}, ...]");
  if (!it->is_array()) throw SpecError("/contenders", std::string("expected an array, got ") + it->type_name());
  if (it->size() < 2) throw SpecError("/contenders", "expected at least two contenders, got " + std::to_string(it->size()));

  json shared = doc;
  shared.erase("contenders");
  CompareSpec spec;
  const json::json_pointer controller_at("/campaign/scenario/controller");
  if (doc.contains(controller_at)) spec.scenario_controller = doc[controller_at];
  std::set<std::string> seen;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const std::string at = spec::join("/contenders", i);
    const json& c = (*it)[i];
    const spec::Object o(c, at, contender_keys());
    o.required("controller");
    o.required("parameters");
    json tune_doc = shared;
    tune_doc["controller"] = c["controller"];
    tune_doc["parameters"] = c["parameters"];
    // The scenario's controller block (gains) belongs to the contender of its
    // type; the others start from their registry defaults.
    if (spec.scenario_controller.is_object() && c["controller"].is_string()) {
      const json& type = spec.scenario_controller.contains("type") ? spec.scenario_controller["type"]
                                                                   : json(default_controller().name);
      if (type != c["controller"]) tune_doc[controller_at].erase("gains");
    }
    try {
      spec.contenders.push_back(tune_from_json(tune_doc));
    } catch (const SpecError& e) {
      if (!is_contender_path(e.path())) throw;
      throw e.under(at);
    }
    if (!seen.insert(spec.contenders.back().controller).second)
      throw SpecError(at + "/controller", "\"" + spec.contenders.back().controller + "\" is already a contender");
  }
  return spec;
}

json compare_to_json(const CompareSpec& spec) {
  json out = tune_to_json(spec.contenders.at(0));
  for (const std::string& key : contender_keys()) out.erase(key);
  json& scenario = out["campaign"]["scenario"];
  if (spec.scenario_controller.is_null()) scenario.erase("controller");
  else scenario["controller"] = spec.scenario_controller;
  json contenders = json::array();
  for (const TuneSpec& t : spec.contenders) {
    const json j = tune_to_json(t);
    contenders.push_back({{"controller", j["controller"]}, {"parameters", j["parameters"]}});
  }
  out["contenders"] = std::move(contenders);
  return out;
}

json load_compare_document(const std::string& file) { return read_spec_file(file, "spec file", "/campaign"); }

}  // namespace ftclab
