#include "server/optimizer_jobs.hpp"

#include <thread>

#include "core/scenario/scenario_json.hpp"
#include "core/util/json_text.hpp"
#include "core/sim/simulate.hpp"
#include "optimizer/compare.hpp"
#include "optimizer/falsify.hpp"
#include "optimizer/pareto_tune.hpp"
#include "optimizer/spec_schemas.hpp"
#include "optimizer/tune.hpp"
#include "server/limits_check.hpp"
#include "server/memory_estimate.hpp"

namespace ftclab::server {

using nlohmann::json;

namespace {

void check_evaluations(long long max_evaluations, const std::string& path, const Limits& limits) {
  if (max_evaluations <= 0 || max_evaluations > limits.max_evaluations)
    throw SpecError(path, "this service takes 1 to " + std::to_string(limits.max_evaluations) +
                                            " evaluations, got " + std::to_string(max_evaluations) +
                                            (max_evaluations == 0 ? " (no limit)" : ""));
}

void check_samples(long long n, const char* path, const Limits& limits) {
  if (n > limits.max_samples)
    throw SpecError(path, "this service takes at most " + std::to_string(limits.max_samples) + " samples, got " +
                              std::to_string(n));
}

// The limits of one tuning (of each contender of a compare: `controllers`
// has every contender's controller; a tune's has its one).
// Every evaluation runs the training samples and the fixed cases added so
// far; each adversarial round's worst-case search one simulation per
// evaluation; the validation runs the initial and the tuned gains.
void check_tuning(const TuneSpec& t, const std::vector<std::string>& controllers, std::size_t variables,
                  const Limits& limits) {
  const std::size_t contenders = controllers.size();
  // Multi-objective: population * (generations + 1), set by either key (the one the spec gives).
  const std::string budget = t.multi_objective() ? t.pareto.budget_pointer : "/max_evaluations";
  check_evaluations(t.search.max_evaluations, budget, limits);
  check_samples(t.train_samples, "/train_samples", limits);
  check_samples(t.validation_samples, "/validation_samples", limits);
  WorstSimulation worst = check_campaign_limits(t.campaign, limits, "/campaign");
  worst.step_cost = std::max(worst.step_cost, check_worst_simulation(scenario_from_json(t.campaign.scenario),
                                                                     "/campaign/scenario", {}, limits, controllers)
                                                  .step_cost);
  const auto term = [contenders](std::vector<WorkFactor> factors) {
    if (contenders > 1) factors.insert(factors.begin(), {static_cast<double>(contenders), "contenders", "/contenders"});
    return factors;
  };
  std::vector<std::vector<WorkFactor>> terms;
  const auto evaluations = static_cast<double>(t.search.max_evaluations);
  if (t.robust) {
    const RobustSettings& r = *t.robust;
    check_evaluations(r.search.max_evaluations, "/robust/falsify/max_evaluations", limits);
    std::vector<ReachableValue> reachable = reachable_values(t.campaign, "/campaign");
    for (std::size_t i = 0; i < r.box.size(); ++i) {
      const std::string at = "/robust/falsify/box/" + std::to_string(i);
      reachable.push_back({r.box[i].path, r.box[i].low, at + "/low"});
      reachable.push_back({r.box[i].path, r.box[i].high, at + "/high"});
    }
    worst = check_worst_simulation(scenario_from_json(t.campaign.scenario), "/campaign/scenario", reachable, limits,
                                   controllers);
    const WorkFactor rounds{static_cast<double>(r.rounds + 1), "rounds", "/robust/rounds"};
    terms.push_back(term({rounds,
                          {evaluations, "evaluations", "/max_evaluations"},
                          {static_cast<double>(t.train_samples + static_cast<long long>(r.rounds) * r.add_worst),
                           "training cases (samples and added worst cases)", "/train_samples"}}));
    terms.push_back(term({rounds, {static_cast<double>(r.search.max_evaluations), "worst-case evaluations",
                                   "/robust/falsify/max_evaluations"}}));
  } else {
    terms.push_back(term({{evaluations, "evaluations", budget},
                          {static_cast<double>(t.train_samples), "training samples", "/train_samples"}}));
  }
  // Multi-objective tuning validates every front point: at most the population.
  if (t.validation_samples > 0 && t.multi_objective())
    terms.push_back(term({{static_cast<double>(t.pareto.population), "front points (at most the population)", "/population"},
                          {static_cast<double>(t.validation_samples), "validation samples", "/validation_samples"}}));
  else if (t.validation_samples > 0)
    terms.push_back(term({{2, "gains", ""}, {static_cast<double>(t.validation_samples), "validation samples", "/validation_samples"}}));
  check_total_work(worst, terms, limits);
  // One campaign at a time (training, with its added worst cases, or
  // validation); every evaluation of every contender's search kept.
  long long train = t.train_samples;
  if (t.robust) train += static_cast<long long>(t.robust->rounds) * t.robust->add_worst;
  const MemoryEstimate training = campaign_memory(t.campaign, "/campaign", train);
  const MemoryEstimate validation = campaign_memory(t.campaign, "/campaign", t.validation_samples);
  MemoryEstimate campaign = training.bytes >= validation.bytes ? training : validation;
  campaign.at = training.bytes >= validation.bytes ? "/train_samples" : "/validation_samples";
  long long kept = t.evaluation_budget() * static_cast<long long>(contenders);
  if (t.robust)
    kept += static_cast<long long>(contenders) * t.tuning_rounds() * t.robust->search.max_evaluations;
  check_job_memory(search_memory(kept, static_cast<int>(variables), budget, campaign), limits);
}

// Counts every simulation of the run as it finishes (from any thread).
std::function<void(long long)> counting(ServiceMetrics* metrics) {
  return [metrics](long long runs) {
    if (metrics) metrics->add_simulations(runs);
  };
}

// history.csv split into its header (an artifact) and one stored row per evaluation.
void store_history(JobStore& store, long long id, const std::string& csv, long long progress_done) {
  const std::size_t eol = csv.find('\n');
  store.put_artifact(id, "history_header", csv.substr(0, eol == std::string::npos ? csv.size() : eol + 1));
  std::vector<std::pair<long long, std::string>> rows;
  std::size_t start = eol == std::string::npos ? csv.size() : eol + 1;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    const std::size_t stop = end == std::string::npos ? csv.size() : end + 1;
    rows.emplace_back(static_cast<long long>(rows.size()), csv.substr(start, stop - start));
    start = stop;
  }
  store.clear_history(id);
  store.append_history(id, rows, progress_done);
}

// Starts an attempt's history: its header, no rows yet.
void start_history(JobStore& store, long long id, const std::string& header) {
  store.put_artifact(id, "history_header", header);
  store.clear_history(id);
}

// Stores each evaluation as it is recorded, so that a server killed in the
// middle keeps every finished evaluation of the attempt.
std::function<void(const SearchRecord&)> history_writer(JobStore& store, long long id,
                                                        std::function<std::string(const SearchRecord&)> row) {
  return [&store, id, row = std::move(row)](const SearchRecord& rec) {
    store.append_history(id, {{rec.evaluation, row(rec)}}, rec.evaluation + 1);
  };
}

// Tune and compare documents name their scenario inside "campaign".
void refuse_scenario_file(const json& spec) {
  if (spec.is_object() && spec.contains("campaign") && spec["campaign"].is_object() &&
      spec["campaign"].contains("scenario_file"))
    throw SpecError("/campaign/scenario_file",
                    "refused over HTTP: no request reads a path on the server; send the scenario document inline "
                    "as \"scenario\"");
}

JobOutcome optimizer_outcome(bool cancelled, const JobControl& control, std::string doc, std::string brief) {
  if (cancelled && control.shutdown.load())
    return {JobStatus::interrupted, std::move(doc), std::move(brief),
            {"interrupted", "the server stopped while the job ran; its history is kept; POST .../retry starts it again", ""}};
  return {cancelled ? JobStatus::cancelled : JobStatus::succeeded, std::move(doc), std::move(brief), {}};
}

int threads_for(const RunSettings& settings) {
  return settings.threads > 0 ? settings.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// What every optimizer run of the service shares: its threads, the job's stop flag, the simulation counter.
template <class Options>
Options service_options(JobControl& control, const RunSettings& settings) {
  Options o;
  o.threads = threads_for(settings);
  o.cancel = &control.stop;
  o.count_runs = counting(settings.metrics);
  return o;
}

}  // namespace

bool optimizer_available() { return true; }

std::optional<nlohmann::json> optimizer_document_schema(const std::string& kind) {
  if (kind == "tune") return tune_schema();
  if (kind == "falsify") return falsify_schema();
  if (kind == "compare") return compare_schema();
  return std::nullopt;
}

NormalisedSpec normalise_optimizer_spec(JobKind kind, const json& spec, const Limits& limits) {
  if (kind == JobKind::tune) {
    refuse_scenario_file(spec);
    const TuneSpec t = tune_from_json(spec);
    check_tuning(t, {t.controller}, t.parameters.size(), limits);
    return {tune_to_json(t), t.evaluation_budget(), work_unit(kind)};
  }
  if (kind == JobKind::compare) {
    refuse_scenario_file(spec);
    const CompareSpec c = compare_from_json(spec);
    const TuneSpec& t = c.contenders.at(0);  // the budget and the samples are shared
    std::vector<std::string> controllers;
    std::size_t variables = 0;
    for (const TuneSpec& contender : c.contenders) {
      controllers.push_back(contender.controller);
      variables = std::max(variables, contender.parameters.size());
    }
    check_tuning(t, controllers, variables, limits);
    return {compare_to_json(c), t.evaluation_budget() * static_cast<long long>(c.contenders.size()), work_unit(kind)};
  }
  if (kind == JobKind::falsify) {
    if (spec.is_object() && spec.contains("scenario_file"))
      throw SpecError("/scenario_file",
                      "refused over HTTP: no request reads a path on the server; send the scenario document inline "
                      "as \"scenario\"");
    const FalsifySpec f = falsify_from_json(spec);
    check_evaluations(f.search.max_evaluations, "/max_evaluations", limits);
    // Every corner of the box may be evaluated; each evaluation is one
    // simulation, and the random baseline runs as many.
    std::vector<ReachableValue> reachable;
    for (std::size_t i = 0; i < f.box.size(); ++i) {
      const BoxDimension& b = f.box[i];
      const std::string at = "/box/" + std::to_string(i);
      reachable.push_back({b.path, b.low, at + "/low"});
      reachable.push_back({b.path, b.high, at + "/high"});
    }
    const WorstSimulation worst =
        check_worst_simulation(scenario_from_json(f.scenario), "/scenario", reachable, limits, {f.controller});
    check_total_work(worst,
                     {{{static_cast<double>(f.search.max_evaluations), "evaluations", "/max_evaluations"},
                       {2, "simulations each (the search and the random baseline)", ""}}},
                     limits);
    check_job_memory(search_memory(2 * f.search.max_evaluations, static_cast<int>(f.box.size()), "/max_evaluations",
                                   {0, "one simulation at a time", ""}),
                     limits);
    return {falsify_to_json(f), f.search.max_evaluations, work_unit(kind)};
  }
  throw SpecError("", "not an optimizer kind");
}

JobOutcome run_optimizer_job(const JobRecord& job, JobStore& store, JobControl& control, const RunSettings& settings) {
  if (job.kind == JobKind::tune) {
    const TuneSpec spec = tune_from_json(json::parse(job.spec));
    auto o = service_options<TuneOptions>(control, settings);
    if (spec.multi_objective()) {
      // As a one-objective tune: progress in evaluations, each one stored as it is recorded.
      o.progress = [&control](const TuneProgress& p) {
        if (p.phase == TuneProgress::Phase::search) control.set_done(p.search.evaluations);
      };
      start_history(store, job.id, pareto_history_header(spec));
      o.on_pareto_evaluation = [&store, &spec, id = job.id](const ParetoRecord& rec) {
        store.append_history(id, {{rec.evaluation, pareto_history_row(spec, rec)}}, rec.evaluation + 1);
      };
      const ParetoTuneResult r = pareto_tune(spec, o);
      store_history(store, job.id, pareto_history_csv(r), r.search.evaluations());
      control.set_done(r.search.evaluations());
      return optimizer_outcome(r.cancelled, control, json_text(pareto_tune_result_json(r), 2) + "\n", r.brief());
    }
    o.progress = [&control](const TuneProgress& p) {
      if (p.phase == TuneProgress::Phase::search) control.set_done(p.search.evaluations);
    };
    start_history(store, job.id, tune_history_header(spec));
    o.on_evaluation = history_writer(store, job.id, [&spec](const SearchRecord& rec) { return tune_history_row(spec, rec); });
    const TuneResult r = tune(spec, o);
    store_history(store, job.id, tune_history_csv(r), r.search.evaluations());
    control.set_done(r.search.evaluations());
    return optimizer_outcome(r.cancelled, control, json_text(tune_result_json(r), 2) + "\n", r.brief());
  }
  if (job.kind == JobKind::compare) {
    const CompareSpec spec = compare_from_json(json::parse(job.spec));
    auto o = service_options<CompareOptions>(control, settings);
    // Progress counts over all contenders: after evaluation k (from 0) of contender i it is
    // i * max_evaluations + k + 1, live, in the stored history and after a cancel alike.
    const long long per_contender = spec.contenders.at(0).evaluation_budget();
    o.progress = [&control, per_contender](std::size_t i, const TuneProgress& p) {
      if (p.phase == TuneProgress::Phase::search)
        control.set_done(static_cast<long long>(i) * per_contender + p.search.evaluations);
    };
    start_history(store, job.id, compare_history_header(spec));
    long long row = 0, done = 0;  // done: the progress formula above at the last evaluation
    o.on_evaluation = [&store, &spec, &row, &done, per_contender, id = job.id](std::size_t i, const SearchRecord& rec) {
      done = static_cast<long long>(i) * per_contender + rec.evaluation + 1;
      store.append_history(id, {{row, compare_history_row(spec, i, rec)}}, done);
      ++row;
    };
    // With "objectives" (each contender a Pareto tuning) the same, from its Pareto records.
    o.on_pareto_evaluation = [&store, &spec, &row, &done, per_contender, id = job.id](std::size_t i, const ParetoRecord& rec) {
      done = static_cast<long long>(i) * per_contender + rec.evaluation + 1;
      store.append_history(id, {{row, compare_history_row(spec, i, rec)}}, done);
      ++row;
    };
    const CompareResult r = compare(spec, o);
    if (!r.cancelled) done = per_contender * static_cast<long long>(spec.contenders.size());
    store_history(store, job.id, compare_history_csv(r), done);
    control.set_done(done);
    return optimizer_outcome(r.cancelled, control, json_text(compare_result_json(r), 2) + "\n", r.brief());
  }
  const FalsifySpec spec = falsify_from_json(json::parse(job.spec));
  auto o = service_options<FalsifyOptions>(control, settings);
  o.progress = [&control](const SearchProgress& p) { control.set_done(p.evaluations); };
  start_history(store, job.id, falsify_history_header(spec));
  o.on_evaluation = history_writer(store, job.id, falsify_history_row);
  const FalsifyResult r = falsify(spec, o);
  store_history(store, job.id, falsify_history_csv(r), r.search.evaluations());
  control.set_done(r.search.evaluations());
  if (r.worst.found) store.put_artifact(job.id, "worst_scenario.json", json_text(r.worst_scenario, 2) + "\n");
  return optimizer_outcome(r.cancelled, control, json_text(falsify_result_json(r), 2) + "\n", r.brief());
}

}  // namespace ftclab::server
