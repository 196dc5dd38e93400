// Tune JSON: shape and range checks while reading, then the checks that need
// the scenario (each parameter's bounds give a valid controller, no dispersion
// overrides a tuned gain) and NLopt's (check_search_setup).
#include "core/util/json_file.hpp"
#include "core/util/number_text.hpp"
#include "optimizer/tune_spec.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/controllers/registry.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/random.hpp"
#include "optimizer/gains.hpp"
#include "optimizer/search_spec.hpp"
#include "optimizer/spec_fields.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

constexpr std::uint64_t kValidationStream = 0x76616c6964617465ULL;  // "validate"

// The campaign block with the tune-owned keys rejected, the scenario's
// controller set to the tuned one, and the training sample count.
CampaignSpec read_campaign(const json& doc, const std::string& controller, long long train_samples) {
  if (!doc.is_object()) spec::wrong_type("/campaign", "an object", doc);
  for (const auto& [key, why] : tune_owned_campaign_keys())
    if (doc.contains(key)) throw SpecError("/campaign/" + key, why);
  if (doc.contains("scenario_file"))  // load_tune_document resolves it in files
    throw SpecError("/campaign/scenario_file",
                    "only a tune file read by the CLI may name a scenario file; give the \"scenario\" itself");

  json campaign = doc;
  const json raw = doc.contains("scenario") ? doc["scenario"] : json::object();
  Scenario scenario;
  try {
    scenario = scenario_from_json(raw);
  } catch (const SpecError& e) {
    throw e.under("/campaign/scenario");
  }
  if (scenario.controller.type != controller && raw.is_object() && raw.contains("controller") &&
      raw["controller"].is_object() && raw["controller"].contains("gains"))
    throw SpecError("/campaign/scenario/controller/gains",
                    "gains for " + scenario.controller.type + ", but /controller is " + controller +
                        " (give that controller's gains, or none for its defaults)");
  if (scenario.controller.type != controller)  // the scenario gave no gains: the controller's defaults
    scenario.controller = default_controller_params(controller_description(controller), scenario.n());
  campaign["scenario"] = scenario_to_json(scenario);
  campaign["controllers"] = json::array({controller});
  campaign["samples"] = train_samples;
  try {
    return campaign_from_json(campaign);
  } catch (const SpecError& e) {
    throw e.under("/campaign");
  }
}

TuneParameter read_parameter(const json& j, const std::string& path, const TuneSpec& spec, const Scenario& scenario) {
  const spec::Object o(j, path, tune_fields().keys("/parameters/*"));
  TuneParameter p;
  p.name = spec::string(o.required("name"), o.path("name"));
  if (!is_gain(spec.controller, p.name)) {
    std::string list;
    for (const std::string& g : gain_names(spec.controller)) list += (list.empty() ? "" : ", ") + g;
    throw SpecError(o.path("name"), "\"" + p.name + "\" is not a gain of " + spec.controller + "; its gains are " + list);
  }
  p.low = spec::number(o.required("low"), o.path("low"));
  p.high = spec::number(o.required("high"), o.path("high"));
  if (!(p.high >= p.low))
    throw SpecError::out_of_range(o.path("high"), "must be >= low = " + number_text(p.low), number_text(p.high));
  if (const json* s = o.find("scale")) {
    p.log = read_log_scale(*s, o.path("scale"));
  } else {
    // The gain's own hint, where a log scale is possible.
    p.log = controller_description(spec.controller).find_gain(p.name)->log_scale && p.low > 0;
  }
  if (p.log && !(p.low > 0))
    throw SpecError::out_of_range(o.path("low"), "must be > 0 for scale \"log\"", number_text(p.low));

  // Both ends must give a valid controller; the valid sets are intervals, so
  // everything between them is valid too.
  for (const char* end : {"low", "high"}) {
    Scenario probe = scenario;
    set_gain(probe.controller, p.name, end[0] == 'l' ? p.low : p.high);
    try {
      validate(probe);
    } catch (const SpecError& e) {
      throw SpecError(o.path(end), e.path() + " " + e.message());
    }
  }

  if (const json* v = o.find("initial")) {
    p.initial = spec::number(*v, o.path("initial"));
    if (!(p.initial >= p.low && p.initial <= p.high))
      throw SpecError::out_of_range(o.path("initial"),
                                    "must be in [low, high] = [" + number_text(p.low) + ", " + number_text(p.high) + "]",
                                    number_text(p.initial));
  } else if (p.low == p.high) {
    p.initial = p.low;  // fixed at that value
  } else {
    p.initial = gain_value(scenario.controller, p.name);
    if (std::isnan(p.initial))
      throw SpecError(o.path("initial"), "required: the scenario's " + p.name + " differs between joints, and the tuned " +
                                             p.name + " is one value for all of them");
    if (!(p.initial >= p.low && p.initial <= p.high))
      throw SpecError(o.path("initial"), "required: the scenario's " + p.name + " = " + number_text(p.initial) +
                                             " is outside [low, high] = [" + number_text(p.low) + ", " + number_text(p.high) + "]");
  }
  return p;
}

TuneConstraint read_constraint(const json& j, const std::string& path, const std::string& controller,
                               const RobotParams& robot) {
  const spec::Object o(j, path, tune_fields().keys("/constraints/*"));
  TuneConstraint c;
  const json* max = o.find("max");
  const json* min = o.find("min");
  if (max && min) throw SpecError(o.path("min"), "give either \"max\" or \"min\", not both");
  if (!max && !min) throw SpecError(o.path("max"), "required: the bound, \"max\" (aggregate <= max) or \"min\"");
  c.upper = max != nullptr;
  c.bound = spec::number(max ? *max : *min, o.path(max ? "max" : "min"));
  // Default: a diverged sample counts as far on the violating side of the bound.
  const double far = 10.0 * std::max(std::abs(c.bound), 1.0);
  c.value = read_metric_aggregate(o, controller, robot, c.upper ? c.bound + far : c.bound - far);
  // Quantiles are searched on their confidence bound instead (objective.hpp).
  c.margin = c.value.aggregate == AggregateKind::quantile ? 0.0 : 0.01 * std::abs(c.bound);
  if (const json* m = o.find("margin")) {
    c.margin = tune_fields().number(*m, o.path("margin"));
  }
  return c;
}

// The tuned parameter that a scenario field belongs to, if any.
const TuneParameter* tuned_gain_at(const TuneSpec& spec, const std::string& path) {
  for (const TuneParameter& p : spec.parameters) {
    const std::string gain = "/controller/gains/" + p.name;
    if (path == gain || path.rfind(gain + "/", 0) == 0) return &p;
  }
  return nullptr;
}

void check_dispersions_keep_gains(const TuneSpec& spec) {
  for (std::size_t k = 0; k < spec.campaign.dispersions.size(); ++k)
    if (const TuneParameter* p = tuned_gain_at(spec, spec.campaign.dispersions[k].path))
      throw SpecError(spec::join("/campaign/dispersions", k) + "/path",
                      "disperses the tuned gain " + p->name + "; a sample would override the tuned value");
}

// The default box: the campaign's continuous dispersions over their ranges.
json default_box(const CampaignSpec& campaign) {
  json box = json::array();
  for (const Dispersion& d : campaign.dispersions) {
    double low = d.low, high = d.high;
    if (d.distribution == Distribution::normal) {
      low = std::max(low, d.mean - 3 * d.std);
      high = std::min(high, d.mean + 3 * d.std);
    } else if (d.distribution != Distribution::uniform && d.distribution != Distribution::loguniform) {
      continue;  // choice, constant: no interval to search
    }
    box.push_back({{"path", d.path}, {"low", low}, {"high", high},
                   {"scale", d.distribution == Distribution::loguniform ? "log" : "linear"}});
  }
  return box;
}

RobustSettings read_robust(const json& doc, const TuneSpec& spec) {
  const DocumentFields& fields = tune_fields();
  const spec::Object o(doc, "/robust", fields.keys("/robust"));
  RobustSettings r;
  if (const json* v = o.find("rounds")) r.rounds = static_cast<int>(fields.integer(*v, "/robust/rounds"));
  if (const json* v = o.find("add_worst")) r.add_worst = static_cast<int>(fields.integer(*v, "/robust/add_worst"));
  if (const json* v = o.find_nullable("stop_below")) r.stop_below = spec::number(*v, "/robust/stop_below");
  const spec::Object f(o.object_or_empty("falsify"), "/robust/falsify", fields.keys("/robust/falsify"));
  if (const json* b = f.find("box")) {
    for (std::size_t k = 0; b->is_array() && k < b->size(); ++k) {
      const json& d = (*b)[k];
      if (!d.is_object() || !d.contains("path") || !d["path"].is_string()) continue;  // box_from_json says what is wrong
      if (const TuneParameter* p = tuned_gain_at(spec, d["path"].get<std::string>()))
        throw SpecError(spec::join("/robust/falsify/box", k) + "/path",
                        "varies the tuned gain " + p->name + "; the worst case is searched over the scenario, not the gains");
    }
    r.box = box_from_json(*b, "/robust/falsify/box", spec.campaign.scenario);
  } else {
    const json box = default_box(spec.campaign);
    if (box.empty())
      throw SpecError("/robust/falsify/box", "required: the campaign has no uniform, loguniform or normal dispersion to "
                                             "take the default box from");
    r.box = box_from_json(box, "/robust/falsify/box", spec.campaign.scenario);
  }
  r.search = read_worst_case_search(f, r.box);
  return r;
}

json robust_to_json(const RobustSettings& r) {
  json falsify = {{"box", box_to_json(r.box)}};
  write_search_settings(r.search, falsify);
  return {{"rounds", r.rounds},
          {"falsify", falsify},
          {"add_worst", r.add_worst},
          {"stop_below", r.stop_below ? json(*r.stop_below) : json(nullptr)}};
}

constexpr const char* kParetoOnlyKeys[] = {"population", "generations", "seed", "reference_point"};
constexpr const char* kNloptOnlyKeys[] = {"local_algorithm", "xtol_abs", "ftol_rel", "gradient_step"};

// The multi-objective keys (spec.objectives set): algorithm, population,
// generations or max_evaluations, max_seconds, seed (or algorithm_seed),
// reference_point; the NLopt-only keys and a robust block are refused.
void read_pareto(const spec::Object& o, TuneSpec& spec) {
  const DocumentFields& fields = tune_fields();
  for (const char* key : kNloptOnlyKeys)
    if (o.find(key))
      throw SpecError(std::string("/") + key, "an NLopt setting: multi-objective tuning (\"objectives\") does not use it");
  if (o.find_nullable("robust"))
    throw SpecError("/robust", "adversarial rounds take one objective; not with \"objectives\"");
  ParetoSettings& p = spec.pareto;
  if (const json* a = o.find("algorithm")) {
    const std::string& name = spec::string(*a, "/algorithm");
    if (!pareto_algorithm_by_name(name, p.algorithm))
      throw SpecError("/algorithm", "unknown multi-objective algorithm \"" + name +
                                        "\"; with \"objectives\" it is one of nsga2, moead, nspso (pagmo2) or random (the baseline)");
  }
  if (const json* v = o.find("population")) p.population = static_cast<int>(fields.integer(*v, "/population"));
  const json* generations = o.find("generations");
  const json* evaluations = o.find("max_evaluations");
  if (generations && evaluations)
    throw SpecError("/max_evaluations", "give \"generations\" or \"max_evaluations\", not both");
  if (generations) p.generations = static_cast<int>(fields.integer(*generations, "/generations"));
  if (evaluations) {
    const long long n = fields.integer(*evaluations, "/max_evaluations");
    if (n < 2LL * p.population)
      throw SpecError::out_of_range("/max_evaluations",
                                    "must be >= 2 * population = " + std::to_string(2LL * p.population) +
                                        " (the initial population and one generation)",
                                    std::to_string(n));
    if (n / p.population - 1 > kMaxGenerations)
      throw SpecError::out_of_range("/max_evaluations",
                                    "must be at most population * (" + std::to_string(kMaxGenerations) +
                                        " + 1) = " + std::to_string(p.population * (kMaxGenerations + 1LL)) +
                                        " (at most " + std::to_string(kMaxGenerations) + " generations)",
                                    std::to_string(n));
    p.generations = static_cast<int>(n / p.population - 1);
    p.budget_pointer = "/max_evaluations";
  }
  if (const json* v = o.find("max_seconds")) p.max_seconds = fields.number(*v, "/max_seconds");
  const json* seed = o.find("seed");
  const json* algorithm_seed = o.find("algorithm_seed");
  if (seed && algorithm_seed) throw SpecError("/algorithm_seed", "give \"seed\" or \"algorithm_seed\", not both");
  if (seed) p.seed = static_cast<std::uint32_t>(fields.integer(*seed, "/seed"));
  if (algorithm_seed) {
    const std::uint64_t s = spec::seed(*algorithm_seed, "/algorithm_seed");
    if (s > 0xffffffffULL)
      throw SpecError::out_of_range("/algorithm_seed", "must be < 2^32 with \"objectives\" (pagmo's seeds)",
                                    std::to_string(s));
    p.seed = static_cast<std::uint32_t>(s);
  }
  if (const json* r = o.find_nullable("reference_point")) {
    const json& list = spec::array(*r, "/reference_point");
    for (std::size_t k = 0; k < list.size(); ++k) p.reference_point.push_back(spec::number(list[k], spec::join("/reference_point", k)));
  }
  int free = 0;
  for (const TuneParameter& q : spec.parameters) free += q.low == q.high ? 0 : 1;
  check_pareto_setup(p, free, static_cast<int>(spec.objectives.size()));
  spec.search.constraints = static_cast<int>(spec.constraints.size());
  spec.search.max_evaluations = p.evaluation_budget();
  spec.search.max_seconds = p.max_seconds;
}

}  // namespace

std::uint64_t validation_seed_for(std::uint64_t campaign_seed) {
  std::uint64_t s = random_bits(campaign_seed, kValidationStream, 0) >> 11;
  if (s == campaign_seed) s ^= 1;
  return s;
}

TuneSpec tune_from_json(const json& doc) {
  const DocumentFields& fields = tune_fields();
  const spec::Object o(doc, "", fields.keys(""));
  o.check_schema_key();
  TuneSpec spec;
  const json& campaign_doc = o.required("campaign");

  // The tuned controller: given, or the campaign scenario's.
  if (const json* c = o.find("controller")) {
    spec.controller = controller_named(*c, "/controller").name;
  } else if (campaign_doc.is_object() && campaign_doc.contains("scenario") && campaign_doc["scenario"].is_object() &&
             campaign_doc["scenario"].contains("controller") && campaign_doc["scenario"]["controller"].is_object() &&
             campaign_doc["scenario"]["controller"].contains("type")) {
    spec.controller = controller_named(campaign_doc["scenario"]["controller"]["type"], "/campaign/scenario/controller/type").name;
  } else {
    spec.controller = default_controller().name;
  }

  if (const json* v = o.find("train_samples")) spec.train_samples = fields.integer(*v, "/train_samples");
  if (const json* v = o.find("validation_samples"))
    spec.validation_samples = fields.integer(*v, "/validation_samples");
  spec.campaign = read_campaign(campaign_doc, spec.controller, spec.train_samples);
  spec.validation_seed = validation_seed_for(spec.campaign.seed);
  if (const json* v = o.find("validation_seed")) {
    spec.validation_seed = spec::seed(*v, "/validation_seed");
    if (spec.validation_seed == spec.campaign.seed)
      throw SpecError("/validation_seed", "must differ from /campaign/seed: the validation samples would be the training samples");
  }

  const Scenario scenario = scenario_from_json(spec.campaign.scenario);
  const json& params = spec::array(o.required("parameters"), "/parameters");
  if (params.empty()) throw SpecError("/parameters", "expected at least one parameter");
  std::set<std::string> seen;
  for (std::size_t k = 0; k < params.size(); ++k) {
    const std::string path = spec::join("/parameters", k);
    TuneParameter p = read_parameter(params[k], path, spec, scenario);
    if (!seen.insert(p.name).second) throw SpecError(path + "/name", "\"" + p.name + "\" is listed twice");
    spec.parameters.push_back(std::move(p));
  }
  check_dispersions_keep_gains(spec);

  const json* objective = o.find("objective");
  const json* objectives = o.find("objectives");
  if (objective && objectives)
    throw SpecError("/objectives", "give either \"objective\" (one, NLopt) or \"objectives\" (2 or 3, pagmo2), not both");
  if (!objective && !objectives)
    throw SpecError("/objective", "required: the minimised aggregate (or \"objectives\": 2 or 3 of them)");
  if (objective) {
    spec.objective = read_metric_aggregate(spec::Object(*objective, "/objective", fields.keys("/objective")),
                                           spec.controller, scenario.robot, 10.0);
  } else {
    const json& list = spec::array(*objectives, "/objectives");
    if (list.size() < static_cast<std::size_t>(kMinObjectives) || list.size() > static_cast<std::size_t>(kMaxObjectives))
      throw SpecError("/objectives", "expected 2 or 3 objectives, got " + std::to_string(list.size()) +
                                         (list.size() == 1 ? " (one objective: give it as \"objective\")" : ""));
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string at = spec::join("/objectives", k);
      spec.objectives.push_back(read_metric_aggregate(spec::Object(list[k], at, fields.keys("/objectives/*")),
                                                      spec.controller, scenario.robot, 10.0));
      for (std::size_t j = 0; j < k; ++j)
        if (metric_aggregate_json(spec.objectives[j]) == metric_aggregate_json(spec.objectives[k]))
          throw SpecError(at, "the same objective as /objectives/" + std::to_string(j));
    }
    spec.objective = spec.objectives[0];
  }
  if (const json* v = o.find("constraints")) {
    if (spec::array(*v, "/constraints").size() > static_cast<std::size_t>(kMaxConstraints))
      throw SpecError("/constraints", "expected at most " + std::to_string(kMaxConstraints) + " constraints, got " +
                                          std::to_string(v->size()));
    for (std::size_t k = 0; k < spec::array(*v, "/constraints").size(); ++k)
      spec.constraints.push_back(read_constraint((*v)[k], spec::join("/constraints", k), spec.controller, scenario.robot));
  }

  if (spec.multi_objective()) {
    read_pareto(o, spec);
    return spec;
  }
  for (const char* key : kParetoOnlyKeys)
    if (o.find(key))
      throw SpecError(std::string("/") + key, "only with \"objectives\" (multi-objective tuning); NLopt does not use it");

  SearchSettings defaults;
  defaults.algorithm = NLOPT_LN_BOBYQA;
  defaults.max_evaluations = 200;
  defaults.xtol_abs = 1e-4;
  defaults.ftol_rel = 0.0;
  spec.search = read_search_settings(o, defaults);
  spec.search.constraints = static_cast<int>(spec.constraints.size());
  for (const TuneConstraint& c : spec.constraints) spec.search.constraint_margins.push_back(c.margin);
  int free = 0;
  for (const TuneParameter& p : spec.parameters) free += p.low == p.high ? 0 : 1;
  check_search_setup(spec.search, free);
  if (const json* r = o.find_nullable("robust")) spec.robust = read_robust(*r, spec);  // null: none (as written)
  return spec;
}

json tune_to_json(const TuneSpec& spec) {
  json campaign = campaign_to_json(spec.campaign);
  for (const auto& [key, why] : tune_owned_campaign_keys()) campaign.erase(key);
  json params = json::array();
  for (const TuneParameter& p : spec.parameters)
    params.push_back({{"name", p.name}, {"low", p.low}, {"high", p.high}, {"scale", p.log ? "log" : "linear"},
                      {"initial", p.initial}});
  json constraints = json::array();
  for (const TuneConstraint& c : spec.constraints) {
    json j = metric_aggregate_json(c.value);
    j[c.upper ? "max" : "min"] = c.bound;
    j["margin"] = c.margin;
    constraints.push_back(std::move(j));
  }
  json out = {
      {"campaign", campaign},
      {"controller", spec.controller},
      {"parameters", params},
      {"constraints", constraints},
      {"train_samples", spec.train_samples},
      {"validation_samples", spec.validation_samples},
      {"validation_seed", spec.validation_seed},
  };
  if (spec.multi_objective()) {
    json objectives = json::array();
    for (const MetricAggregate& m : spec.objectives) objectives.push_back(metric_aggregate_json(m));
    out["objectives"] = objectives;
    out["algorithm"] = to_string(spec.pareto.algorithm);
    out["population"] = spec.pareto.population;
    out["generations"] = spec.pareto.generations;
    out["max_seconds"] = spec.pareto.max_seconds;
    out["seed"] = spec.pareto.seed;
    out["reference_point"] = spec.pareto.reference_point.empty() ? json(nullptr) : json(spec.pareto.reference_point);
    return out;
  }
  out["objective"] = metric_aggregate_json(spec.objective);
  out["robust"] = spec.robust ? robust_to_json(*spec.robust) : json(nullptr);
  write_search_settings(spec.search, out);
  return out;
}

json load_tune_document(const std::string& file) { return read_spec_file(file, "spec file", "/campaign"); }

CampaignSpec validation_campaign(const TuneSpec& spec) {
  CampaignSpec v = spec.campaign;
  v.seed = spec.validation_seed;
  v.samples = spec.validation_samples;
  return v;
}

std::vector<Variable> tune_variables(const TuneSpec& spec) {
  std::vector<Variable> vars;
  for (const TuneParameter& p : spec.parameters) vars.push_back({p.name, p.low, p.high, p.log, p.initial});
  return vars;
}

Scenario scenario_with_gains(const TuneSpec& spec, const std::vector<double>& gains) {
  Scenario s = scenario_from_json(spec.campaign.scenario);
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) set_gain(s.controller, spec.parameters[k].name, gains.at(k));
  validate(s);
  return s;
}

FalsifySpec worst_case_spec(const TuneSpec& spec, const std::vector<double>& gains) {
  if (!spec.robust) throw std::logic_error("worst_case_spec: the tune spec has no robust block");
  FalsifySpec f;
  f.scenario = scenario_to_json(scenario_with_gains(spec, gains));
  f.controller = spec.controller;
  f.box = spec.robust->box;
  f.metric = spec.objective.metric;
  f.divergence_penalty = spec.objective.divergence_penalty;
  f.search = spec.robust->search;
  return f;
}

}  // namespace ftclab
