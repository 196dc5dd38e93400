#include "optimizer/compare.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/util/atomic_file.hpp"
#include "core/util/json_number.hpp"
#include "core/util/json_reader.hpp"
#include "core/util/json_text.hpp"
#include "core/util/number_text.hpp"

namespace ftclab {
namespace {

using nlohmann::json;


json values_or_null(const TunePoint& p) {
  if (!p.has_validation) return nullptr;
  json out = json::array();
  for (double v : p.validation.objective_values) out.push_back(finite_or_null(v));
  return out;
}

const TunePoint& point(const TuneResult& r, bool tuned) { return tuned ? r.best : r.initial; }

ComparePair compare_pair(const CompareResult& r, std::size_t a, std::size_t b, bool tuned) {
  const BatchFigures& fa = point(r.contenders[a], tuned).validation;
  const BatchFigures& fb = point(r.contenders[b], tuned).validation;
  if (fa.objective_values.size() != fb.objective_values.size())
    throw std::logic_error("compare: the contenders were validated on different samples");
  ComparePair p;
  p.a = a;
  p.b = b;
  p.tuned = tuned;
  p.samples = static_cast<long long>(fa.objective_values.size());
  std::vector<double> d(fa.objective_values.size());
  long long a_lower = 0, b_lower = 0, only_a = 0, only_b = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    d[i] = fa.objective_values[i] - fb.objective_values[i];
    a_lower += d[i] < 0 ? 1 : 0;
    b_lower += d[i] > 0 ? 1 : 0;
    only_a += fa.success_values[i] && !fb.success_values[i] ? 1 : 0;
    only_b += fb.success_values[i] && !fa.success_values[i] ? 1 : 0;
  }
  p.difference = mean_with_interval(d);
  if (p.samples > 0) {
    const auto n = static_cast<double>(p.samples);
    p.a_lower_share = static_cast<double>(a_lower) / n;
    p.b_lower_share = static_cast<double>(b_lower) / n;
    p.success_only_a = static_cast<double>(only_a) / n;
    p.success_only_b = static_cast<double>(only_b) / n;
  }
  return p;
}

// The verdict's caveat when the winner's tuned gains do not keep their
// constraints with 95% confidence on validation (tune would claim nothing).
std::string unconfirmed_constraints(const TuneResult& winner) {
  if (!winner.best.has_validation || winner.best.validation.feasible_with_confidence()) return "";
  return "; but " + winner.spec.controller + "'s tuned gains do not keep every constraint with 95% confidence";
}

// Four significant digits: a sentence, not a data file (result.json has every digit).
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * x);
  return buf;
}

}  // namespace

bool ComparePair::significant() const {
  return samples >= 2 && (difference.ci95.hi < 0 || difference.ci95.lo > 0);
}

CompareResult compare(const CompareSpec& spec, const CompareOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CompareResult result;
  result.spec = spec;
  for (std::size_t i = 0; i < spec.contenders.size(); ++i) {
    if (options.cancel && options.cancel->load()) {
      result.cancelled = true;
      break;
    }
    TuneOptions t;
    t.threads = options.threads;
    t.cancel = options.cancel;
    t.simulator = options.simulator;
    t.count_runs = options.count_runs;
    t.ranks = options.ranks;
    if (options.progress) t.progress = [&options, i](const TuneProgress& p) { options.progress(i, p); };
    if (options.on_evaluation) t.on_evaluation = [&options, i](const SearchRecord& r) { options.on_evaluation(i, r); };
    if (options.on_pareto_evaluation)
      t.on_pareto_evaluation = [&options, i](const ParetoRecord& r) { options.on_pareto_evaluation(i, r); };
    bool cancelled = false;
    if (spec.multi_objective()) {
      result.fronts.push_back(pareto_tune(spec.contenders[i], t));
      result.simulations += result.fronts.back().simulations;
      cancelled = result.fronts.back().cancelled;
    } else {
      result.contenders.push_back(tune(spec.contenders[i], t));
      result.simulations += result.contenders.back().simulations;
      cancelled = result.contenders.back().cancelled;
    }
    if (cancelled) {
      result.cancelled = true;
      break;
    }
  }
  if (spec.multi_objective()) result.combined = combine_fronts(result.fronts);
  for (bool tuned : {false, true})
    for (std::size_t a = 0; a < result.contenders.size(); ++a)
      for (std::size_t b = a + 1; b < result.contenders.size(); ++b)
        if (result.contenders[a].validated && result.contenders[b].validated)
          result.paired.push_back(compare_pair(result, a, b, tuned));
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<std::string> CompareResult::verdicts() const {
  if (spec.multi_objective()) return combined_front_verdicts(fronts, combined);
  std::vector<std::string> out;
  for (const ComparePair& p : paired) {
    if (!p.tuned) continue;
    const std::string& a = contenders[p.a].spec.controller;
    const std::string& b = contenders[p.b].spec.controller;
    const std::string& metric = spec.contenders[p.a].objective.metric;
    std::string interval("[");  // appended: GCC 12 warns falsely on "literal" + std::string
    interval += short_number(p.difference.ci95.lo) + ", " + short_number(p.difference.ci95.hi) + "]";
    const std::string n = std::to_string(p.samples);
    if (!p.significant()) {
      out.push_back(a + " vs " + b + ", tuned: no significant difference in " + metric + " on the " + n +
                    " validation samples (mean difference " + short_number(p.difference.mean) + ", 95% interval " + interval +
                    " includes 0)");
      continue;
    }
    const bool a_better = p.difference.mean < 0;
    const std::string& winner = a_better ? a : b;
    const std::string& loser = a_better ? b : a;
    out.push_back(winner + " is better than " + loser + ", both tuned: " + metric + " lower by " +
                  short_number(std::abs(p.difference.mean)) + " per validation sample on average (" + a + " - " + b +
                  " 95% interval " + interval + ", excludes 0), lower on " +
                  percent(a_better ? p.a_lower_share : p.b_lower_share) + " of the " + n + " samples" +
                  unconfirmed_constraints(contenders[a_better ? p.a : p.b]));
  }
  return out;
}

std::string CompareResult::brief() const {
  long long evaluations = 0;
  for (const TuneResult& t : contenders) evaluations += t.search.evaluations();
  for (const ParetoTuneResult& f : fronts) evaluations += f.search.evaluations();
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu of %zu contenders, %lld evaluations, %lld simulations in %.1f s%s",
                contenders.size() + fronts.size(),
                spec.contenders.size(), evaluations, simulations, wall_s, cancelled ? " (cancelled)" : "");
  return buf;
}

json compare_result_json(const CompareResult& r) {
  if (r.spec.multi_objective()) {
    json contenders = json::array();
    long long evaluations = 0;
    for (const ParetoTuneResult& f : r.fronts) {
      contenders.push_back(pareto_contender_json(f));
      evaluations += f.search.evaluations();
    }
    return {{"spec", compare_to_json(r.spec)},
            {"contenders", contenders},
            {"combined", combined_front_json(r.fronts, r.combined)},
            {"paired", json::array()},
            {"verdict", r.verdicts()},
            {"cancelled", r.cancelled},
            {"evaluations", evaluations},
            {"simulations", r.simulations},
            {"wall_s", r.wall_s}};
  }
  json contenders = json::array();
  for (const TuneResult& t : r.contenders) {
    json doc = tune_result_json(t);
    contenders.push_back({{"controller", t.spec.controller},
                          {"evaluations", doc["evaluations"]},
                          {"simulations", doc["simulations"]},
                          {"termination", doc["termination"]},
                          {"initial", doc["initial"]},
                          {"tuned", doc["best"]},
                          // The tuned gains as a campaign contender, ready to paste (docs/montecarlo.md).
                          {"contender", tuned_contender_json(t)},
                          {"improvement", doc["improvement"]},
                          {"robust", doc["robust"]},
                          {"validation", doc["validation"]},
                          // Per validation sample (by index), the penalised objective metric: the page's ECDFs.
                          {"validation_values",
                           {{"initial", values_or_null(t.initial)}, {"tuned", values_or_null(t.best)}}},
                          {"wall_s", doc["wall_s"]}});
  }
  json paired = json::array();
  for (const ComparePair& p : r.paired)
    paired.push_back({{"a", r.contenders[p.a].spec.controller},
                      {"b", r.contenders[p.b].spec.controller},
                      {"gains", p.tuned ? "tuned" : "initial"},
                      {"metric", r.spec.contenders[p.a].objective.metric},
                      {"samples", p.samples},
                      {"a_lower_share", p.a_lower_share},
                      {"b_lower_share", p.b_lower_share},
                      {"mean_difference", finite_or_null(p.difference.mean)},
                      {"ci95", {finite_or_null(p.difference.ci95.lo), finite_or_null(p.difference.ci95.hi)}},
                      {"significant", p.significant()},
                      {"success_only_a", p.success_only_a},
                      {"success_only_b", p.success_only_b}});
  long long evaluations = 0;
  for (const TuneResult& t : r.contenders) evaluations += t.search.evaluations();
  return {{"spec", compare_to_json(r.spec)},
          {"contenders", contenders},
          {"paired", paired},
          {"verdict", r.verdicts()},
          {"cancelled", r.cancelled},
          {"evaluations", evaluations},
          {"simulations", r.simulations},
          {"wall_s", r.wall_s}};
}

std::string compare_history_header(const CompareSpec& spec) {
  if (spec.multi_objective()) return "contender," + pareto_history_header(spec.contenders.at(0), false);
  return spec.contenders.at(0).robust ? "contender,evaluation,round,objective,feasible,success_rate,seconds\n"
                                      : "contender,evaluation,objective,feasible,success_rate,seconds\n";
}

std::string compare_history_row(const CompareSpec& spec, std::size_t contender, const SearchRecord& rec) {
  const TuneSpec& t = spec.contenders.at(contender);
  const std::string round = t.robust ? std::to_string(rec.value.details.value("round", 0)) + "," : "";
  return t.controller + "," + std::to_string(rec.evaluation) + "," + round + csv_cell(rec.value.objective) + "," +
         (rec.feasible ? "true" : "false") + "," + csv_cell(rec.value.details.value("success_rate", std::nan(""))) + "," +
         csv_cell(rec.seconds) + "\n";
}

std::string compare_history_row(const CompareSpec& spec, std::size_t contender, const ParetoRecord& rec) {
  const TuneSpec& t = spec.contenders.at(contender);
  return t.controller + "," + pareto_history_row(t, rec, false);
}

std::string compare_history_csv(const CompareResult& r) {
  std::string out = compare_history_header(r.spec);
  for (std::size_t i = 0; i < r.fronts.size(); ++i)
    for (const ParetoRecord& rec : r.fronts[i].search.history) out += compare_history_row(r.spec, i, rec);
  for (std::size_t i = 0; i < r.contenders.size(); ++i)
    for (const SearchRecord& rec : r.contenders[i].search.history) out += compare_history_row(r.spec, i, rec);
  return out;
}

json write_compare_outputs(const std::string& dir, const CompareResult& r) {
  const json doc = compare_result_json(r);
  for (const TuneResult& t : r.contenders) write_file_atomic(dir + "/history-" + t.spec.controller + ".csv", tune_history_csv(t));
  for (const ParetoTuneResult& f : r.fronts)
    write_file_atomic(dir + "/history-" + f.spec.controller + ".csv", pareto_history_csv(f));
  write_file_atomic(dir + "/result.json", json_text(doc, 2) + "\n");
  return doc;
}

}  // namespace ftclab
