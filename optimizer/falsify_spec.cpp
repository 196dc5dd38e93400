#include "optimizer/falsify_spec.hpp"

#include <cmath>
#include <set>

#include "core/controllers/registry.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"
#include "core/util/number_text.hpp"
#include "optimizer/aggregate.hpp"
#include "optimizer/nlopt_names.hpp"
#include "optimizer/search_spec.hpp"
#include "optimizer/spec_fields.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

double middle(const BoxDimension& d) { return d.log ? std::sqrt(d.low * d.high) : 0.5 * (d.low + d.high); }

BoxDimension read_dimension(const json& j, const std::string& path, const json& scenario) {
  const spec::Object o(j, path, box_fields().keys("/*"));
  BoxDimension d;
  d.path = spec::string(o.required("path"), o.path("path"));
  if (d.path.empty()) throw SpecError(o.path("path"), "must point to a field of the scenario, got \"\"");
  if (d.path == "/controller/type" || d.path.rfind("/controller/type/", 0) == 0)
    throw SpecError(o.path("path"), "the controller is chosen by /controller, not by the box");
  {
    json probe = scenario;
    try {
      set_by_pointer(probe, d.path, nullptr);  // existence only
    } catch (const SpecError& e) {
      throw SpecError(o.path("path"), e.message() + " (" + d.path + "; the scenario's fields are listed in docs/scenario.md)");
    }
    const json& current = scenario.at(json::json_pointer(d.path));
    if (!current.is_number())
      throw SpecError(o.path("path"), d.path + " holds " + current.type_name() + ", not a number; the box spans numbers only");
  }
  d.low = spec::number(o.required("low"), o.path("low"));
  d.high = spec::number(o.required("high"), o.path("high"));
  if (!(d.high >= d.low))
    throw SpecError::out_of_range(o.path("high"), "must be >= low = " + number_text(d.low), number_text(d.high));
  if (const json* s = o.find("scale")) d.log = read_log_scale(*s, o.path("scale"));
  if (d.log && !(d.low > 0))
    throw SpecError::out_of_range(o.path("low"), "must be > 0 for scale \"log\"", number_text(d.low));
  // Low, high and the middle must each give a valid scenario (other fields nominal).
  for (const auto& [where, value] : {std::pair<const char*, double>{"low", d.low}, {"high", d.high}, {"", middle(d)}}) {
    json probe = scenario;
    set_by_pointer(probe, d.path, value);
    try {
      scenario_from_json(probe);
    } catch (const SpecError& e) {
      const std::string field = e.path().empty() ? std::string("/") : e.path();
      if (*where == '\0')
        throw SpecError(path, "the middle of the box, " + number_text(value) + ", would make " + field + ": " + e.message());
      throw SpecError(o.path(where), "the box reaches " + number_text(value) + ", where " + field + ": " + e.message());
    }
  }
  return d;
}

}  // namespace

std::vector<BoxDimension> box_from_json(const json& doc, const std::string& path, const json& scenario) {
  const json& box = spec::array(doc, path);
  if (box.empty()) throw SpecError(path, "expected at least one dimension");
  if (box.size() > static_cast<std::size_t>(kMaxBoxDimensions))
    throw SpecError(path, "expected at most " + std::to_string(kMaxBoxDimensions) + " dimensions, got " +
                              std::to_string(box.size()));
  std::vector<BoxDimension> out;
  std::set<std::string> seen;
  for (std::size_t k = 0; k < box.size(); ++k) {
    const std::string at = spec::join(path, k);
    BoxDimension d = read_dimension(box[k], at, scenario);
    if (!seen.insert(d.path).second) throw SpecError(at + "/path", "\"" + d.path + "\" is in the box twice");
    out.push_back(std::move(d));
  }
  return out;
}

json box_to_json(const std::vector<BoxDimension>& box) {
  json out = json::array();
  for (const BoxDimension& d : box)
    out.push_back({{"path", d.path}, {"low", d.low}, {"high", d.high}, {"scale", d.log ? "log" : "linear"}});
  return out;
}

SearchSettings read_worst_case_search(const spec::Object& o, const std::vector<BoxDimension>& box) {
  SearchSettings defaults;
  defaults.algorithm = NLOPT_GN_DIRECT_L;
  defaults.max_evaluations = 200;
  defaults.xtol_abs = 1e-6;
  defaults.ftol_rel = 0.0;
  const SearchSettings s = read_search_settings(o, defaults);
  if (!nlopt_is_global(s.algorithm))
    throw SpecError(o.path("algorithm"), nlopt_name(s.algorithm) +
                                             " is a local algorithm; a worst-case search needs a global one (GN_DIRECT_L, "
                                             "GN_CRS2_LM, GN_ISRES, or G_MLSL_LDS with a local_algorithm)");
  int free = 0;
  for (const BoxDimension& d : box) free += d.low == d.high ? 0 : 1;
  try {
    check_search_setup(s, free);
  } catch (const SpecError& e) {
    throw e.under(o.path());  // its paths are the search keys'
  }
  return s;
}

FalsifySpec falsify_from_json(const json& doc) {
  const spec::Object o(doc, "", falsify_fields().keys(""));
  o.check_schema_key();
  if (o.find("scenario_file"))
    throw SpecError("/scenario_file", "only a falsify file read by the CLI may name a scenario file; give the \"scenario\" itself");
  FalsifySpec spec;
  const json& raw = o.object_or_empty("scenario");
  Scenario scenario;
  try {
    scenario = scenario_from_json(raw);
  } catch (const SpecError& e) {
    throw e.under("/scenario");
  }
  spec.controller = scenario.controller.type;
  if (const json* c = o.find("controller")) {
    spec.controller = controller_named(*c, "/controller").name;
    if (spec.controller != scenario.controller.type && raw.is_object() && raw.contains("controller") &&
        raw["controller"].is_object() && raw["controller"].contains("gains"))
      throw SpecError("/scenario/controller/gains", "gains for " + scenario.controller.type + ", but /controller is " +
                                                        spec.controller);
  }
  if (scenario.controller.type != spec.controller)  // the scenario gave no gains: the controller's defaults
    scenario.controller = default_controller_params(controller_description(spec.controller), scenario.n());
  spec.scenario = scenario_to_json(scenario);

  spec.box = box_from_json(o.required("box"), "/box", spec.scenario);

  if (const json* m = o.find("metric")) spec.metric = spec::string(*m, "/metric");
  check_metric(spec.metric, "/metric", spec.controller, scenario.robot);
  if (const json* p = o.find("divergence_penalty")) spec.divergence_penalty = spec::number(*p, "/divergence_penalty");
  if (const json* s = o.find("random_seed")) spec.random_seed = spec::seed(*s, "/random_seed");
  if (const json* t = o.find("threads")) spec.threads = static_cast<int>(falsify_fields().integer(*t, "/threads"));

  spec.search = read_worst_case_search(o, spec.box);
  return spec;
}

json falsify_to_json(const FalsifySpec& spec) {
  json out = {{"scenario", spec.scenario},
              {"controller", spec.controller},
              {"box", box_to_json(spec.box)},
              {"metric", spec.metric},
              {"divergence_penalty", spec.divergence_penalty},
              {"random_seed", spec.random_seed},
              {"threads", spec.threads}};
  write_search_settings(spec.search, out);
  return out;
}

json load_falsify_document(const std::string& file) { return read_spec_file(file, "spec file", ""); }

std::vector<Variable> falsify_variables(const FalsifySpec& spec) {
  std::vector<Variable> vars;
  for (const BoxDimension& d : spec.box) {
    const double nominal = spec.scenario.at(json::json_pointer(d.path)).get<double>();
    const double start = nominal >= d.low && nominal <= d.high ? nominal : middle(d);
    vars.push_back({d.path, d.low, d.high, d.log, start});
  }
  return vars;
}

Scenario falsify_scenario(const FalsifySpec& spec, const std::vector<double>& values) {
  json doc = spec.scenario;
  for (std::size_t k = 0; k < spec.box.size(); ++k) set_by_pointer(doc, spec.box[k].path, values.at(k));
  return scenario_from_json(doc);
}

CampaignSpec random_baseline_campaign(const FalsifySpec& spec, long long samples) {
  json dispersions = json::array();
  for (const BoxDimension& d : spec.box) {
    if (d.low == d.high) dispersions.push_back({{"path", d.path}, {"distribution", "constant"}, {"value", d.low}});
    else
      dispersions.push_back(
          {{"path", d.path}, {"distribution", d.log ? "loguniform" : "uniform"}, {"low", d.low}, {"high", d.high}});
  }
  const json doc = {{"scenario", spec.scenario},
                    {"controllers", {spec.controller}},
                    {"samples", samples},
                    {"seed", spec.random_seed},
                    {"sampler", "random"},
                    {"dispersions", dispersions},
                    {"threads", spec.threads},
                    {"noise_seed", "scenario"}};
  return campaign_from_json(doc);
}

}  // namespace ftclab
