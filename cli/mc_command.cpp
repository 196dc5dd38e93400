// ftclab mc SPEC.json [--samples N] [--threads N] [--seed S] [--set /pointer=JSON ...] [--out DIR] [--quiet]
// ftclab mc SPEC.json --replay I [--controller C] [--trace out.csv] [--format json|csv]
//   (a subset or importance campaign: --rows DIR/samples.csv, whose row holds the draws)
// ftclab mc SPEC.json --shard i/N --out DIR_i   (then: ftclab merge, merge_command.cpp)
// Under mpirun the campaign's samples are split across the ranks; rank 0
// prints the progress and writes the outputs.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/process_ranks.hpp"
#include "cli/set_overrides.hpp"
#include "core/distributed/shard_files.hpp"
#include "cli/stop_signals.hpp"
#include "core/montecarlo/campaign_spec.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/montecarlo/sample_rows.hpp"
#include "core/sim/trace.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"
#include "core/util/json_parse.hpp"
#include "core/util/json_text.hpp"

namespace ftclab::cli {
namespace {

struct McArgs {
  std::string spec_file;
  std::optional<long long> samples;
  std::optional<int> threads;
  std::optional<std::string> seed;  // text, so that the spec's checks apply (CLI11 would wrap "-5" to 2^64 - 5)
  std::string out = "ftclab-mc";
  bool quiet = false;
  std::optional<long long> replay;
  std::string controller;
  std::string trace;
  std::string format = "json";
  std::string shard;
  std::string rows;
  std::vector<std::string> sets;
};

// Progress on stderr: a redrawn bar on a terminal, otherwise a line every few
// seconds (and a last one at the end), so that logs stay readable.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(double line_interval_s) : tty_(isatty(STDERR_FILENO) == 1), interval_(line_interval_s) {}

  void operator()(const CampaignProgress& p) {
    const double min_gap = tty_ ? 0.1 : interval_;
    if (!p.finished && p.elapsed_s - last_ < min_gap) return;
    last_ = p.elapsed_s;
    const double rate = p.elapsed_s > 0 ? static_cast<double>(p.runs_done) / p.elapsed_s : 0.0;
    const double sample_rate = p.elapsed_s > 0 ? static_cast<double>(p.samples_done) / p.elapsed_s : 0.0;
    const double eta = sample_rate > 0 ? static_cast<double>(p.samples_total - p.samples_done) / sample_rate : -1;
    char tail[128];
    std::snprintf(tail, sizeof tail, "%lld/%lld samples  %.0f sims/s  %s %s", p.samples_done, p.samples_total, rate,
                  p.finished ? "elapsed" : "ETA", duration_text(p.finished ? p.elapsed_s : eta).c_str());
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = p.samples_total > 0 ? static_cast<int>(kWidth * p.samples_done / p.samples_total) : 0;
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '.');
      std::fprintf(stderr, "\r[%s] %s\033[K%s", bar.c_str(), tail, p.finished ? "\n" : "");
    } else {
      std::fprintf(stderr, "mc: %s\n", tail);
    }
    std::fflush(stderr);
  }

 private:
  bool tty_;
  double interval_;
  double last_ = -1e9;
};

CampaignSpec load_spec(const McArgs& args) {
  nlohmann::json doc = load_campaign_document(args.spec_file);
  if (args.samples) doc["samples"] = *args.samples;
  if (args.threads) doc["threads"] = *args.threads;
  if (args.seed) {
    nlohmann::json seed;
    try {
      seed = parse_json_text(*args.seed);
    } catch (const SpecError&) {
    }
    if (!seed.is_number())
      throw SpecError("/seed", "--seed expects a non-negative integer, got '" + escape_invalid_utf8(*args.seed) + "'");
    doc["seed"] = seed;
  }
  return campaign_from_json(with_sets(std::move(doc), args.sets, [](const nlohmann::json& d) {
    const CampaignSpec c = campaign_from_json(d);
    nlohmann::json normalised = campaign_to_json(c);
    // A sobol design (and an estimator's budget) derives its sample count: a
    // --set of the design (its base_samples, a dispersion) must not meet the count of the old one.
    if (c.sensitivity.sobol() || c.estimator.reliability()) normalised.erase("samples");
    return normalised;
  }));
}

// A subset or importance campaign's sample: its draws come from the row of
// --rows (samples.csv), the run is the one the campaign made.
int replay_row(const McArgs& args, const CampaignSpec& spec) {
  const char* method = to_string(spec.estimator.method);
  if (args.rows.empty())
    throw SpecError("", std::string("--replay of a ") + method +
                            " campaign needs --rows DIR/samples.csv: its samples' draws come from the estimator's chains, "
                            "and the rows carry them");
  std::size_t c = 0;
  if (!args.controller.empty()) {
    const std::optional<std::size_t> chosen = spec.find_contender(args.controller);
    if (!chosen)
      throw SpecError("/controllers", "--controller " + args.controller + " is not one of the campaign's controllers");
    c = *chosen;
  } else if (spec.controllers.size() != 1) {
    throw SpecError("", std::string("--replay of a ") + method + " campaign needs --controller: each controller has its own rows");
  }
  if (args.format != "json" && args.format != "csv")
    throw SpecError("", "--format must be json or csv, got '" + args.format + "'");
  const std::string text = read_file_text(args.rows, "", "samples file (--rows)", std::size_t{4} << 30);
  const SampleRow found = find_sample_row(spec, text, *args.replay, spec.controllers[c].name);
  ReliabilityRow row;
  row.index = found.index;
  row.level = found.level;
  row.codes = found.codes;
  SimOptions options;
  options.record_trace = !args.trace.empty();
  SimResult result;
  try {
    const Scenario s = campaign_scenario_for(sample_scenario(spec, row.codes.data(), 0), spec.controllers[c]);
    result = simulate_validated(s, options);  // sample_scenario validated it
    row.run.metrics = result.metrics;
  } catch (const std::exception& e) {
    row.run.error = message_of(e);
  }
  if (args.format == "csv") {
    std::cout << samples_csv_header(spec) << reliability_row_csv(spec, c, row);  // the campaign's columns
  } else {
    CampaignSpec one = spec;
    one.controllers = {spec.controllers[c]};
    SampleOutcome sample;
    sample.index = row.index;
    sample.codes = row.codes;
    sample.runs = {row.run};
    nlohmann::json j = sample_json(one, sample);
    j["level"] = row.level;
    std::cout << json_text(j, 2) << "\n";
  }
  if (!args.trace.empty()) {
    if (!row.run.ok()) {
      std::cerr << "ftclab: sample " << row.index << " has no trace: " << row.run.error << "\n";
      return kExitFailure;
    }
    write_file_atomic(args.trace, trace_to_csv(result.trace));
  }
  return kExitOk;
}

int replay(const McArgs& args, CampaignSpec spec) {
  const long long i = *args.replay;
  if (i < 0 || i >= spec.samples)
    throw SpecError("", "--replay " + std::to_string(i) + ": the campaign has samples 0 to " +
                            std::to_string(spec.samples - 1));
  if (spec.estimator.reliability()) return replay_row(args, spec);
  if (!args.controller.empty()) {
    const std::optional<std::size_t> chosen = spec.find_contender(args.controller);
    if (!chosen)
      throw SpecError("/controllers", "--controller " + args.controller + " is not one of the campaign's controllers");
    spec.controllers = {spec.controllers[*chosen]};  // the draws do not depend on the controllers
  }
  if (!args.trace.empty() && spec.controllers.size() != 1)
    throw SpecError("", "--trace needs --controller when the campaign has several controllers");
  if (args.format != "json" && args.format != "csv")
    throw SpecError("", "--format must be json or csv, got '" + args.format + "'");

  const Sampler sampler = campaign_sampler(spec);
  SimOptions options;
  options.record_trace = !args.trace.empty();
  std::vector<SimResult> results;
  const SampleOutcome sample = run_sample(spec, sampler, i, options, {}, &results);
  if (args.format == "csv") std::cout << samples_csv_header(spec) << sample_csv_rows(spec, sample);
  else std::cout << json_text(sample_json(spec, sample), 2) << "\n";
  if (!args.trace.empty()) {
    if (!sample.runs[0].ok()) {
      std::cerr << "ftclab: sample " << i << " has no trace: " << sample.runs[0].error << "\n";
      return kExitFailure;
    }
    write_file_atomic(args.trace, trace_to_csv(results[0].trace));
  }
  return kExitOk;
}

int campaign(const McArgs& args, const CampaignSpec& spec) {
  const std::optional<Shard> shard = args.shard.empty() ? std::nullopt : std::optional(parse_shard(args.shard));
  if (shard && spec.estimator.reliability())
    throw SpecError("/estimator/method", std::string("--shard cannot split a ") + to_string(spec.estimator.method) +
                                             " estimator: its levels run one after another (run it whole, or under mpirun)");
  if (shard && process_ranks())
    throw SpecError("", "--shard splits a campaign without MPI: under mpirun the ranks split it already");
  if (process_ranks()) {
    nlohmann::json same = campaign_to_json(spec);
    same.erase("threads");
    require_same_on_every_rank(json_text(same), "campaign spec");
  }
  const bool root = is_root_process();
  ProgressPrinter printer(5.0);
  RunOptions options;
  options.cancel = &stop_requested();
  options.shard = shard;
  options.ranks = process_ranks();
  if (!args.quiet && root) options.progress = [&printer](const CampaignProgress& p) { printer(p); };
  CampaignResult result;
  {
    const StopSignals signals;
    result = run_campaign(spec, options);
  }
  const int code = result.partial() ? kExitInterrupted : kExitOk;
  if (!root) return code;
  const char* partial = result.partial() ? " (partial: interrupted)" : "";
  if (shard) {
    write_shard_outputs(args.out, result, *shard);
    std::cout << "shard " << args.shard << ": " << result.brief() << "\n";
    std::cout << "wrote " << args.out << "/shard.json, shard.bin and samples.csv" << partial << "\n";
    return code;
  }
  const nlohmann::json summary = write_campaign_outputs(args.out, result);
  std::cout << summary_table(summary) << "\n" << result.brief() << "\n";
  std::cout << "wrote " << args.out << "/samples.csv and " << args.out << "/summary.json" << partial << "\n";
  return code;
}

}  // namespace

Action add_mc_command(CLI::App& app) {
  auto args = std::make_shared<McArgs>();
  CLI::App* sub = app.add_subcommand("mc", "Run a Monte-Carlo robustness campaign (or replay one of its samples)");
  sub->add_option("spec", args->spec_file, "Campaign JSON file")->required();
  sub->add_option("--samples", args->samples, "Override the number of samples");
  sub->add_option("--threads", args->threads, "Override the number of threads (0: all cores)");
  sub->add_option("--seed", args->seed, "Override the campaign seed");
  sub->add_option("--set", args->sets,
                  "Override a field of the campaign document: /json/pointer=JSON (repeatable; /scenario/..., /controllers/1/gains/kp)");
  sub->add_option("--out", args->out, "Output folder for samples.csv and summary.json")->capture_default_str();
  sub->add_flag("--quiet", args->quiet, "No progress on stderr");
  auto* shard_opt = sub->add_option("--shard", args->shard,
                                    "Run only shard i of N (samples with index i mod N) for ftclab merge; as i/N");
  auto* replay_opt = sub->add_option("--replay", args->replay, "Run only sample I and print its metrics")->excludes(shard_opt);
  sub->add_option("--controller", args->controller, "With --replay: only this controller")->needs(replay_opt);
  sub->add_option("--trace", args->trace, "With --replay: write the run's time series to this CSV file")->needs(replay_opt);
  sub->add_option("--rows", args->rows,
                  "With --replay of a subset or importance campaign: its samples.csv, whose row holds the sample's draws")
      ->needs(replay_opt);
  sub->add_option("--format", args->format, "With --replay: json (default) or csv (the rows as in samples.csv)")
      ->needs(replay_opt);
  return [args] {
    const CampaignSpec spec = load_spec(*args);
    if (args->replay && process_ranks())
      throw SpecError("", "--replay runs one sample: run it without mpirun");
    return args->replay ? replay(*args, spec) : campaign(*args, spec);
  };
}

}  // namespace ftclab::cli
