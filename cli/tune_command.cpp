// ftclab tune SPEC.json [--out DIR] [--write-scenario FILE] [--write-contender FILE] [--threads N]
//                       [--max-evaluations N] [--train-samples N] [--validation-samples N] [--quiet]
// Under mpirun every rank runs the same search and each evaluation's samples
// are split across the ranks; rank 0 prints and writes.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/process_ranks.hpp"
#include "cli/stop_signals.hpp"
#include "cli/tune_progress_text.hpp"
#include "core/montecarlo/campaign_fields.hpp"
#include "core/montecarlo/campaign_spec.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/number_text.hpp"
#include "optimizer/pareto_tune.hpp"
#include "optimizer/tune.hpp"
#include "core/util/json_text.hpp"

namespace ftclab::cli {
namespace {

struct TuneArgs {
  std::string spec_file;
  std::string out = "ftclab-tune";
  std::string write_scenario;
  std::string write_contender;
  std::optional<int> threads;
  std::optional<long long> max_evaluations, train_samples, validation_samples;
  bool quiet = false;
};

// Progress on stderr: a redrawn line on a terminal, otherwise a line every few seconds.
class TuneProgressPrinter {
 public:
  explicit TuneProgressPrinter(bool robust) : tty_(isatty(STDERR_FILENO) == 1), robust_(robust) {}
  // Ends the redrawn line (terminal only).
  void finish() {
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

  void operator()(const TuneProgress& p) {
    const double gap = tty_ ? 0.1 : 5.0;
    const bool phase_changed = p.phase != last_phase_ || p.validating != last_validating_ || p.round != last_round_;
    if (!phase_changed && p.elapsed_s - last_ < gap) return;
    last_ = p.elapsed_s;
    last_phase_ = p.phase;
    last_validating_ = p.validating;
    last_round_ = p.round;
    const std::string text = "tune: " + tune_progress_text(p, robust_);
    const char* line = text.c_str();
    if (tty_) std::fprintf(stderr, "\r%s\033[K", line);
    else std::fprintf(stderr, "%s\n", line);
    drawn_ = true;
    std::fflush(stderr);
  }

 private:
  bool tty_;
  bool robust_;
  bool drawn_ = false;
  int last_round_ = 0;
  double last_ = -1e9;
  TuneProgress::Phase last_phase_ = TuneProgress::Phase::search;
  std::string last_validating_;
};

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * x);
  return buf;
}

void print_table(const TuneResult& r) {
  const TuneSpec& spec = r.spec;
  std::printf("%s %s of %s (lower is better), success rate >= its 95%% lower bound, constraints\n", to_string(spec.objective.aggregate),
              spec.objective.metric.c_str(), spec.controller.c_str());
  const auto row = [&](const char* name, const char* set, bool has, const BatchFigures& f) {
    if (!has) {
      std::printf("  %-8s %-10s %14s\n", name, set, "-");
      return;
    }
    std::string constraints;
    for (std::size_t k = 0; k < f.constraints.size(); ++k) {
      const ConstraintFigures& c = f.constraints[k];
      constraints += std::string(k ? ", " : "") + spec.constraints[k].value.metric + " " + number_text(c.estimate) +
                     (c.satisfied ? " ok" : " VIOLATED");
      if (spec.constraints[k].value.aggregate == AggregateKind::quantile)
        constraints += std::isfinite(c.bound_95) ? " (95% bound " + number_text(c.bound_95) + (c.holds_with_confidence ? " ok)" : " VIOLATED)")
                                                 : std::string(" (too few samples for a 95% bound)");
    }
    std::printf("  %-8s %-10s %14.6g %8s >= %-6s %s\n", name, set, f.objective, percent(f.success_rate).c_str(),
                std::isfinite(f.success_lower_95) ? percent(f.success_lower_95).c_str() : "-", constraints.c_str());
  };
  row("initial", "train", r.initial.has_train, r.initial.train);
  row("best", "train", r.best.has_train, r.best.train);
  row("initial", "validation", r.initial.has_validation, r.initial.validation);
  row("best", "validation", r.best.has_validation, r.best.validation);
  std::printf("gains:");
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    std::printf(" %s %s -> %s", spec.parameters[k].name.c_str(), number_text(r.initial.gains[k]).c_str(),
                number_text(r.best.gains[k]).c_str());
  std::printf("\n");
  if (!r.rounds.empty()) std::printf("adversarial rounds (%s), worst %s each round's gains leave:\n", r.robust_stop.c_str(),
                                     spec.objective.metric.c_str());
  for (const RobustRound& round : r.rounds)
    std::printf("  round %d: %lld training cases, objective %.6g, worst %s, %zu case%s added\n", round.round,
                round.train_cases, round.train_objective, round.worst.found ? number_text(round.worst.value).c_str() : "-",
                round.added.size(), round.added.size() == 1 ? "" : "s");
}

// The front: one line per point, training and validation objectives (with
// their 95% intervals), success and constraints on validation.
void print_front(const ParetoTuneResult& r) {
  const TuneSpec& spec = r.spec;
  std::printf("Pareto front of %s (%zu points, lower is better):", spec.controller.c_str(), r.front.size());
  for (const MetricAggregate& m : spec.objectives) std::printf("  %s %s", to_string(m.aggregate), m.metric.c_str());
  std::printf("\n");
  for (std::size_t i = 0; i < r.front.size(); ++i) {
    const ParetoTunePoint& p = r.front[i];
    std::string line = "  " + std::to_string(i) + (static_cast<long long>(i) == r.knee ? " knee" : "     ") + "  train";
    for (double v : p.train.objectives) line += " " + number_text(v);
    if (p.has_validation) {
      line += "  validation";
      for (std::size_t k = 0; k < p.validation.objectives.size(); ++k) {
        const AggregateInterval& ci = p.validation.objective_intervals[k];
        line += " " + number_text(p.validation.objectives[k]) + " [" + (std::isfinite(ci.lo) ? number_text(ci.lo) : "-") +
                ", " + (std::isfinite(ci.hi) ? number_text(ci.hi) : "-") + "]";
      }
      line += "  success " + percent(p.validation.success_rate) + " >= " +
              (std::isfinite(p.validation.success_lower_95) ? percent(p.validation.success_lower_95) : "-");
      if (!spec.constraints.empty())
        line += p.validation.feasible_with_confidence() ? "  constraints hold (95%)" : "  constraints NOT with 95% confidence";
      line += p.non_dominated_on_validation ? "" : "  (dominated on validation)";
    }
    line += "  gains";
    for (std::size_t k = 0; k < spec.parameters.size(); ++k) line += " " + spec.parameters[k].name + " " + number_text(p.gains[k]);
    std::printf("%s\n", line.c_str());
  }
}

int run_pareto(const TuneArgs& args, const TuneSpec& spec) {
  const bool root = is_root_process();
  TuneOptions options;
  if (args.threads) options.threads = *args.threads;
  options.cancel = &stop_requested();
  options.ranks = process_ranks();
  TuneProgressPrinter printer(false);
  if (!args.quiet && root) options.progress = [&printer](const TuneProgress& p) { printer(p); };
  ParetoTuneResult result;
  {
    const StopSignals signals;
    result = pareto_tune(spec, options);
  }
  if (!root) return result.cancelled ? kExitInterrupted : kExitOk;
  printer.finish();
  write_pareto_tune_outputs(args.out, result);
  const bool knee = result.knee >= 0;
  if (knee && !args.write_scenario.empty())
    write_file_atomic(args.write_scenario, json_text(pareto_knee_scenario_json(result), 2) + "\n");
  if (knee && !args.write_contender.empty()) {
    const Scenario tuned = scenario_from_json(pareto_knee_scenario_json(result));
    const std::string suffix = "_knee";
    const std::string name = spec.controller.substr(0, kMaxContenderNameLength - suffix.size()) + suffix;
    write_file_atomic(args.write_contender, json_text(contender_to_json({name, spec.controller, tuned.controller}), 2) + "\n");
  }
  print_front(result);
  std::printf("%s\n", result.brief().c_str());
  std::printf("wrote %s/result.json and %s/history.csv%s%s%s%s%s\n", args.out.c_str(), args.out.c_str(),
              knee && !args.write_scenario.empty() ? " and " : "", knee ? args.write_scenario.c_str() : "",
              knee && !args.write_contender.empty() ? " and " : "", knee ? args.write_contender.c_str() : "",
              result.cancelled ? " (cancelled: the last complete population's front)" : "");
  return result.cancelled ? kExitInterrupted : kExitOk;
}

int run(const TuneArgs& args) {
  nlohmann::json doc = load_tune_document(args.spec_file);
  if (args.max_evaluations) {
    doc["max_evaluations"] = *args.max_evaluations;
    if (doc.is_object() && doc.contains("objectives")) doc.erase("generations");  // the budget replaces them
  }
  if (args.train_samples) doc["train_samples"] = *args.train_samples;
  if (args.validation_samples) doc["validation_samples"] = *args.validation_samples;
  const TuneSpec spec = tune_from_json(doc);

  if (process_ranks()) require_same_on_every_rank(json_text(tune_to_json(spec)), "tune spec");
  if (spec.multi_objective()) return run_pareto(args, spec);
  const bool root = is_root_process();
  TuneOptions options;
  if (args.threads) options.threads = *args.threads;
  options.cancel = &stop_requested();
  options.ranks = process_ranks();
  TuneProgressPrinter printer(spec.robust.has_value());
  if (!args.quiet && root) options.progress = [&printer](const TuneProgress& p) { printer(p); };
  TuneResult result;
  {
    const StopSignals signals;
    result = tune(spec, options);
  }
  if (!root) return result.cancelled ? kExitInterrupted : kExitOk;
  printer.finish();
  write_tune_outputs(args.out, result);
  if (!args.write_scenario.empty()) write_file_atomic(args.write_scenario, json_text(tuned_scenario_json(result), 2) + "\n");
  if (!args.write_contender.empty())
    write_file_atomic(args.write_contender, json_text(tuned_contender_json(result), 2) + "\n");
  print_table(result);
  std::printf("%s\n", result.brief().c_str());
  if (result.validated && !result.improved_on_validation())
    std::printf("no improvement is claimed: %s\n", result.validation_verdict().c_str());
  std::printf("wrote %s/result.json and %s/history.csv%s%s%s%s%s\n", args.out.c_str(), args.out.c_str(),
              args.write_scenario.empty() ? "" : " and ", args.write_scenario.c_str(),
              args.write_contender.empty() ? "" : " and ", args.write_contender.c_str(),
              result.cancelled ? " (cancelled: best so far)" : "");
  return result.cancelled ? kExitInterrupted : kExitOk;
}

}  // namespace

Action add_tune_command(CLI::App& app) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* sub = app.add_subcommand("tune", "Tune a controller's gains on Monte-Carlo samples (NLopt; with \"objectives\" a Pareto front with pagmo2), check them on validation samples");
  sub->add_option("spec", args->spec_file, "Tune spec JSON file")->required();
  sub->add_option("--out", args->out, "Output folder for result.json and history.csv")->capture_default_str();
  sub->add_option("--write-scenario", args->write_scenario, "Write the campaign scenario with the tuned gains to this file");
  sub->add_option("--write-contender", args->write_contender,
                  "Write the tuned gains as a campaign contender {\"name\", \"type\", \"gains\"} to this file");
  sub->add_option("--threads", args->threads, "Override the number of threads (0: all cores)");
  sub->add_option("--max-evaluations", args->max_evaluations,
                  "Override the evaluation budget (with \"objectives\": replaces \"generations\")");
  sub->add_option("--train-samples", args->train_samples, "Override the number of training samples");
  sub->add_option("--validation-samples", args->validation_samples, "Override the number of validation samples");
  sub->add_flag("--quiet", args->quiet, "No progress on stderr");
  return [args] { return run(*args); };
}

}  // namespace ftclab::cli
