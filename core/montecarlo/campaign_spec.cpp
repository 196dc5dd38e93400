// Campaign JSON: shape checks while reading, then the dispersion checks that
// need the scenario (path exists, support stays in the field's valid range).
#include "core/montecarlo/campaign_spec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <set>

#include "core/controllers/registry.hpp"
#include "core/montecarlo/dispersion.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

std::string got_type(const json& v) { return std::string("got ") + v.type_name(); }

void check_keys(const json& j, const std::string& path, std::initializer_list<const char*> keys) {
  if (!j.is_object()) throw SpecError(path, "expected an object, " + got_type(j));
  for (const auto& item : j.items()) {
    const auto known = [&](const char* k) { return item.key() == k; };
    if (std::none_of(keys.begin(), keys.end(), known)) throw SpecError(spec::join(path, item.key()), "unknown key");
  }
}

const json* find(const json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

template <class Enum, std::size_t N>
Enum as_enum(const json& v, const std::string& path, const Enum (&values)[N]) {
  const std::string& s = spec::string(v, path);
  std::string allowed;
  for (Enum e : values) {
    if (s == to_string(e)) return e;
    allowed += (allowed.empty() ? "\"" : ", \"") + std::string(to_string(e)) + "\"";
  }
  throw SpecError(path, "must be one of " + allowed + ", got " + v.dump());
}

constexpr Distribution kDistributions[] = {Distribution::uniform, Distribution::normal, Distribution::loguniform,
                                           Distribution::choice, Distribution::constant};
constexpr SamplerKind kSamplers[] = {SamplerKind::random, SamplerKind::lhs, SamplerKind::sobol};
constexpr NoiseSeed kNoiseSeeds[] = {NoiseSeed::per_sample, NoiseSeed::scenario};

// The mandatory number `key` of a dispersion object.
double required_number(const json& j, const char* key, const std::string& path) {
  const json* v = find(j, key);
  if (!v) throw SpecError(path + "/" + key, "required");
  return spec::finite_number(*v, path + "/" + key);
}

bool is_scalar(const json& v) { return v.is_number() || v.is_string() || v.is_boolean(); }

Dispersion read_dispersion(const json& j, const std::string& path) {
  if (!j.is_object()) throw SpecError(path, "expected an object, " + got_type(j));
  Dispersion d;
  const json* p = find(j, "path");
  if (!p) throw SpecError(path + "/path", "required");
  d.path = spec::string(*p, path + "/path");
  const json* dist = find(j, "distribution");
  if (!dist) throw SpecError(path + "/distribution", "required");
  d.distribution = as_enum(*dist, path + "/distribution", kDistributions);
  switch (d.distribution) {
    case Distribution::uniform:
    case Distribution::loguniform: {
      check_keys(j, path, {"path", "distribution", "low", "high"});
      d.low = required_number(j, "low", path);
      d.high = required_number(j, "high", path);
      if (d.distribution == Distribution::loguniform && !(d.low > 0))
        throw SpecError(path + "/low", "must be > 0 for a loguniform distribution, got " + spec::fmt(d.low));
      if (!(d.high > d.low))
        throw SpecError(path + "/high", "must be > low = " + spec::fmt(d.low) + ", got " + spec::fmt(d.high) +
                                            " (use \"constant\" for a fixed value)");
      break;
    }
    case Distribution::normal: {
      check_keys(j, path, {"path", "distribution", "mean", "std", "low", "high"});
      d.mean = required_number(j, "mean", path);
      d.std = required_number(j, "std", path);
      if (!(d.std > 0)) throw SpecError(path + "/std", "must be > 0, got " + spec::fmt(d.std));
      if (const json* v = find(j, "low"); v && !v->is_null()) d.low = spec::finite_number(*v, path + "/low");
      if (const json* v = find(j, "high"); v && !v->is_null()) d.high = spec::finite_number(*v, path + "/high");
      if (!(d.high > d.low)) throw SpecError(path + "/high", "must be > low = " + spec::fmt(d.low) + ", got " + spec::fmt(d.high));
      // An interval in the far tail would make every draw its end point.
      const double a = (d.low - d.mean) / d.std, b = (d.high - d.mean) / d.std;
      const double mass = a > 0 ? normal_ccdf(a) - normal_ccdf(b) : normal_cdf(b) - normal_cdf(a);
      if (!(mass >= 1e-12))
        throw SpecError(path, "the interval [low, high] holds almost none of the normal's probability (" + spec::fmt(mass) +
                                  ")");
      break;
    }
    case Distribution::choice: {
      check_keys(j, path, {"path", "distribution", "values"});
      const json* v = find(j, "values");
      if (!v) throw SpecError(path + "/values", "required");
      if (!v->is_array()) throw SpecError(path + "/values", "expected an array, " + got_type(*v));
      if (v->empty()) throw SpecError(path + "/values", "expected at least one value");
      for (std::size_t k = 0; k < v->size(); ++k) {
        const json& x = (*v)[k];
        if (!is_scalar(x))
          throw SpecError(path + "/values/" + std::to_string(k), "expected a number, string or boolean, " + got_type(x));
        d.values.push_back(x);
      }
      break;
    }
    case Distribution::constant: {
      check_keys(j, path, {"path", "distribution", "value"});
      const json* v = find(j, "value");
      if (!v) throw SpecError(path + "/value", "required");
      if (!is_scalar(*v)) throw SpecError(path + "/value", "expected a number, string or boolean, " + got_type(*v));
      d.values.push_back(*v);
      break;
    }
  }
  return d;
}

// "must be > 0, got -1.8e+308" -> "must be > 0": the bound without the probe value.
std::string bound_only(const std::string& message) {
  const auto at = message.find(", got ");
  return at == std::string::npos ? message : message.substr(0, at);
}

// The dispersion's path must exist in the normalised scenario and every
// support point must give a valid scenario (other fields at their nominal values).
void check_dispersion_support(const Dispersion& d, const json& scenario, const std::string& path) {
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
    json probe = scenario;
    set_by_pointer(probe, d.path, point.value);
    try {
      scenario_from_json(probe);
    } catch (const SpecError& e) {
      const std::string field = e.path().empty() ? std::string("/") : e.path();
      if (point.unbounded)
        throw SpecError(path, std::string("a normal without \"") + point.where + "\" is unbounded " +
                                  (point.where == "low" ? "below" : "above") + ", but " + field + " " +
                                  bound_only(e.message()) + "; add \"" + point.where + "\"");
      const std::string value = point.value.is_number_float() ? spec::fmt(point.value.get<double>()) : point.value.dump();
      if (point.where.empty())
        throw SpecError(path, "the interior value " + value + " would make " + field + ": " + e.message() +
                                  (is_continuous(d) ? " (a continuous distribution cannot disperse this field; use \"choice\")"
                                                    : ""));
      throw SpecError(path + "/" + point.where,
                      "the support reaches " + value + ", where " + field + ": " + e.message());
    }
  }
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

const char* to_string(NoiseSeed n) {
  switch (n) {
    case NoiseSeed::per_sample: return "per_sample";
    case NoiseSeed::scenario: return "scenario";
  }
  return "unknown";
}

bool CampaignSpec::draws_noise_seed() const {
  if (noise_seed != NoiseSeed::per_sample) return false;
  return std::none_of(dispersions.begin(), dispersions.end(),
                      [](const Dispersion& d) { return d.path == "/simulation/seed"; });
}

CampaignSpec campaign_from_json(const json& doc) {
  if (!doc.is_object()) throw SpecError("", "expected an object, " + got_type(doc), /*whole_document=*/true);
  if (doc.contains("scenario_file"))
    throw SpecError("/scenario_file",
                    "only a campaign file read by the CLI may name a scenario file; give the \"scenario\" itself");
  check_keys(doc, "", {"scenario", "controllers", "samples", "seed", "sampler", "dispersions", "threads", "stop",
                       "noise_seed", "robustness_map"});
  CampaignSpec spec;

  Scenario scenario;
  try {
    scenario = scenario_from_json(doc.contains("scenario") ? doc["scenario"] : json::object());
  } catch (const SpecError& e) {
    throw SpecError("/scenario" + e.path(), e.message());
  }
  spec.scenario = scenario_to_json(scenario);

  if (const json* v = find(doc, "controllers")) {
    if (!v->is_array()) throw SpecError("/controllers", "expected an array, " + got_type(*v));
    if (v->empty()) throw SpecError("/controllers", "expected at least one controller");
    for (std::size_t k = 0; k < v->size(); ++k) {
      const std::string p = "/controllers/" + std::to_string(k);
      const std::string& c = controller_named((*v)[k], p).name;
      if (std::find(spec.controllers.begin(), spec.controllers.end(), c) != spec.controllers.end())
        throw SpecError(p, "\"" + c + "\" is listed twice");
      spec.controllers.push_back(c);
    }
  } else {
    spec.controllers = {scenario.controller.type};
  }

  if (const json* v = find(doc, "samples")) spec.samples = spec::integer(*v, "/samples", 1, kMaxSamples);
  if (const json* v = find(doc, "seed")) spec.seed = spec::seed(*v, "/seed");
  if (const json* v = find(doc, "sampler")) spec.sampler = as_enum(*v, "/sampler", kSamplers);
  if (const json* v = find(doc, "threads")) spec.threads = static_cast<int>(spec::integer(*v, "/threads", 0, 1024));
  if (const json* v = find(doc, "noise_seed")) spec.noise_seed = as_enum(*v, "/noise_seed", kNoiseSeeds);

  if (const json* v = find(doc, "stop"); v && !v->is_null()) {
    check_keys(*v, "/stop", {"ci_halfwidth", "check_every"});
    if (const json* h = find(*v, "ci_halfwidth"); h && !h->is_null()) {
      spec.stop.ci_halfwidth = spec::finite_number(*h, "/stop/ci_halfwidth");
      if (!(spec.stop.ci_halfwidth > 0 && spec.stop.ci_halfwidth <= 0.5))
        throw SpecError("/stop/ci_halfwidth", "must be in (0, 0.5], got " + spec::fmt(spec.stop.ci_halfwidth));
    }
    if (const json* c = find(*v, "check_every")) spec.stop.check_every = spec::integer(*c, "/stop/check_every", 1, kMaxSamples);
  }

  if (const json* v = find(doc, "dispersions")) {
    if (!v->is_array()) throw SpecError("/dispersions", "expected an array, " + got_type(*v));
    if (v->size() > static_cast<std::size_t>(kMaxDispersions))
      throw SpecError("/dispersions", "expected at most " + std::to_string(kMaxDispersions) + " dispersions, got " +
                                          std::to_string(v->size()));
    std::set<std::string> seen;
    for (std::size_t k = 0; k < v->size(); ++k) {
      const std::string p = "/dispersions/" + std::to_string(k);
      Dispersion d = read_dispersion((*v)[k], p);
      if (!seen.insert(d.path).second) throw SpecError(p + "/path", "\"" + d.path + "\" is dispersed twice");
      check_dispersion_support(d, spec.scenario, p);
      spec.dispersions.push_back(std::move(d));
    }
  }

  // LHS keeps one stratum index per (sample, dispersion): bound its memory (1 GB).
  constexpr long long kMaxLhsCells = 250'000'000;
  if (spec.sampler == SamplerKind::lhs && spec.samples * static_cast<long long>(spec.dispersions.size()) > kMaxLhsCells)
    throw SpecError("/samples", "lhs keeps one stratum per sample and dispersion: samples x dispersions must be <= " +
                                    std::to_string(kMaxLhsCells) + ", got " + std::to_string(spec.samples) + " x " +
                                    std::to_string(spec.dispersions.size()));

  // The heat map's axes: named dispersions, by default the first two that vary.
  std::vector<std::string> varying;
  for (const Dispersion& d : spec.dispersions)
    if (is_random(d)) varying.push_back(d.path);
  if (varying.size() >= 2) {
    spec.robustness_map.x = varying[0];
    spec.robustness_map.y = varying[1];
  }
  if (const json* v = find(doc, "robustness_map"); v && !v->is_null()) {
    check_keys(*v, "/robustness_map", {"x", "y", "bins"});
    for (const char* axis : {"x", "y"}) {
      const json* a = find(*v, axis);
      if (!a || a->is_null()) continue;  // null: no map (what campaign_to_json writes then)
      const std::string p = std::string("/robustness_map/") + axis;
      const std::string& path = spec::string(*a, p);
      if (std::find(varying.begin(), varying.end(), path) == varying.end())
        throw SpecError(p, "\"" + path + "\" is not the path of a dispersion that varies");
      (axis[0] == 'x' ? spec.robustness_map.x : spec.robustness_map.y) = path;
    }
    if (const json* b = find(*v, "bins")) spec.robustness_map.bins = static_cast<int>(spec::integer(*b, "/robustness_map/bins", 1, 100));
    if (spec.robustness_map.x.empty() != spec.robustness_map.y.empty())
      throw SpecError("/robustness_map", "needs both x and y (a campaign with fewer than two varying dispersions has no map)");
    if (!spec.robustness_map.x.empty() && spec.robustness_map.x == spec.robustness_map.y)
      throw SpecError("/robustness_map/y", "must differ from x");
  }
  return spec;
}

json campaign_to_json(const CampaignSpec& spec) {
  json controllers = json::array();
  for (const std::string& c : spec.controllers) controllers.push_back(c);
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
  };
}

json load_campaign_document(const std::string& file) {
  json doc = read_json_file(file, "", "campaign file");
  if (!doc.is_object()) throw SpecError("", "expected an object, " + got_type(doc), /*whole_document=*/true);
  if (const json* sf = find(doc, "scenario_file")) {
    const std::string& name = spec::string(*sf, "/scenario_file");
    if (doc.contains("scenario")) throw SpecError("/scenario_file", "give either \"scenario\" or \"scenario_file\", not both");
    std::filesystem::path p(name);
    if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
    doc["scenario"] = read_json_file(p.string(), "/scenario_file", "scenario file", "/scenario");
    doc.erase("scenario_file");
  }
  return doc;
}

Scenario campaign_scenario_for(const Scenario& sample_scenario, const std::string& type) {
  Scenario s = sample_scenario;
  if (s.controller.type != type) s.controller = default_controller_params(controller_description(type), s.n());
  return s;
}

}  // namespace ftclab
