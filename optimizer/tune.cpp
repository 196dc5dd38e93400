#include "optimizer/tune.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlopt.hpp>

#include "core/montecarlo/campaign_fields.hpp"
#include "core/montecarlo/ranks.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_number.hpp"
#include "core/util/json_text.hpp"
#include "core/util/number_text.hpp"
#include "optimizer/nlopt_names.hpp"

namespace ftclab {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


json point_json(const TuneResult& r, const TunePoint& p) {
  return {{"evaluation", p.evaluation >= 0 ? json(p.evaluation) : json(nullptr)},
          {"gains", gains_json(r.spec, p.gains)},
          {"train", p.has_train ? batch_figures_json(r.spec, p.train) : json(nullptr)},
          {"validation", p.has_validation ? batch_figures_json(r.spec, p.validation) : json(nullptr)}};
}

double relative_improvement(double initial, double best) {
  if (initial == best) return 0.0;
  if (initial == 0.0) return kNaN;
  return (initial - best) / std::abs(initial);
}

PairedDifference paired(const std::vector<double>& initial, const std::vector<double>& best) {
  PairedDifference p;
  p.samples = static_cast<long long>(initial.size());
  std::vector<double> d(initial.size());
  long long better = 0, worse = 0;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    d[i] = best[i] - initial[i];
    better += d[i] < 0 ? 1 : 0;
    worse += d[i] > 0 ? 1 : 0;
  }
  p.difference = mean_with_interval(d);
  if (p.samples > 0) {
    const auto n = static_cast<double>(p.samples);
    p.best_better = static_cast<double>(better) / n;
    p.initial_better = static_cast<double>(worse) / n;
    p.tie = static_cast<double>(p.samples - better - worse) / n;
  }
  return p;
}


// The constraint's aggregate from the record's slack.
double constraint_value(const TuneSpec& spec, const SearchRecord& rec, std::size_t k) {
  const TuneConstraint& c = spec.constraints[k];
  return c.upper ? rec.value.constraints[k] + c.bound : c.bound - rec.value.constraints[k];
}

json box_point_json(const TuneSpec& spec, const std::vector<double>& point) {
  json j = json::object();
  for (std::size_t k = 0; k < spec.robust->box.size(); ++k) j[spec.robust->box[k].path] = point.at(k);
  return j;
}

json robust_json(const TuneResult& r) {
  if (!r.spec.robust) return nullptr;
  json rounds = json::array();
  for (const RobustRound& round : r.rounds) {
    json added = json::array();
    for (const std::vector<double>& p : round.added) added.push_back(box_point_json(r.spec, p));
    rounds.push_back({{"round", round.round},
                      {"train_cases", round.train_cases},
                      {"evaluations", round.evaluations},
                      {"gains", gains_json(r.spec, round.gains)},
                      {"train_objective", finite_or_null(round.train_objective)},
                      {"worst_found", round.worst.found ? json(round.worst.value) : json(nullptr)},
                      {"worst_case", round.worst.found ? box_point_json(r.spec, round.worst.values) : json(nullptr)},
                      {"worst_case_evaluations", round.worst_case_evaluations},
                      {"added", added}});
  }
  // What the final gains leave: the last round's search, when it ran to its
  // end on them (a cancel may stop a round before its search, or the search).
  const bool left = !r.rounds.empty() && r.rounds.back().searched && r.rounds.back().worst.found &&
                    r.rounds.back().gains == r.best.gains;
  return {{"rounds", rounds},
          {"stop", r.robust_stop},
          {"metric", r.spec.objective.metric},
          {"worst_left", left ? json({{"value", r.rounds.back().worst.value},
                                      {"case", box_point_json(r.spec, r.rounds.back().worst.values)}})
                              : json(nullptr)},
          {"worst_case_simulations", r.worst_case_simulations}};
}

}  // namespace

double TuneResult::validation_improvement() const {
  if (!validated) return kNaN;
  return relative_improvement(initial.validation.objective, best.validation.objective);
}

double TuneResult::train_improvement() const {
  if (!initial.has_train || !best.has_train) return kNaN;
  if (best.train.samples != initial.train.samples) return kNaN;  // fixed cases joined: another training set
  return relative_improvement(initial.train.objective, best.train.objective);
}

bool TuneResult::improvement_significant() const {
  return validated && paired.samples >= 2 && paired.difference.ci95.hi < 0;
}

bool TuneResult::improved_on_validation() const {
  return validated && best.validation.objective < initial.validation.objective && improvement_significant() &&
         best.validation.feasible_with_confidence();
}

std::string TuneResult::validation_verdict() const {
  if (!validated) return "not validated";
  if (improved_on_validation()) return number_text(std::round(validation_improvement() * 1000) / 10) + "% better";
  if (!(best.validation.objective < initial.validation.objective)) return "no improvement";
  if (!best.validation.feasible()) return "lower, but a constraint is violated on validation";
  if (!best.validation.feasible_with_confidence())
    return "lower, but a constraint does not hold with 95% confidence on validation";
  return "lower, but the paired 95% interval of the difference does not exclude 0";
}

std::string TuneResult::brief() const {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, "%s: %lld evaluations, %lld simulations in %.1f s", to_string(search.stop),
                              search.evaluations(), simulations, wall_s);
  std::string out(buf, static_cast<std::size_t>(n));
  if (!rounds.empty() && rounds.back().searched && rounds.back().worst.found) {
    std::snprintf(buf, sizeof buf, "; %zu round%s (%s), worst %s left %.6g", rounds.size(), rounds.size() == 1 ? "" : "s",
                  robust_stop.c_str(), spec.objective.metric.c_str(), rounds.back().worst.value);
    out += buf;
  }
  const char* agg = to_string(spec.objective.aggregate);
  if (validated) {
    const std::string verdict = validation_verdict();
    std::snprintf(buf, sizeof buf, "; validation %s %s %.6g -> %.6g (%s), success %.1f%% -> %.1f%%", agg,
                  spec.objective.metric.c_str(), initial.validation.objective, best.validation.objective, verdict.c_str(),
                  100 * initial.validation.success_rate, 100 * best.validation.success_rate);
    out += buf;
  } else if (initial.has_train && best.has_train && initial.train.samples == best.train.samples) {
    std::snprintf(buf, sizeof buf, "; train %s %s %.6g -> %.6g; not validated (%s)", agg, spec.objective.metric.c_str(),
                  initial.train.objective, best.train.objective, validation_note.c_str());
    out += buf;
  }
  return out;
}

RunOptions TuneOptions::run_options() const {
  RunOptions run;
  run.threads = threads;
  run.cancel = cancel;
  run.simulator = simulator;
  run.count_runs = count_runs;
  run.ranks = ranks;
  return run;
}

TuneResult tune(const TuneSpec& spec, const TuneOptions& options) {
  const auto start = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  TuneResult result;
  result.spec = spec;

  const RunOptions run = options.run_options();

  // The figures of every recorded evaluation, in history order.
  std::vector<BatchFigures> figures;
  std::vector<std::vector<double>> fixed_cases;  // robust: box points in the training set
  int round = 0;
  long long offset = 0;  // evaluations of the earlier rounds
  const PointFunction objective = [&](const std::vector<double>& gains) {
    BatchFigures f;
    if (!evaluate_gains(spec, spec.campaign, gains, run, f, fixed_cases)) throw nlopt::forced_stop();
    result.simulations += f.samples;
    PointValue v;
    v.objective = f.objective;
    // Quantile constraints are searched on their confidence bound (objective.hpp).
    for (std::size_t k = 0; k < spec.constraints.size(); ++k)
      v.constraints.push_back(spec.constraints[k].slack(f.constraints[k].searched));
    v.details = {{"success_rate", f.success_rate}, {"diverged", f.diverged}, {"errors", f.errors}};
    if (spec.robust) v.details["round"] = round;
    f.objective_values = {};  // the per-sample values are kept for the validation runs only
    f.success_values = {};
    figures.push_back(std::move(f));
    return v;
  };
  SearchControl control;
  control.cancel = options.cancel;
  if (options.on_evaluation)
    control.on_record = [&](const SearchRecord& rec) {
      SearchRecord numbered = rec;
      numbered.evaluation += offset;
      options.on_evaluation(numbered);
    };
  const auto agree = [&options](bool stop) { return options.ranks->any(stop); };
  if (options.ranks) control.agree_stop = agree;
  if (options.progress)
    control.progress = [&](const SearchProgress& p) {
      TuneProgress t;
      t.search = p;
      t.search.evaluations += offset;
      t.search.max_evaluations = spec.evaluation_budget();
      t.round = round;
      t.elapsed_s = elapsed();
      options.progress(t);
    };

  std::vector<Variable> variables = tune_variables(spec);
  for (;; ++round) {
    SearchResult s = minimize_box(variables, spec.search, objective, control);
    for (SearchRecord& rec : s.history) {
      rec.evaluation += offset;
      result.search.history.push_back(std::move(rec));
    }
    result.search.best = s.best >= 0 ? offset + s.best : result.search.best;
    result.search.stop = s.stop;
    result.search.nlopt_code = s.nlopt_code;
    result.search.message = s.message;
    result.search.wall_s += s.wall_s;
    const long long evaluations = s.evaluations();
    offset += evaluations;
    if (s.stop == SearchStop::cancelled) result.cancelled = true;
    if (!spec.robust) break;
    if (result.search.best < 0 || result.cancelled) {
      result.robust_stop = "cancelled";
      break;
    }

    // The worst case the round's best gains leave.
    RobustRound r;
    r.round = round;
    r.train_cases = spec.train_samples + static_cast<long long>(fixed_cases.size());
    r.evaluations = evaluations;
    r.gains = result.search.best_record().values;
    r.train_objective = figures[static_cast<std::size_t>(result.search.best)].objective;
    FalsifyOptions w;
    w.cancel = options.cancel;
    w.simulator = options.simulator;
    w.count_runs = options.count_runs;
    if (options.ranks) w.agree_stop = agree;
    if (options.progress)
      w.progress = [&](const SearchProgress& p) {
        TuneProgress t;
        t.phase = TuneProgress::Phase::worst_case;
        t.search = p;
        t.round = round;
        t.elapsed_s = elapsed();
        options.progress(t);
      };
    const FalsifyResult worst = search_worst_case(worst_case_spec(spec, r.gains), w);
    r.worst_case_evaluations = worst.search.evaluations();
    result.worst_case_simulations += r.worst_case_evaluations;
    result.simulations += r.worst_case_evaluations;
    r.worst = worst.worst;
    r.searched = !worst.cancelled;
    const bool last = round == spec.robust->rounds;
    if (worst.cancelled) result.robust_stop = "cancelled";
    else if (!worst.worst.found) result.robust_stop = "no_case_found";
    else if (spec.robust->stop_below && worst.worst.value < *spec.robust->stop_below) result.robust_stop = "stop_below";
    else if (last) result.robust_stop = "rounds";
    else {
      for (const FalsifyCase& c : worst_cases(worst, spec.robust->add_worst, fixed_cases)) {
        r.added.push_back(c.values);
        fixed_cases.push_back(c.values);
      }
      if (r.added.empty()) result.robust_stop = "no_new_case";  // every case found is in the training set already
    }
    result.rounds.push_back(std::move(r));
    if (worst.cancelled) result.cancelled = true;
    if (!result.robust_stop.empty()) break;
    // The next round starts from this round's best gains.
    for (std::size_t k = 0; k < variables.size(); ++k) variables[k].initial = result.rounds.back().gains[k];
  }
  if (figures.size() != result.search.history.size())
    throw std::logic_error("tune: the figures and the history are out of step");

  for (const TuneParameter& p : spec.parameters) result.initial.gains.push_back(p.initial);
  result.best.gains = result.initial.gains;
  if (!result.search.history.empty()) {
    result.initial.evaluation = 0;
    result.initial.has_train = true;
    result.initial.train = figures[0];
    const auto b = static_cast<std::size_t>(result.search.best);
    result.best.evaluation = result.search.best;
    result.best.gains = result.search.history[b].values;
    result.best.has_train = true;
    result.best.train = figures[b];
  }

  // Validation: both points on the same fresh samples (paired).
  if (spec.validation_samples <= 0) {
    result.validation_note = "validation_samples is 0";
  } else if (result.cancelled) {
    result.validation_note = "cancelled during the search";
  } else if (result.search.history.empty()) {
    result.validation_note = "nothing was evaluated";
  } else {
    const CampaignSpec vc = validation_campaign(spec);
    result.validation_duplicates = duplicate_samples(spec.campaign, vc);
    RunOptions vrun = run;
    bool complete = true;
    for (TunePoint* p : {&result.initial, &result.best}) {
      const char* which = p == &result.initial ? "initial" : "best";
      if (p == &result.best && result.best.evaluation == result.initial.evaluation) {
        result.best.validation = result.initial.validation;  // the same gains: the same figures
        result.best.has_validation = complete;
        break;
      }
      if (options.progress)
        vrun.progress = [&](const CampaignProgress& cp) {
          TuneProgress t;
          t.phase = TuneProgress::Phase::validation;
          t.validating = which;
          t.samples_done = cp.samples_done;
          t.samples_total = cp.samples_total;
          t.elapsed_s = elapsed();
          options.progress(t);
        };
      complete = evaluate_gains(spec, vc, p->gains, vrun, p->validation);
      if (!complete) break;
      p->has_validation = true;
      result.simulations += p->validation.samples;
    }
    if (!complete) {
      result.cancelled = true;
      result.initial.has_validation = result.best.has_validation = false;
      result.validation_note = "cancelled during the validation";
    } else {
      result.validated = true;
      result.paired = paired(result.initial.validation.objective_values, result.best.validation.objective_values);
    }
  }
  result.wall_s = elapsed();
  return result;
}

json tune_result_json(const TuneResult& r) {
  const TuneSpec& spec = r.spec;
  json improvement = {
      {"validation", finite_or_null(r.validation_improvement())},
      {"train", finite_or_null(r.train_improvement())},
      {"improved_on_validation", r.improved_on_validation()},
      {"significant", r.improvement_significant()},
      {"verdict", r.validation_verdict()},
  };
  if (r.validated) {
    const PairedDifference& p = r.paired;
    improvement["paired"] = {
        {"samples", p.samples},
        {"mean_difference", finite_or_null(p.difference.mean)},
        {"ci95", {finite_or_null(p.difference.ci95.lo), finite_or_null(p.difference.ci95.hi)}},
        {"best_better", p.best_better},
        {"initial_better", p.initial_better},
        {"tie", p.tie},
    };
  } else {
    improvement["paired"] = nullptr;
  }
  json history = json::array();
  for (const SearchRecord& rec : r.search.history) {
    json constraints = json::array();
    for (std::size_t k = 0; k < spec.constraints.size(); ++k) constraints.push_back(finite_or_null(constraint_value(spec, rec, k)));
    history.push_back({{"evaluation", rec.evaluation},
                       {"round", rec.value.details.value("round", 0)},
                       {"gains", gains_json(spec, rec.values)},
                       {"objective", finite_or_null(rec.value.objective)},
                       {"constraints", constraints},
                       {"feasible", rec.feasible},
                       {"success_rate", rec.value.details.value("success_rate", kNaN)},
                       {"diverged", rec.value.details.value("diverged", 0LL)},
                       {"errors", rec.value.details.value("errors", 0LL)},
                       {"gradient_probe", rec.gradient_probe},
                       {"seconds", rec.seconds}});
  }
  return {
      {"spec", tune_to_json(spec)},
      {"controller", spec.controller},
      {"initial", point_json(r, r.initial)},
      {"best", point_json(r, r.best)},
      {"improvement", improvement},
      {"validation",
       {{"samples", spec.validation_samples},
        {"seed", spec.validation_seed},
        {"duplicates_of_training", r.validation_duplicates},
        {"done", r.validated},
        {"note", r.validation_note}}},
      {"termination",
       {{"reason", to_string(r.search.stop)},
        {"message", r.search.message},
        {"nlopt_result", nlopt_result_name(r.search.nlopt_code)},
        {"cancelled", r.cancelled}}},
      {"robust", robust_json(r)},
      {"evaluations", r.search.evaluations()},
      {"simulations", r.simulations},
      {"wall_s", r.wall_s},
      {"history", history},
  };
}

std::string tune_history_header(const TuneSpec& spec) {
  std::string out = spec.robust ? "evaluation,round" : "evaluation";
  for (const TuneParameter& p : spec.parameters) {
    out += ',';
    out += p.name;
  }
  out += ",objective";
  for (std::size_t k = 0; k < spec.constraints.size(); ++k) {
    out += ",constraint";
    out += std::to_string(k);
    out += '_';
    out += spec.constraints[k].value.metric;
  }
  out += ",success_rate,feasible,gradient_probe,seconds\n";
  return out;
}

std::string tune_history_row(const TuneSpec& spec, const SearchRecord& rec) {
  std::string out = std::to_string(rec.evaluation);
  const auto field = [&out](const std::string& text) {
    out += ',';
    out += text;
  };
  if (spec.robust) field(std::to_string(rec.value.details.value("round", 0)));
  for (double v : rec.values) field(csv_cell(v));
  field(csv_cell(rec.value.objective));
  for (std::size_t k = 0; k < spec.constraints.size(); ++k) field(csv_cell(constraint_value(spec, rec, k)));
  field(csv_cell(rec.value.details.value("success_rate", kNaN)));
  field(rec.feasible ? "true" : "false");
  field(rec.gradient_probe ? "true" : "false");
  field(csv_cell(rec.seconds));
  return out + '\n';
}

std::string tune_history_csv(const TuneResult& r) {
  std::string out = tune_history_header(r.spec);
  for (const SearchRecord& rec : r.search.history) out += tune_history_row(r.spec, rec);
  return out;
}

json tuned_scenario_json(const TuneResult& r) { return scenario_to_json(scenario_with_gains(r.spec, r.best.gains)); }

json tuned_contender_json(const TuneResult& r) {
  const Scenario tuned = scenario_with_gains(r.spec, r.best.gains);
  // A name the campaign reader takes, however long the controller's own.
  const std::string suffix = "_tuned";
  const std::string name = r.spec.controller.substr(0, kMaxContenderNameLength - suffix.size()) + suffix;
  return contender_to_json({name, r.spec.controller, tuned.controller});
}

json write_tune_outputs(const std::string& dir, const TuneResult& r) {
  const json doc = tune_result_json(r);
  write_file_atomic(dir + "/history.csv", tune_history_csv(r));
  write_file_atomic(dir + "/result.json", json_text(doc, 2) + "\n");
  return doc;
}

}  // namespace ftclab
