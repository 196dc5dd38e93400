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
#include "core/sim/metrics.hpp"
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

// The keys each estimator method takes (beside "method").
std::vector<std::string> estimator_method_keys(EstimatorMethod m) {
  switch (m) {
    case EstimatorMethod::monte_carlo: return {};
    case EstimatorMethod::subset: return {"p0", "samples_per_level", "max_levels", "cov"};
    case EstimatorMethod::importance: return {"samples_per_stage", "max_stages", "rho", "samples", "cov"};
  }
  return {};
}

// /estimator and /limit_state; a subset or importance estimator derives the
// campaign's samples (its worst-case budget per controller).
void read_estimator(const spec::Object& o, CampaignSpec& spec, bool samples_given) {
  const DocumentFields& fields = campaign_fields();
  EstimatorSpec& e = spec.estimator;
  if (const json* v = o.find_nullable("estimator")) {  // null: monte_carlo
    const spec::Object est(*v, "/estimator", fields.keys("/estimator"));
    if (const json* m = est.find("method"))
      e.method = spec::enum_value<EstimatorMethod>(*m, "/estimator/method", kEstimatorMethods);
    const std::vector<std::string> own = estimator_method_keys(e.method);
    for (const std::string& key : fields.keys("/estimator")) {
      if (key == "method") continue;
      const json* k = est.find_nullable(key.c_str());
      if (!k) continue;  // null: the default (what campaign_to_json writes for another method's keys)
      const std::string p = est.path(key.c_str());
      if (std::find(own.begin(), own.end(), key) == own.end())
        throw SpecError(p, "the \"" + std::string(to_string(e.method)) + "\" estimator does not take it (" +
                               (key == "cov" ? "subset and importance"
                                : key == "p0" || key == "samples_per_level" || key == "max_levels" ? "subset"
                                                                                                    : "importance") +
                               " does)");
      if (key == "p0") e.p0 = fields.number(*k, p);
      else if (key == "rho") e.rho = fields.number(*k, p);
      else if (key == "cov") e.cov = fields.number(*k, p);
      else if (key == "samples_per_level") e.samples_per_level = fields.integer(*k, p);
      else if (key == "max_levels") e.max_levels = static_cast<int>(fields.integer(*k, p));
      else if (key == "samples_per_stage") e.samples_per_stage = fields.integer(*k, p);
      else if (key == "max_stages") e.max_stages = static_cast<int>(fields.integer(*k, p));
      else if (key == "samples") e.samples = fields.integer(*k, p);
    }
  }
  if (const json* v = o.find_nullable("limit_state")) {  // null: success negated
    const spec::Object ls(*v, "/limit_state", fields.keys("/limit_state"));
    if (!e.reliability())
      throw SpecError("/limit_state", "only a \"subset\" or \"importance\" estimator takes a limit state (the estimator is \"monte_carlo\")");
    if (const json* m = ls.find("metric")) {
      const std::string& name = spec::string(*m, "/limit_state/metric");
      const std::vector<std::string>& names = metric_names();
      const auto at = std::find(names.begin(), names.end(), name);
      if (name != "success" && (at == names.end() || is_boolean_metric(static_cast<std::size_t>(at - names.begin())))) {
        std::string list = "success";
        for (std::size_t k = 0; k < names.size(); ++k)
          if (!is_boolean_metric(k) && names[k] != "success") list += ", " + names[k];
        throw SpecError("/limit_state/metric", "expected one of " + list + ", got " + json(name).dump());
      }
      spec.limit_state.metric = name;
    }
    if (const json* t = ls.find_nullable("threshold")) {
      spec.limit_state.threshold = fields.number(*t, "/limit_state/threshold");
      if (spec.limit_state.is_success() && spec.limit_state.threshold != 1.0)
        throw SpecError::out_of_range("/limit_state/threshold",
                                      "must be 1 for the \"success\" limit state (its margin is 1 at the scenario's tolerance; name a metric to choose a threshold)",
                                      number_text(spec.limit_state.threshold));
    } else if (!spec.limit_state.is_success()) {
      throw SpecError("/limit_state/threshold", "a limit state on " + spec.limit_state.metric + " needs a threshold");
    }
  }
  if (!e.reliability()) return;
  const char* method = to_string(e.method);
  if (e.method == EstimatorMethod::subset) {
    const double seeds = std::floor(e.p0 * static_cast<double>(e.samples_per_level) + 1e-9);
    if (seeds < 1 || seeds >= static_cast<double>(e.samples_per_level))
      throw SpecError("/estimator/samples_per_level", "p0 x samples_per_level must be at least 1 (the chains of a level), got " +
                                                          number_text(e.p0) + " x " + std::to_string(e.samples_per_level));
  }
  if (e.samples_per_level > kMaxSamples / e.max_levels || e.samples_per_stage > (kMaxSamples - e.samples) / e.max_stages)
    throw SpecError(spec.samples_pointer(), std::string("the ") + method + " estimator's budget (" +
                                                (e.method == EstimatorMethod::subset ? "samples_per_level x max_levels"
                                                                                     : "samples_per_stage x max_stages + samples") +
                                                ") must be <= " + std::to_string(kMaxSamples));
  if (spec.sensitivity.sobol())
    throw SpecError("/estimator/method", std::string("a ") + method + " estimator draws its own points: it cannot run a sobol design");
  if (spec.stop.ci_halfwidth > 0)
    throw SpecError("/stop/ci_halfwidth", std::string("the ") + method + " estimator stops by its own rule; leave it out (null)" +
                                              " and give /estimator/cov");
  if (spec.sampler != SamplerKind::random)
    throw SpecError("/sampler", std::string("the ") + method + " estimator draws its own points: leave the sampler at \"random\"");
  if (std::none_of(spec.dispersions.begin(), spec.dispersions.end(), [](const Dispersion& d) { return is_random(d); }))
    throw SpecError("/estimator/method", std::string("the ") + method + " estimator needs at least one dispersion that varies");
  if (samples_given && spec.samples != e.budget())
    throw SpecError("/samples", std::string("a ") + method + " estimator's samples are its budget per controller, " +
                                    std::to_string(e.budget()) + "; give that or leave \"samples\" out, got " +
                                    std::to_string(spec.samples));
  spec.samples = e.budget();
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

const char* to_string(EstimatorMethod m) {
  switch (m) {
    case EstimatorMethod::monte_carlo: return "monte_carlo";
    case EstimatorMethod::subset: return "subset";
    case EstimatorMethod::importance: return "importance";
  }
  return "unknown";
}

long long EstimatorSpec::budget() const {
  switch (method) {
    case EstimatorMethod::monte_carlo: return 0;
    case EstimatorMethod::subset: return samples_per_level * max_levels;
    case EstimatorMethod::importance: return samples_per_stage * max_stages + samples;
  }
  return 0;
}

const char* CampaignSpec::samples_pointer() const {
  if (sensitivity.sobol()) return "/sensitivity/base_samples";
  if (estimator.method == EstimatorMethod::subset) return "/estimator/samples_per_level";
  if (estimator.method == EstimatorMethod::importance) return "/estimator/samples_per_stage";
  return "/samples";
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
  // An estimator's limit state must be a function of the drawn point: its
  // samples keep the scenario's noise seed (docs/reliability.md).
  if (noise_seed != NoiseSeed::per_sample || estimator.reliability()) return false;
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

  read_estimator(o, spec, samples_given != nullptr);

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
  json doc = {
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
  // monte_carlo writes neither key: the document (and summary.json) of such a campaign stays as it was.
  if (spec.estimator.reliability()) {
    const EstimatorSpec& e = spec.estimator;
    const std::vector<std::string> own = estimator_method_keys(e.method);
    const auto own_or_null = [&](const char* key, const json& value) {
      return std::find(own.begin(), own.end(), key) != own.end() ? value : json(nullptr);
    };
    doc["estimator"] = {{"method", to_string(e.method)},
                        {"p0", own_or_null("p0", e.p0)},
                        {"samples_per_level", own_or_null("samples_per_level", e.samples_per_level)},
                        {"max_levels", own_or_null("max_levels", e.max_levels)},
                        {"samples_per_stage", own_or_null("samples_per_stage", e.samples_per_stage)},
                        {"max_stages", own_or_null("max_stages", e.max_stages)},
                        {"rho", own_or_null("rho", e.rho)},
                        {"samples", own_or_null("samples", e.samples)},
                        {"cov", own_or_null("cov", e.cov > 0 ? json(e.cov) : json(nullptr))}};
    doc["limit_state"] = {{"metric", spec.limit_state.metric}, {"threshold", spec.limit_state.threshold}};
  }
  return doc;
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
