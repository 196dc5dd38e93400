#include "optimizer/pareto_tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/montecarlo/ranks.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_number.hpp"
#include "core/util/json_text.hpp"
#include "core/util/number_text.hpp"

namespace ftclab {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


// The constraint's searched aggregate from the record's slack.
double constraint_value(const TuneSpec& spec, const ParetoRecord& rec, std::size_t k) {
  const TuneConstraint& c = spec.constraints[k];
  return c.upper ? rec.value.constraints[k] + c.bound : c.bound - rec.value.constraints[k];
}

// Marks the front points whose validation objectives no other front point dominates.
void mark_validation_front(ParetoTuneResult& r) {
  std::vector<std::vector<double>> objectives;
  for (const ParetoTunePoint& p : r.front) objectives.push_back(p.validation.objectives);
  std::vector<bool> kept(objectives.size(), true);
  for (std::size_t i = 0; i < objectives.size(); ++i)
    for (std::size_t k = 0; k < objectives.size() && kept[i]; ++k) {
      if (k == i) continue;
      bool no_worse = true, better = false;
      for (std::size_t j = 0; j < objectives[i].size(); ++j) {
        no_worse = no_worse && objectives[k][j] <= objectives[i][j];
        better = better || objectives[k][j] < objectives[i][j];
      }
      kept[i] = !(no_worse && better);
    }
  r.validation_non_dominated = r.validation_confident = 0;
  for (std::size_t i = 0; i < r.front.size(); ++i) {
    r.front[i].non_dominated_on_validation = kept[i];
    r.validation_non_dominated += kept[i] ? 1 : 0;
    r.validation_confident += r.front[i].validation.feasible_with_confidence() ? 1 : 0;
  }
}

}  // namespace

std::string ParetoTuneResult::brief() const {
  char buf[512];
  const double hv = search.generations.empty() ? 0.0 : search.generations.back().hypervolume;
  int n = std::snprintf(buf, sizeof buf, "%s: %s, %lld simulations in %.1f s; front %zu points, hypervolume %.6g",
                        to_string(spec.pareto.algorithm), search.message.c_str(), simulations, wall_s, front.size(), hv);
  std::string out(buf, static_cast<std::size_t>(n));
  const bool any_feasible = std::any_of(front.begin(), front.end(), [this](const ParetoTunePoint& p) {
    return search.history.at(static_cast<std::size_t>(p.evaluation)).feasible;
  });
  if (!front.empty() && !any_feasible) out += "; NO FEASIBLE POINT on training: the front and the knee are the least infeasible";
  if (validated) {
    // holds_with_confidence is a 95 % bound for a quantile constraint, the point value for the others (docs/optimizer.md).
    n = std::snprintf(buf, sizeof buf, "; on validation %lld non-dominated, %lld keep every constraint "
                                       "(quantiles at their 95%% bound)",
                      validation_non_dominated, validation_confident);
    out.append(buf, static_cast<std::size_t>(n));
  } else {
    out += "; not validated (" + validation_note + ")";
  }
  return out;
}

ParetoTuneResult pareto_tune(const TuneSpec& spec, const TuneOptions& options) {
  if (!spec.multi_objective()) throw std::logic_error("pareto_tune: the spec has one objective");
  const auto start = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  ParetoTuneResult result;
  result.spec = spec;

  const RunOptions run = options.run_options();

  // The training figures of every recorded evaluation, in history order.
  std::vector<BatchFigures> figures;
  const BatchFunction evaluate = [&](const std::vector<std::vector<double>>& points, std::vector<ParetoValue>& values) {
    std::vector<BatchFigures> batch;
    values.clear();
    for (const std::vector<double>& gains : points) {
      BatchFigures f;
      if (!evaluate_gains(spec, spec.campaign, gains, run, f)) return false;
      result.simulations += f.samples;
      ParetoValue v;
      v.objectives = f.objectives;
      // Quantile constraints are searched on their confidence bound (objective.hpp).
      for (std::size_t k = 0; k < spec.constraints.size(); ++k)
        v.constraints.push_back(spec.constraints[k].slack(f.constraints[k].searched));
      v.details = {{"success_rate", f.success_rate}, {"diverged", f.diverged}, {"errors", f.errors}};
      f.objective_values = {};  // per-sample values are not reported for a Pareto tune
      f.success_values = {};
      values.push_back(std::move(v));
      batch.push_back(std::move(f));
    }
    for (BatchFigures& f : batch) figures.push_back(std::move(f));
    return true;
  };
  ParetoControl control;
  control.cancel = options.cancel;
  control.on_record = options.on_pareto_evaluation;
  if (options.ranks) control.agree_stop = [&options](bool stop) { return options.ranks->any(stop); };
  if (options.progress)
    control.progress = [&](const ParetoProgress& p) {
      TuneProgress t;
      t.multi_objective = true;
      t.pareto = p;
      t.search.evaluations = p.evaluations;
      t.search.max_evaluations = p.max_evaluations;
      t.search.elapsed_s = p.elapsed_s;
      t.search.eta_s = p.eta_s;
      t.elapsed_s = elapsed();
      options.progress(t);
    };

  result.search = pareto_search(tune_variables(spec), static_cast<int>(spec.objectives.size()),
                                static_cast<int>(spec.constraints.size()), spec.pareto, evaluate, control);
  if (figures.size() != result.search.history.size())
    throw std::logic_error("pareto_tune: the figures and the history are out of step");
  result.cancelled = result.search.stop == SearchStop::cancelled;
  std::vector<std::vector<double>> front_objectives;
  for (long long e : result.search.front) {
    ParetoTunePoint p;
    p.evaluation = e;
    p.gains = result.search.history[static_cast<std::size_t>(e)].values;
    p.train = figures[static_cast<std::size_t>(e)];
    front_objectives.push_back(p.train.objectives);
    result.front.push_back(std::move(p));
  }
  result.knee = knee_index(front_objectives);

  // Validation: every front point on the same fresh samples.
  if (spec.validation_samples <= 0) {
    result.validation_note = "validation_samples is 0";
  } else if (result.cancelled) {
    result.validation_note = "cancelled during the search";
  } else if (result.front.empty()) {
    result.validation_note = "nothing was evaluated";
  } else {
    const CampaignSpec vc = validation_campaign(spec);
    result.validation_duplicates = duplicate_samples(spec.campaign, vc);
    RunOptions vrun = run;
    bool complete = true;
    for (std::size_t i = 0; i < result.front.size() && complete; ++i) {
      ParetoTunePoint& p = result.front[i];
      if (options.progress) {
        const std::string which = "front point " + std::to_string(i + 1) + "/" + std::to_string(result.front.size());
        vrun.progress = [&, which](const CampaignProgress& cp) {
          TuneProgress t;
          t.phase = TuneProgress::Phase::validation;
          t.multi_objective = true;
          t.validating = which;
          t.samples_done = cp.samples_done;
          t.samples_total = cp.samples_total;
          t.elapsed_s = elapsed();
          options.progress(t);
        };
      }
      complete = evaluate_gains(spec, vc, p.gains, vrun, p.validation, {}, /*intervals=*/true);
      if (!complete) break;
      p.validation.objective_values = {};  // not reported: a front of P points would keep P x samples of them
      p.validation.success_values = {};
      p.has_validation = true;
      result.simulations += p.validation.samples;
    }
    if (!complete) {
      result.cancelled = true;
      for (ParetoTunePoint& p : result.front) p.has_validation = false;
      result.validation_note = "cancelled during the validation";
    } else {
      result.validated = true;
      mark_validation_front(result);
    }
  }
  result.wall_s = elapsed();
  return result;
}

json pareto_tune_result_json(const ParetoTuneResult& r) {
  const TuneSpec& spec = r.spec;
  json front = json::array();
  for (std::size_t i = 0; i < r.front.size(); ++i) {
    const ParetoTunePoint& p = r.front[i];
    const ParetoRecord& rec = r.search.history.at(static_cast<std::size_t>(p.evaluation));
    front.push_back({{"evaluation", p.evaluation},
                     {"generation", rec.generation},
                     {"gains", gains_json(spec, p.gains)},
                     {"train", batch_figures_json(spec, p.train, false)},
                     {"validation", p.has_validation ? batch_figures_json(spec, p.validation, true) : json(nullptr)},
                     {"non_dominated_on_validation", p.has_validation ? json(p.non_dominated_on_validation) : json(nullptr)},
                     {"knee", static_cast<long long>(i) == r.knee}});
  }
  json knee = nullptr;
  if (r.knee >= 0) {
    const ParetoTunePoint& k = r.front.at(static_cast<std::size_t>(r.knee));
    knee = {{"index", r.knee}, {"evaluation", k.evaluation}, {"gains", gains_json(spec, k.gains)},
            {"rule", knee_rule()}, {"on", "train"}};
  }
  json generations = json::array();
  for (const ParetoGeneration& g : r.search.generations)
    generations.push_back({{"generation", g.generation},
                           {"evaluations", g.evaluations},
                           {"hypervolume", g.hypervolume},
                           {"front_size", g.front_size},
                           {"feasible", g.feasible}});
  json history = json::array();
  for (const ParetoRecord& rec : r.search.history) {
    json objectives = json::array(), constraints = json::array();
    for (double v : rec.value.objectives) objectives.push_back(finite_or_null(v));
    for (std::size_t k = 0; k < spec.constraints.size(); ++k) constraints.push_back(finite_or_null(constraint_value(spec, rec, k)));
    history.push_back({{"evaluation", rec.evaluation},
                       {"generation", rec.generation},
                       {"gains", gains_json(spec, rec.values)},
                       {"objectives", objectives},
                       {"constraints", constraints},
                       {"feasible", rec.feasible},
                       {"violation", rec.violation},
                       {"success_rate", rec.value.details.value("success_rate", kNaN)},
                       {"diverged", rec.value.details.value("diverged", 0LL)},
                       {"errors", rec.value.details.value("errors", 0LL)},
                       {"seconds", rec.seconds}});
  }
  return {
      {"spec", tune_to_json(spec)},
      {"controller", spec.controller},
      {"algorithm", to_string(spec.pareto.algorithm)},
      {"pareto", front},
      {"knee", knee},
      {"hypervolume",
       {{"reference_point", r.search.reference_point.empty() ? json(nullptr) : json(r.search.reference_point)},
        {"reference", r.search.reference_given ? "given" : "derived"},
        {"reference_rule", r.search.reference_given ? std::string("the spec's reference_point") : reference_rule()},
        {"points", "the feasible points of each complete population"},
        {"final", r.search.generations.empty() ? json(nullptr) : json(r.search.generations.back().hypervolume)},
        {"per_generation", generations}}},
      {"validation",
       {{"samples", spec.validation_samples},
        {"seed", spec.validation_seed},
        {"duplicates_of_training", r.validation_duplicates},
        {"done", r.validated},
        {"note", r.validation_note},
        {"front_points", r.front.size()},
        {"non_dominated", r.validated ? json(r.validation_non_dominated) : json(nullptr)},
        {"feasible_with_confidence", r.validated ? json(r.validation_confident) : json(nullptr)}}},
      {"termination",
       {{"reason", to_string(r.search.stop)}, {"message", r.search.message}, {"cancelled", r.cancelled}}},
      {"evaluations", r.search.evaluations()},
      {"generations", r.search.generations.empty() ? 0 : r.search.generations.back().generation},
      {"simulations", r.simulations},
      {"wall_s", r.wall_s},
      {"history", history},
  };
}

std::string pareto_history_header(const TuneSpec& spec, bool gains) {
  std::string out = "evaluation,generation";
  if (gains)
    for (const TuneParameter& p : spec.parameters) out += "," + p.name;
  for (std::size_t k = 0; k < spec.objectives.size(); ++k)
    out += ",objective" + std::to_string(k) + "_" + spec.objectives[k].metric;
  for (std::size_t k = 0; k < spec.constraints.size(); ++k)
    out += ",constraint" + std::to_string(k) + "_" + spec.constraints[k].value.metric;
  out += ",success_rate,feasible,violation,seconds\n";
  return out;
}

std::string pareto_history_row(const TuneSpec& spec, const ParetoRecord& rec, bool gains) {
  std::string out = std::to_string(rec.evaluation) + "," + std::to_string(rec.generation);
  if (gains)
    for (double v : rec.values) out += "," + csv_cell(v);
  for (double v : rec.value.objectives) out += "," + csv_cell(v);
  for (std::size_t k = 0; k < spec.constraints.size(); ++k) out += "," + csv_cell(constraint_value(spec, rec, k));
  out += "," + csv_cell(rec.value.details.value("success_rate", kNaN));
  out += rec.feasible ? ",true" : ",false";
  out += "," + csv_cell(rec.violation);
  out += "," + csv_cell(rec.seconds);
  return out + '\n';
}

std::string pareto_history_csv(const ParetoTuneResult& r) {
  std::string out = pareto_history_header(r.spec);
  for (const ParetoRecord& rec : r.search.history) out += pareto_history_row(r.spec, rec);
  return out;
}

json pareto_knee_scenario_json(const ParetoTuneResult& r) {
  if (r.knee < 0) throw std::logic_error("pareto_knee_scenario_json: no front");
  return scenario_to_json(scenario_with_gains(r.spec, r.front.at(static_cast<std::size_t>(r.knee)).gains));
}

json write_pareto_tune_outputs(const std::string& dir, const ParetoTuneResult& r) {
  const json doc = pareto_tune_result_json(r);
  write_file_atomic(dir + "/history.csv", pareto_history_csv(r));
  write_file_atomic(dir + "/result.json", json_text(doc, 2) + "\n");
  return doc;
}

}  // namespace ftclab
