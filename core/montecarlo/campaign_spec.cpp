// Campaign JSON: shape checks while reading, then the dispersion checks that
// need the scenario (path exists, support stays in the field's valid range).
#include "core/montecarlo/campaign_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <regex>
#include <set>

#include "core/controllers/registry.hpp"
#include "core/montecarlo/campaign_fields.hpp"
#include "core/montecarlo/dispersion.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"
#include "core/util/json_reader.hpp"
#include "core/util/number_text.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

bool is_scalar(const json& v) { return v.is_number() || v.is_string() || v.is_boolean(); }

json scalar(const json& v, const std::string& path) {
  if (!is_scalar(v)) spec::wrong_type(path, "a number, string or boolean", v);
  return v;
}

Dispersion read_dispersion(const json& j, const std::string& path) {
  Dispersion d;
  {
    // The distribution decides which keys are known; first the keys of any distribution.
    const spec::Object any(j, path, campaign_fields().keys("/dispersions/*"));
    d.path = spec::string(any.required("path"), any.path("path"));
    d.distribution =
        spec::enum_value<Distribution>(any.required("distribution"), any.path("distribution"), kDistributions);
  }
  const spec::Object o(j, path, dispersion_keys(d.distribution));
  const auto required_number = [&](const char* key) { return spec::number(o.required(key), o.path(key)); };
  switch (d.distribution) {
    case Distribution::uniform:
    case Distribution::loguniform: {
      d.low = required_number("low");
      d.high = required_number("high");
      if (d.distribution == Distribution::loguniform && !(d.low > 0))
        throw SpecError::out_of_range(o.path("low"), "must be > 0 for a loguniform distribution", number_text(d.low));
      if (!(d.high > d.low))
        throw SpecError(o.path("high"), "must be > low = " + number_text(d.low) + ", got " + number_text(d.high) +
                                            " (use \"constant\" for a fixed value)");
      break;
    }
    case Distribution::normal: {
      d.mean = required_number("mean");
      d.std = campaign_fields().number(o.required("std"), o.path("std"));
      // null: that side untruncated (what dispersion_to_json writes then).
      if (const json* v = o.find_nullable("low")) d.low = spec::number(*v, o.path("low"));
      if (const json* v = o.find_nullable("high")) d.high = spec::number(*v, o.path("high"));
      if (!(d.high > d.low))
        throw SpecError::out_of_range(o.path("high"), "must be > low = " + number_text(d.low), number_text(d.high));
      // An interval in the far tail would make every draw its end point.
      const double a = (d.low - d.mean) / d.std, b = (d.high - d.mean) / d.std;
      const double mass = a > 0 ? normal_ccdf(a) - normal_ccdf(b) : normal_cdf(b) - normal_cdf(a);
      if (!(mass >= 1e-12))
        throw SpecError(path, "the interval [low, high] holds almost none of the normal's probability (" +
                                  number_text(mass) + ")");
      break;
    }
    case Distribution::choice: {
      const json& values = spec::array(o.required("values"), o.path("values"));
      if (values.empty()) throw SpecError(o.path("values"), "expected at least one value");
      for (std::size_t k = 0; k < values.size(); ++k)
        d.values.push_back(scalar(values[k], spec::join(o.path("values"), k)));
      break;
    }
    case Distribution::constant: d.values.push_back(scalar(o.required("value"), o.path("value"))); break;
  }
  return d;
}

// The dispersion's path must exist in the normalised scenario and every
// support point must give a valid scenario (other fields at their nominal values).
void check_dispersion_support(const Dispersion& d, const json& scenario, const ScenarioProbe& probe_scenario,
                              const std::string& path) {
  if (d.path == "/controller/type" || d.path.rfind("/controller/type/", 0) == 0)
    throw SpecError(path + "/path", "the controller is chosen by /controllers, not by a dispersion");
  if (d.path.empty()) throw SpecError(path + "/path", "must point to a field of the scenario, got \"\"");
  {
    json probe = scenario;
    try {
      set_by_pointer(probe, d.path, nullptr);  // existence only
    } catch (const SpecError& e) {
      throw SpecError(path + "/path", e.message() + " (" + d.path + "; the scenario's fields are listed in docs/scenario.md)");
    }
  }
  for (const SupportPoint& point : support_points(d)) {
    try {
      probe_scenario.check(d.path, point.value);
    } catch (const SpecError& e) {
      const std::string field = e.path().empty() ? std::string("/") : e.path();
      if (point.unbounded) {
        // The bound alone: the probe value (+-DBL_MAX) is no value the user gave.
        const std::string& bound = e.requirement().empty() ? e.message() : e.requirement();
        throw SpecError(path, std::string("a normal without \"") + point.where + "\" is unbounded " +
                                  (point.where == "low" ? "below" : "above") + ", but " + field + " " + bound +
                                  "; add \"" + point.where + "\"");
      }
      const std::string value = point.value.is_number_float() ? number_text(point.value.get<double>()) : point.value.dump();
      if (point.where.empty())
        throw SpecError(path, "the interior value " + value + " would make " + field + ": " + e.message() +
                                  (is_continuous(d) ? " (a continuous distribution cannot disperse this field; use \"choice\")"
                                                    : ""));
      throw SpecError(path + "/" + point.where,
                      "the support reaches " + value + ", where " + field + ": " + e.message());
    }
  }
}

// A registered controller's name, or a contender object {"name", "type", "gains"}
// whose gains are read and checked as a scenario's /controller/gains for n joints.
Contender read_contender(const json& v, const std::string& path, int n) {
  if (v.is_string()) {
    return Contender::plain(controller_named(v, path).name);
  }
  if (!v.is_object()) spec::wrong_type(path, "a controller name or a {\"name\", \"type\", \"gains\"} object", v);
  const spec::Object o(v, path, campaign_fields().keys("/controllers/*"));
  Contender c;
  c.name = spec::string(o.required("name"), o.path("name"));
  static const std::regex name_rule(kContenderNamePattern);
  if (!std::regex_match(c.name, name_rule))
    throw SpecError::out_of_range(o.path("name"), "must be 1 to " + std::to_string(kMaxContenderNameLength) + " letters, digits, _, . or -", json(c.name).dump());
  const ControllerDescription& type = controller_named(o.required("type"), o.path("type"));
  c.type = type.name;
  if (const ControllerDescription* same_name = find_controller(c.name); same_name && same_name != &type)
    throw SpecError(o.path("name"), "\"" + c.name + "\" is the registered controller of that name; a contender of type " +
                                        c.type + " needs another name");
  const json* gains = o.find("gains");
  ControllerParams params = read_controller_gains(type, gains ? *gains : json::object(), n, o.path("gains"));
  validate_controller_gains(params, n, o.path("gains"));
  c.gains = std::move(params);
  return c;
}

// A draw of /controller/gains/* changes the scenario's controller block,
// which only a plain-name contender of the scenario's type runs with.
void check_gain_dispersion(const Dispersion& d, const CampaignSpec& spec, const std::string& path) {
  if (d.path.rfind("/controller/gains/", 0) != 0) return;
  const std::string type = spec.scenario["controller"]["type"].get<std::string>();
  for (const Contender& c : spec.controllers)
    if (c.is_plain_name() && c.type == type) return;
  throw SpecError(path + "/path", "a draw of the scenario's " + type + " gains reaches only the plain-name contender \"" +
                                      type + "\", which /controllers does not list (a contender object keeps its own gains)");
}

json dispersion_to_json(const Dispersion& d) {
  json j = {{"path", d.path}, {"distribution", to_string(d.distribution)}};
  const auto bound = [](double v) { return std::isinf(v) ? json(nullptr) : json(v); };
  switch (d.distribution) {
    case Distribution::uniform:
    case Distribution::loguniform: j["low"] = d.low; j["high"] = d.high; break;
    case Distribution::normal:
      j["mean"] = d.mean; j["std"] = d.std; j["low"] = bound(d.low); j["high"] = bound(d.high);
      break;
    case Distribution::choice: j["values"] = d.values; break;
    case Distribution::constant: j["value"] = d.values.at(0); break;
  }
  return j;
}


}  // namespace

const char* to_string(Distribution d) {
  switch (d) {
    case Distribution::uniform: return "uniform";
    case Distribution::normal: return "normal";
    case Distribution::loguniform: return "loguniform";
    case Distribution::choice: return "choice";
    case Distribution::constant: return "constant";
  }
  return "unknown";
}

const char* to_string(SamplerKind s) {
  switch (s) {
    case SamplerKind::random: return "random";
    case SamplerKind::lhs: return "lhs";
    case SamplerKind::sobol: return "sobol";
  }
  return "unknown";
}

const char* to_string(SensitivityMethod m) {
  switch (m) {
    case SensitivityMethod::spearman: return "spearman";
    case SensitivityMethod::sobol: return "sobol";
  }
  return "unknown";
}

const char* to_string(NoiseSeed n) {
  switch (n) {
    case NoiseSeed::per_sample: return "per_sample";
    case NoiseSeed::scenario: return "scenario";
  }
  return "unknown";
}

std::optional<std::size_t> CampaignSpec::find_contender(const std::string& name) const {
  for (std::size_t k = 0; k < controllers.size(); ++k)
    if (controllers[k].name == name) return k;
  return std::nullopt;
}

bool CampaignSpec::draws_noise_seed() const {
  if (noise_seed != NoiseSeed::per_sample) return false;
  return std::none_of(dispersions.begin(), dispersions.end(),
                      [](const Dispersion& d) { return d.path == "/simulation/seed"; });
}

CampaignSpec campaign_from_json(const json& doc) {
  if (doc.is_object() && doc.contains("scenario_file"))
    throw SpecError("/scenario_file",
                    "only a campaign file read by the CLI may name a scenario file; give the \"scenario\" itself");
  const DocumentFields& fields = campaign_fields();
  const spec::Object o(doc, "", fields.keys(""));
  o.check_schema_key();
  CampaignSpec spec;

  Scenario scenario;
  try {
    scenario = scenario_from_json(o.object_or_empty("scenario"));
  } catch (const SpecError& e) {
    throw e.under("/scenario");
  }
  spec.scenario = scenario_to_json(scenario);

  if (const json* v = o.find("controllers")) {
    if (spec::array(*v, "/controllers").empty()) throw SpecError("/controllers", "expected at least one controller");
    if (v->size() > static_cast<std::size_t>(kMaxContenders))
      throw SpecError("/controllers", "expected at most " + std::to_string(kMaxContenders) + " contenders, got " +
                                          std::to_string(v->size()));
    for (std::size_t k = 0; k < v->size(); ++k) {
      const std::string p = spec::join("/controllers", k);
      Contender c = read_contender((*v)[k], p, scenario.n());
      if (spec.find_contender(c.name))
        throw SpecError(c.is_plain_name() ? p : p + "/name", "\"" + c.name + "\" is listed twice");
      spec.controllers.push_back(std::move(c));
    }
  } else {
    spec.controllers = {Contender::plain(scenario.controller.type)};
  }

  const json* samples_given = o.find("samples");
  if (samples_given) spec.samples = fields.integer(*samples_given, "/samples");
  if (const json* v = o.find("seed")) spec.seed = spec::seed(*v, "/seed");
  if (const json* v = o.find("sampler")) spec.sampler = spec::enum_value<SamplerKind>(*v, "/sampler", kSamplers);
  if (const json* v = o.find("threads")) spec.threads = static_cast<int>(fields.integer(*v, "/threads"));
  if (const json* v = o.find("noise_seed"))
    spec.noise_seed = spec::enum_value<NoiseSeed>(*v, "/noise_seed", kNoiseSeeds);

  if (const json* v = o.find_nullable("stop")) {  // null: no early stop
    const spec::Object stop(*v, "/stop", fields.keys("/stop"));
    if (const json* h = stop.find_nullable("ci_halfwidth"))  // null: off (what campaign_to_json writes then)
      spec.stop.ci_halfwidth = fields.number(*h, "/stop/ci_halfwidth");
    if (const json* c = stop.find("check_every")) spec.stop.check_every = fields.integer(*c, "/stop/check_every");
  }

  if (const json* v = o.find("dispersions")) {
    if (spec::array(*v, "/dispersions").size() > static_cast<std::size_t>(kMaxDispersions))
      throw SpecError("/dispersions", "expected at most " + std::to_string(kMaxDispersions) + " dispersions, got " +
                                          std::to_string(v->size()));
    std::set<std::string> seen;
    const ScenarioProbe probe_scenario(spec.scenario);
    for (std::size_t k = 0; k < v->size(); ++k) {
      const std::string p = spec::join("/dispersions", k);
      Dispersion d = read_dispersion((*v)[k], p);
      if (!seen.insert(d.path).second) throw SpecError(p + "/path", "\"" + d.path + "\" is dispersed twice");
      check_dispersion_support(d, spec.scenario, probe_scenario, p);
      check_gain_dispersion(d, spec, p);
      spec.dispersions.push_back(std::move(d));
    }
  }

  if (const json* v = o.find_nullable("sensitivity")) {  // null: spearman
    const spec::Object s(*v, "/sensitivity", fields.keys("/sensitivity"));
    if (const json* m = s.find("method"))
      spec.sensitivity.method = spec::enum_value<SensitivityMethod>(*m, "/sensitivity/method", kSensitivityMethods);
    for (const char* key : {"base_samples", "bootstrap"}) {
      const json* k = s.find_nullable(key);
      if (!k) continue;  // null: the default (what campaign_to_json writes for spearman)
      if (!spec.sensitivity.sobol())
        throw SpecError(s.path(key), "only a \"sobol\" sensitivity takes it (the method is \"" +
                                         std::string(to_string(spec.sensitivity.method)) + "\")");
      const long long value = fields.integer(*k, s.path(key));
      if (std::string_view(key) == "base_samples") spec.sensitivity.base_samples = value;
      else spec.sensitivity.bootstrap = static_cast<int>(value);
    }
  }
  // Saltelli's design fixes the sample count; a campaign cut short (early
  // stop) would leave base rows without some of their blocks.
  if (spec.sensitivity.sobol()) {
    const auto varying = static_cast<long long>(std::count_if(spec.dispersions.begin(), spec.dispersions.end(),
                                                              [](const Dispersion& d) { return is_random(d); }));
    if (varying == 0)
      throw SpecError("/sensitivity/method", "sobol needs at least one dispersion that varies");
    const long long n = spec.sensitivity.base_samples;
    if (n > kMaxSamples / (varying + 2))
      throw SpecError("/sensitivity/base_samples", "base_samples x (varying dispersions + 2) must be <= " +
                                                       std::to_string(kMaxSamples) + ", got " + std::to_string(n) +
                                                       " x " + std::to_string(varying + 2));
    if (samples_given && spec.samples != n * (varying + 2))
      throw SpecError("/samples", "a sobol design runs base_samples x (varying dispersions + 2) = " + std::to_string(n) +
                                      " x " + std::to_string(varying + 2) + " = " + std::to_string(n * (varying + 2)) +
                                      " samples; give that or leave \"samples\" out, got " + std::to_string(spec.samples));
    spec.samples = n * (varying + 2);
    if (spec.stop.ci_halfwidth > 0)
      throw SpecError("/stop/ci_halfwidth", "early stop would cut a sobol design short; leave it out (null)");
  }

  // LHS keeps one stratum index per (point, dimension): bound its memory (1 GB).
  // A sobol design draws base_samples points of twice the dimensions (A's row and B's).
  constexpr long long kMaxLhsCells = 250'000'000;
  const long long lhs_points = spec.sensitivity.sobol() ? spec.sensitivity.base_samples : spec.samples;
  const long long lhs_dims = static_cast<long long>(spec.dispersions.size()) * (spec.sensitivity.sobol() ? 2 : 1);
  if (spec.sampler == SamplerKind::lhs && lhs_points * lhs_dims > kMaxLhsCells)
    throw SpecError(spec.sensitivity.sobol() ? "/sensitivity/base_samples" : "/samples",
                    std::string("lhs keeps one stratum per point and dimension: ") +
                        (spec.sensitivity.sobol() ? "base_samples x (2 x dispersions)" : "samples x dispersions") +
                        " must be <= " + std::to_string(kMaxLhsCells) + ", got " + std::to_string(lhs_points) + " x " +
                        std::to_string(lhs_dims));

  // The heat map's axes: named dispersions, by default the first two that vary.
  std::vector<std::string> varying;
  for (const Dispersion& d : spec.dispersions)
    if (is_random(d)) varying.push_back(d.path);
  if (varying.size() >= 2) {
    spec.robustness_map.x = varying[0];
    spec.robustness_map.y = varying[1];
  }
  if (const json* v = o.find_nullable("robustness_map")) {  // null: the default axes
    const spec::Object map(*v, "/robustness_map", fields.keys("/robustness_map"));
    for (const char* axis : {"x", "y"}) {
      const json* a = map.find_nullable(axis);
      if (!a) continue;  // null: no map (what campaign_to_json writes then)
      const std::string p = map.path(axis);
      const std::string& path = spec::string(*a, p);
      if (std::find(varying.begin(), varying.end(), path) == varying.end())
        throw SpecError(p, "\"" + path + "\" is not the path of a dispersion that varies");
      (axis[0] == 'x' ? spec.robustness_map.x : spec.robustness_map.y) = path;
    }
    if (const json* b = map.find("bins"))
      spec.robustness_map.bins = static_cast<int>(fields.integer(*b, "/robustness_map/bins"));
    if (spec.robustness_map.x.empty() != spec.robustness_map.y.empty())
      throw SpecError("/robustness_map", "needs both x and y (a campaign with fewer than two varying dispersions has no map)");
    if (!spec.robustness_map.x.empty() && spec.robustness_map.x == spec.robustness_map.y)
      throw SpecError("/robustness_map/y", "must differ from x");
  }
  return spec;
}

json campaign_to_json(const CampaignSpec& spec) {
  json controllers = json::array();
  for (const Contender& c : spec.controllers) controllers.push_back(contender_to_json(c));
  json dispersions = json::array();
  for (const Dispersion& d : spec.dispersions) dispersions.push_back(dispersion_to_json(d));
  const auto path_or_null = [](const std::string& p) { return p.empty() ? json(nullptr) : json(p); };
  return {
      {"scenario", spec.scenario},
      {"controllers", controllers},
      {"samples", spec.samples},
      {"seed", spec.seed},
      {"sampler", to_string(spec.sampler)},
      {"dispersions", dispersions},
      {"threads", spec.threads},
      {"stop",
       {{"ci_halfwidth", spec.stop.ci_halfwidth > 0 ? json(spec.stop.ci_halfwidth) : json(nullptr)},
        {"check_every", spec.stop.check_every}}},
      {"noise_seed", to_string(spec.noise_seed)},
      {"robustness_map",
       {{"x", path_or_null(spec.robustness_map.x)},
        {"y", path_or_null(spec.robustness_map.y)},
        {"bins", spec.robustness_map.bins}}},
      {"sensitivity",
       {{"method", to_string(spec.sensitivity.method)},
        {"base_samples", spec.sensitivity.sobol() ? json(spec.sensitivity.base_samples) : json(nullptr)},
        {"bootstrap", spec.sensitivity.sobol() ? json(spec.sensitivity.bootstrap) : json(nullptr)}}},
  };
}

json load_campaign_document(const std::string& file) { return read_spec_file(file, "campaign file", ""); }

Scenario campaign_scenario_for(const Scenario& sample_scenario, const Contender& contender) {
  Scenario s = sample_scenario;
  if (contender.gains) {
    validate_controller_gains(*contender.gains, s.n(), "/controller/gains");
    s.controller = *contender.gains;
  } else if (s.controller.type != contender.type) {
    s.controller = default_controller_params(controller_description(contender.type), s.n());
  }
  return s;
}

json contender_to_json(const Contender& c) {
  if (c.is_plain_name()) return c.name;
  return {{"name", c.name}, {"type", c.type}, {"gains", controller_gains_to_json(*c.gains)}};
}

}  // namespace ftclab
