#include "optimizer/falsify.hpp"
#include "core/util/json_text.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/montecarlo/dispersion.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/number_text.hpp"
#include "optimizer/aggregate.hpp"
#include "optimizer/nlopt_names.hpp"

namespace ftclab {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();

MetricAggregate metric_of(const FalsifySpec& spec) {
  MetricAggregate m;
  m.metric = spec.metric;
  m.aggregate = AggregateKind::max;
  m.divergence_penalty = spec.divergence_penalty;
  return m;
}

json values_json(const FalsifySpec& spec, const std::vector<double>& values) {
  json j = json::object();
  for (std::size_t k = 0; k < spec.box.size() && k < values.size(); ++k) j[spec.box[k].path] = values[k];
  return j;
}

json case_json(const FalsifySpec& spec, const FalsifyCase& c) {
  if (!c.found) return {{"found", false}};
  return {{"found", true},
          {"index", c.index},
          {"values", values_json(spec, c.values)},
          {"value", c.value},
          {"metrics", metrics_to_json(c.metrics)}};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}


}  // namespace

std::string FalsifyResult::brief() const {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, "%s: %lld evaluations in %.1f s; worst %s %.6g (search)", to_string(search.stop),
                              search.evaluations(), wall_s, spec.metric.c_str(), worst.found ? worst.value : NAN);
  std::string out(buf, static_cast<std::size_t>(n));
  if (random_done && random_worst.found) {
    std::snprintf(buf, sizeof buf, " vs %.6g (random sampling, %lld samples): %s", random_worst.value, random_samples,
                  search_beat_sampling() ? "the search found a worse case" : "the search did not beat sampling");
    out += buf;
  }
  return out;
}

FalsifyResult search_worst_case(const FalsifySpec& spec, const FalsifyOptions& options) {
  const auto start = Clock::now();
  FalsifyResult result;
  result.spec = spec;
  const MetricAggregate metric = metric_of(spec);
  const Simulator sim = options.simulator ? options.simulator : Simulator(
                                                                    [](const Scenario& s, const SimOptions& o) { return simulate(s, o); });

  std::vector<Metrics> metrics;  // per recorded evaluation
  const PointFunction evaluate = [&](const std::vector<double>& values) {
    PointValue v;
    Metrics m;
    std::string error;
    try {
      SimOptions run;
      run.cancel = options.cancel;  // a cancel request also ends the simulation in flight
      const SimResult r = sim(falsify_scenario(spec, values), run);
      if (options.count_runs) options.count_runs(1);
      if (r.interrupted) error = "cancelled before this simulation finished";
      m = r.metrics;
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (!error.empty()) {
      v.objective = kInf;  // no value here: never the worst case (DIRECT's convention for hidden constraints)
      v.details = {{"value", nullptr}, {"diverged", false}, {"error", error}};
    } else {
      const double value = penalised_value(metric, RunRecord{m, ""});
      v.objective = -value;
      v.details = {{"value", value}, {"diverged", m.diverged}, {"error", ""}};
    }
    metrics.push_back(m);
    return v;
  };
  SearchControl control;
  control.cancel = options.cancel;
  control.on_record = options.on_evaluation;
  control.agree_stop = options.agree_stop;
  if (options.progress)
    control.progress = [&](SearchProgress p) {
      p.best_objective = -p.best_objective;  // the worst metric value so far
      options.progress(p);
    };
  result.search = minimize_box(falsify_variables(spec), spec.search, evaluate, control);
  result.cancelled = result.search.stop == SearchStop::cancelled;

  const auto case_of = [&](long long k) {
    FalsifyCase c;
    const SearchRecord& rec = result.search.history.at(static_cast<std::size_t>(k));
    c.found = std::isfinite(rec.value.objective);
    c.index = k;
    c.values = rec.values;
    c.value = -rec.value.objective;
    c.metrics = metrics.at(static_cast<std::size_t>(k));
    return c;
  };
  if (!result.search.history.empty()) {
    result.nominal = case_of(0);
    result.worst = case_of(result.search.best);
  }

  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

std::vector<FalsifyCase> worst_cases(const FalsifyResult& search, int k, const std::vector<std::vector<double>>& taken) {
  const std::vector<Variable> vars = falsify_variables(search.spec);
  const auto distinct = [&vars](const std::vector<double>& a, const std::vector<double>& b) {
    for (std::size_t d = 0; d < vars.size(); ++d)
      if (std::abs(to_unit(vars[d], a[d]) - to_unit(vars[d], b[d])) >= kDistinctCases) return true;
    return false;
  };
  std::vector<long long> order;
  for (long long i = 0; i < search.search.evaluations(); ++i)
    if (std::isfinite(search.search.history[static_cast<std::size_t>(i)].value.objective)) order.push_back(i);
  // Worst first (the lowest search objective); ties: the earlier evaluation.
  std::stable_sort(order.begin(), order.end(), [&search](long long a, long long b) {
    return search.search.history[static_cast<std::size_t>(a)].value.objective <
           search.search.history[static_cast<std::size_t>(b)].value.objective;
  });
  std::vector<FalsifyCase> out;
  std::vector<std::vector<double>> picked = taken;
  for (long long i : order) {
    if (static_cast<int>(out.size()) >= k) break;
    const SearchRecord& rec = search.search.history[static_cast<std::size_t>(i)];
    if (!std::all_of(picked.begin(), picked.end(), [&](const std::vector<double>& p) { return distinct(p, rec.values); }))
      continue;
    FalsifyCase c;
    c.found = true;
    c.index = i;
    c.values = rec.values;
    c.value = -rec.value.objective;
    out.push_back(std::move(c));
    picked.push_back(rec.values);
  }
  return out;
}

FalsifyResult falsify(const FalsifySpec& spec, const FalsifyOptions& options) {
  const auto start = Clock::now();
  FalsifyResult result = search_worst_case(spec, options);
  const MetricAggregate metric = metric_of(spec);
  const Simulator sim = options.simulator ? options.simulator : Simulator(
                                                                    [](const Scenario& s, const SimOptions& o) { return simulate(s, o); });

  // The baseline: as many random points as the search evaluated.
  result.random_samples = result.search.evaluations();
  if (!result.cancelled && result.random_samples > 0) {
    const CampaignSpec campaign = random_baseline_campaign(spec, result.random_samples);
    RunOptions run;
    run.threads = options.threads > 0 ? options.threads : spec.threads;
    run.cancel = options.cancel;
    run.simulator = options.simulator;
    run.count_runs = options.count_runs;
    const CampaignResult r = run_campaign(campaign, run);
    if (r.partial()) {
      result.cancelled = true;
    } else {
      result.random_done = true;
      for (const SampleOutcome& s : r.samples) {
        const RunRecord& rec = s.runs.at(0);
        if (!rec.ok()) {
          ++result.random_errors;
          continue;
        }
        const double value = penalised_value(metric, rec);
        if (!result.random_worst.found || value > result.random_worst.value) {
          result.random_worst.found = true;
          result.random_worst.index = s.index;
          result.random_worst.value = value;
          result.random_worst.metrics = rec.metrics;
          result.random_worst.values.clear();
          for (std::size_t d = 0; d < campaign.dispersions.size(); ++d)
            result.random_worst.values.push_back(draw_number(campaign.dispersions[d], s.codes[d]));
        }
      }
    }
  }

  if (result.worst.found) {
    const Scenario s = falsify_scenario(spec, result.worst.values);
    result.worst_scenario = scenario_to_json(s);
    SimOptions traced;
    traced.record_trace = true;
    result.worst_run = sim(s, traced);
    if (options.count_runs) options.count_runs(1);
    const double again = penalised_value(metric, RunRecord{result.worst_run.metrics, ""});
    result.replay_matches = again == result.worst.value;
  }
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

json falsify_result_json(const FalsifyResult& r) {
  const FalsifySpec& spec = r.spec;
  json history = json::array();
  for (const SearchRecord& rec : r.search.history)
    history.push_back({{"evaluation", rec.evaluation},
                       {"values", values_json(spec, rec.values)},
                       {"value", rec.value.details.value("value", json(nullptr))},
                       {"diverged", rec.value.details.value("diverged", false)},
                       {"error", rec.value.details.value("error", std::string())},
                       {"seconds", rec.seconds}});
  const bool compared = r.worst.found && r.random_done && r.random_worst.found;
  return {
      {"spec", falsify_to_json(spec)},
      {"controller", spec.controller},
      {"metric", spec.metric},
      {"worst", case_json(spec, r.worst)},
      {"nominal", case_json(spec, r.nominal)},
      {"random_sampling",
       {{"samples", r.random_samples},
        {"seed", spec.random_seed},
        {"done", r.random_done},
        {"errors", r.random_errors},
        {"worst", case_json(spec, r.random_worst)}}},
      {"search_beat_sampling", r.search_beat_sampling()},
      {"margin", compared ? json(r.worst.value - r.random_worst.value) : json(nullptr)},
      {"replay_matches", r.replay_matches},
      {"files",
       {{"trace", r.worst.found ? json("worst_trace.csv") : json(nullptr)},
        {"scenario", r.worst.found ? json("worst_scenario.json") : json(nullptr)}}},
      {"termination",
       {{"reason", to_string(r.search.stop)},
        {"message", r.search.message},
        {"nlopt_result", nlopt_result_name(r.search.nlopt_code)},
        {"cancelled", r.cancelled}}},
      {"evaluations", r.search.evaluations()},
      {"wall_s", r.wall_s},
      {"history", history},
  };
}

std::string falsify_history_header(const FalsifySpec& spec) {
  std::string out = "evaluation";
  for (const BoxDimension& d : spec.box) {
    out += ',';
    out += csv_field(d.path);
  }
  out += ',';
  out += spec.metric;
  out += ",diverged,error,seconds\n";
  return out;
}

std::string falsify_history_row(const SearchRecord& rec) {
  std::string out = std::to_string(rec.evaluation);
  const auto field = [&out](const std::string& text) {
    out += ',';
    out += text;
  };
  for (double v : rec.values) field(csv_cell(v));
  const json value = rec.value.details.value("value", json());
  field(value.is_number() ? csv_cell(value.get<double>()) : std::string());
  field(rec.value.details.value("diverged", false) ? "true" : "false");
  field(csv_field(rec.value.details.value("error", std::string())));
  field(csv_cell(rec.seconds));
  return out + '\n';
}

std::string falsify_history_csv(const FalsifyResult& r) {
  std::string out = falsify_history_header(r.spec);
  for (const SearchRecord& rec : r.search.history) out += falsify_history_row(rec);
  return out;
}

json write_falsify_outputs(const std::string& dir, const FalsifyResult& r) {
  const json doc = falsify_result_json(r);
  write_file_atomic(dir + "/history.csv", falsify_history_csv(r));
  if (r.worst.found) {
    write_file_atomic(dir + "/worst_trace.csv", trace_to_csv(r.worst_run.trace));
    write_file_atomic(dir + "/worst_scenario.json", json_text(r.worst_scenario, 2) + "\n");
  }
  write_file_atomic(dir + "/result.json", json_text(doc, 2) + "\n");
  return doc;
}

}  // namespace ftclab
