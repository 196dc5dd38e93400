// ftclab compare SPEC.json [--out DIR] [--threads N] [--max-evaluations N]
//                          [--train-samples N] [--validation-samples N] [--quiet]
// Every contender tuned on the same training samples with the same budget,
// then all validated on the same samples and compared pair by pair (with
// "objectives": each a Pareto front, and the fronts put together). Under
// mpirun each evaluation's samples are split across the ranks, as for tune.
#include <unistd.h>

#include <cstdio>
#include <optional>

#include "cli/commands.hpp"
#include "cli/process_ranks.hpp"
#include "cli/stop_signals.hpp"
#include "cli/tune_progress_text.hpp"
#include "core/util/json_text.hpp"
#include "optimizer/compare.hpp"

namespace ftclab::cli {
namespace {

struct CompareArgs {
  std::string spec_file;
  std::string out = "ftclab-compare";
  std::optional<int> threads;
  std::optional<long long> max_evaluations, train_samples, validation_samples;
  bool quiet = false;
};

// A line every few seconds (every 0.1 s redrawn on a terminal) and one per new contender.
class CompareProgressPrinter {
 public:
  CompareProgressPrinter(const CompareSpec& spec) : spec_(spec), tty_(isatty(STDERR_FILENO) == 1) {}
  void finish() {
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }
  void operator()(std::size_t contender, const TuneProgress& p) {
    const bool changed = contender != last_contender_ || p.phase != last_phase_ || p.round != last_round_;
    if (!changed && p.elapsed_s - last_ < (tty_ ? 0.1 : 5.0)) return;
    if (contender != last_contender_) finish();
    last_ = p.elapsed_s;
    last_contender_ = contender;
    last_phase_ = p.phase;
    last_round_ = p.round;
    const TuneSpec& t = spec_.contenders[contender];
    const std::string text = "compare: " + t.controller + " (" + std::to_string(contender + 1) + "/" +
                             std::to_string(spec_.contenders.size()) + ") " + tune_progress_text(p, t.robust.has_value());
    const char* line = text.c_str();
    if (tty_) std::fprintf(stderr, "\r%s\033[K", line);
    else std::fprintf(stderr, "%s\n", line);
    drawn_ = true;
    std::fflush(stderr);
  }

 private:
  const CompareSpec& spec_;
  bool tty_, drawn_ = false;
  double last_ = -1e9;
  std::size_t last_contender_ = static_cast<std::size_t>(-1);
  int last_round_ = 0;
  TuneProgress::Phase last_phase_ = TuneProgress::Phase::search;
};

// With "objectives": per contender its front and hypervolume (one reference point), then the combined set.
void print_fronts(const CompareResult& r) {
  const CombinedFront& c = r.combined;
  std::printf("Pareto fronts (training objectives:");
  for (const MetricAggregate& m : r.spec.contenders.at(0).objectives) std::printf(" %s %s", to_string(m.aggregate), m.metric.c_str());
  std::printf("), hypervolume w.r.t. (");
  for (std::size_t j = 0; j < c.reference_point.size(); ++j) std::printf("%s%.6g", j ? ", " : "", c.reference_point[j]);
  std::printf(")\n");
  for (std::size_t k = 0; k < r.fronts.size(); ++k) {
    long long mine = 0;
    for (const CombinedPoint& q : c.points) mine += q.contender == k ? 1 : 0;
    std::printf("  %-14s %3zu front points, %3lld in the combined front, hypervolume %.6g, %lld evaluations, %s\n",
                r.fronts[k].spec.controller.c_str(), r.fronts[k].front.size(), mine, c.hypervolume[k],
                r.fronts[k].search.evaluations(), to_string(r.fronts[k].search.stop));
  }
  std::printf("  combined front: %zu points, hypervolume %.6g\n", c.points.size(), c.combined_hypervolume);
  for (const std::string& v : r.verdicts()) std::printf("%s\n", v.c_str());
}

void print_table(const CompareResult& r) {
  if (r.spec.multi_objective()) return print_fronts(r);
  const MetricAggregate& obj = r.spec.contenders.at(0).objective;
  std::printf("validation %s %s (lower is better), success rate >= its 95%% lower bound, initial -> tuned\n",
              to_string(obj.aggregate), obj.metric.c_str());
  for (const TuneResult& t : r.contenders) {
    if (!t.validated) {
      std::printf("  %-14s not validated (%s)\n", t.spec.controller.c_str(), t.validation_note.c_str());
      continue;
    }
    const BatchFigures &a = t.initial.validation, &b = t.best.validation;
    std::printf("  %-14s %12.6g -> %-12.6g %5.1f%% (>= %4.1f%%) -> %5.1f%% (>= %4.1f%%)  %lld evaluations, %s%s\n",
                t.spec.controller.c_str(), a.objective, b.objective, 100 * a.success_rate, 100 * a.success_lower_95,
                100 * b.success_rate, 100 * b.success_lower_95, t.search.evaluations(), to_string(t.search.stop),
                b.feasible_with_confidence() ? "" : ", a constraint does not hold with 95% confidence");
  }
  for (const std::string& v : r.verdicts()) std::printf("%s\n", v.c_str());
}

int run(const CompareArgs& args) {
  nlohmann::json doc = load_compare_document(args.spec_file);
  if (args.max_evaluations) {
    doc["max_evaluations"] = *args.max_evaluations;
    if (doc.is_object() && doc.contains("objectives")) doc.erase("generations");  // the budget replaces them
  }
  if (args.train_samples) doc["train_samples"] = *args.train_samples;
  if (args.validation_samples) doc["validation_samples"] = *args.validation_samples;
  const CompareSpec spec = compare_from_json(doc);

  if (process_ranks()) require_same_on_every_rank(json_text(compare_to_json(spec)), "compare spec");
  const bool root = is_root_process();
  CompareOptions options;
  if (args.threads) options.threads = *args.threads;
  options.cancel = &stop_requested();
  options.ranks = process_ranks();
  CompareProgressPrinter printer(spec);
  if (!args.quiet && root) options.progress = [&printer](std::size_t c, const TuneProgress& p) { printer(c, p); };
  CompareResult result;
  {
    const StopSignals signals;
    result = compare(spec, options);
  }
  if (!root) return result.cancelled ? kExitInterrupted : kExitOk;
  printer.finish();
  write_compare_outputs(args.out, result);
  print_table(result);
  std::printf("%s\n", result.brief().c_str());
  std::printf("wrote %s/result.json and %zu history-<controller>.csv%s\n", args.out.c_str(),
              result.contenders.size() + result.fronts.size(),
              result.cancelled ? " (cancelled: the contenders that finished)" : "");
  return result.cancelled ? kExitInterrupted : kExitOk;
}

}  // namespace

Action add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand(
      "compare", "Tune several controllers on the same samples and budget, then compare them on the same validation samples");
  sub->add_option("spec", args->spec_file, "Compare spec JSON file")->required();
  sub->add_option("--out", args->out, "Output folder for result.json and history-<controller>.csv")->capture_default_str();
  sub->add_option("--threads", args->threads, "Override the number of threads (0: all cores)");
  sub->add_option("--max-evaluations", args->max_evaluations, "Override the evaluation budget (per contender; with \"objectives\": replaces \"generations\")");
  sub->add_option("--train-samples", args->train_samples, "Override the number of training samples");
  sub->add_option("--validation-samples", args->validation_samples, "Override the number of validation samples");
  sub->add_flag("--quiet", args->quiet, "No progress on stderr");
  return [args] { return run(*args); };
}

}  // namespace ftclab::cli
