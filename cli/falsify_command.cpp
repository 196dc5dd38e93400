// ftclab falsify SPEC.json [--out DIR] [--write-scenario FILE] [--threads N] [--max-evaluations N] [--quiet]
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/stop_signals.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/number_text.hpp"
#include "optimizer/falsify.hpp"
#include "core/util/json_text.hpp"

namespace ftclab::cli {
namespace {

struct FalsifyArgs {
  std::string spec_file;
  std::string out = "ftclab-falsify";
  std::string write_scenario;
  std::optional<int> threads;
  std::optional<long long> max_evaluations;
  bool quiet = false;
};

// Progress on stderr: a redrawn line on a terminal, otherwise a line every few seconds.
class FalsifyProgressPrinter {
 public:
  explicit FalsifyProgressPrinter(std::string metric) : tty_(isatty(STDERR_FILENO) == 1), metric_(std::move(metric)) {}
  void operator()(const SearchProgress& p) {
    if (p.elapsed_s - last_ < (tty_ ? 0.1 : 5.0)) return;
    last_ = p.elapsed_s;
    const std::string total = p.max_evaluations > 0 ? "/" + std::to_string(p.max_evaluations) : "";
    char line[256];
    std::snprintf(line, sizeof line, "falsify: %lld%s evaluations  worst %s %.6g  elapsed %s  ETA %s", p.evaluations,
                  total.c_str(), metric_.c_str(), p.best_objective, duration_text(p.elapsed_s).c_str(),
                  duration_text(p.eta_s).c_str());
    if (tty_) std::fprintf(stderr, "\r%s\033[K", line);
    else std::fprintf(stderr, "%s\n", line);
    drawn_ = true;
    std::fflush(stderr);
  }
  void finish() {
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  bool tty_;
  std::string metric_;
  bool drawn_ = false;
  double last_ = -1e9;
};

void print_case(const char* name, const FalsifySpec& spec, const FalsifyCase& c) {
  if (!c.found) {
    std::printf("  %-8s -\n", name);
    return;
  }
  std::printf("  %-8s %s %.6g%s at", name, spec.metric.c_str(), c.value, c.metrics.diverged ? " (diverged)" : "");
  for (std::size_t k = 0; k < spec.box.size(); ++k)
    std::printf(" %s=%s", spec.box[k].path.c_str(), number_text(c.values[k]).c_str());
  std::printf("\n");
}

int run(const FalsifyArgs& args) {
  nlohmann::json doc = load_falsify_document(args.spec_file);
  if (args.max_evaluations) doc["max_evaluations"] = *args.max_evaluations;
  const FalsifySpec spec = falsify_from_json(doc);

  FalsifyOptions options;
  if (args.threads) options.threads = *args.threads;
  options.cancel = &stop_requested();
  FalsifyProgressPrinter printer(spec.metric);
  if (!args.quiet) options.progress = [&printer](const SearchProgress& p) { printer(p); };
  FalsifyResult result;
  {
    const StopSignals signals;
    result = falsify(spec, options);
  }
  printer.finish();
  write_falsify_outputs(args.out, result);
  if (!args.write_scenario.empty() && result.worst.found)
    write_file_atomic(args.write_scenario, json_text(result.worst_scenario, 2) + "\n");
  std::printf("worst case of %s (higher %s is worse):\n", spec.controller.c_str(), spec.metric.c_str());
  print_case("nominal", spec, result.nominal);
  print_case("search", spec, result.worst);
  print_case("random", spec, result.random_worst);
  std::printf("%s\n", result.brief().c_str());
  std::printf("wrote %s/result.json, history.csv%s%s%s%s\n", args.out.c_str(),
              result.worst.found ? ", worst_trace.csv, worst_scenario.json" : "",
              args.write_scenario.empty() || !result.worst.found ? "" : " and ",
              result.worst.found ? args.write_scenario.c_str() : "", result.cancelled ? " (cancelled: worst so far)" : "");
  return result.cancelled ? kExitInterrupted : kExitOk;
}

}  // namespace

Action add_falsify_command(CLI::App& app) {
  auto args = std::make_shared<FalsifyArgs>();
  CLI::App* sub = app.add_subcommand("falsify", "Search the worst case of a controller over a box of scenario fields (NLopt), against random sampling");
  sub->add_option("spec", args->spec_file, "Falsify spec JSON file")->required();
  sub->add_option("--out", args->out, "Output folder for result.json, history.csv and the worst case")->capture_default_str();
  sub->add_option("--write-scenario", args->write_scenario, "Also write the worst case as a scenario file (replay with ftclab simulate)");
  sub->add_option("--threads", args->threads, "Threads for the random-sampling baseline (0: all cores)");
  sub->add_option("--max-evaluations", args->max_evaluations, "Override the evaluation budget");
  sub->add_flag("--quiet", args->quiet, "No progress on stderr");
  return [args] { return run(*args); };
}

}  // namespace ftclab::cli
