// ftclab reproduce [--out DIR]: the source paper's 3 scenarios x 3 controllers.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "core/reproduce/paper.hpp"
#include "core/sim/metrics.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_text.hpp"

namespace ftclab::cli {
namespace {

std::string format_error(const Metrics& m) {
  if (m.diverged) return "diverged";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", m.max_error_after_settle);
  return buf;
}

void print_table(const std::vector<PaperRun>& runs) {
  std::printf("%-8s %-6s %-13s %-13s %-8s %-28s %s\n", "scenario", "ctrl", "max_err [rad]", "rms_err [rad]",
              "success", "source claims", "agrees");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PaperRun& r = runs[i];
    const Metrics& m = r.result.metrics;
    std::printf("%-8s %-6s %-13s %-13.3e %-8s %-28s %s\n", r.scenario.c_str(), r.controller.c_str(),
                format_error(m).c_str(), m.rms_error_after_settle, m.success ? "yes" : "no",
                paper_claim(r.scenario, r.controller).c_str(), paper_claim_holds(runs, i) ? "yes" : "NO");
  }
}

int run(const std::string& out) {
  const std::vector<PaperRun> runs = run_paper_reproduction(true);
  nlohmann::json summary = nlohmann::json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PaperRun& r = runs[i];
    const std::string trace_file = r.scenario + "-" + r.controller + ".csv";
    write_file_atomic((std::filesystem::path(out) / trace_file).string(), trace_to_csv(r.result.trace));
    summary.push_back({{"scenario", r.scenario},
                       {"controller", r.controller},
                       {"metrics", metrics_to_json(r.result.metrics)},
                       {"source_claim", paper_claim(r.scenario, r.controller)},
                       {"claim_holds", paper_claim_holds(runs, i)},
                       {"trace", trace_file}});
  }
  write_file_atomic((std::filesystem::path(out) / "summary.json").string(), json_text(summary, 2) + "\n");
  print_table(runs);
  std::printf("\nwrote %s/summary.json and one trace CSV per run\n", out.c_str());
  return kExitOk;
}

}  // namespace

Action add_reproduce_command(CLI::App& app) {
  auto out = std::make_shared<std::string>("ftclab-reproduction");
  CLI::App* sub = app.add_subcommand("reproduce", "Run the source paper's 3 scenarios x 3 controllers and compare");
  sub->add_option("--out", *out, "Output folder for summary.json and the traces")->capture_default_str();
  return [out] { return run(*out); };
}

}  // namespace ftclab::cli
