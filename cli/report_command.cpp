// ftclab report RESULT_DIR [--out report.html] [--web DIR]
// One self-contained HTML file of a result folder (or a scenario file): the
// results page's view of the job, with its spec, requirement, verdict, tables
// and figures, that opens offline (server/report.hpp, docs/web.md).
#include <cstdio>
#include <filesystem>

#include "cli/commands.hpp"
#include "cli/result_folder.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"
#include "server/http_api.hpp"
#include "server/jobs.hpp"
#include "server/report.hpp"

namespace ftclab::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string path;
  std::string out;
  std::string web;
};

// RESULT_DIR/report.html, or SCENARIO-report.html beside a scenario file.
std::string default_out(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) return (p / "report.html").string();
  return (p.parent_path() / (p.stem().string() + "-report.html")).string();
}

int run(const ReportArgs& args) {
  ResultFolder folder = read_result_folder(args.path);
  // The template beside the results page that `ftclab serve` would serve.
  const std::string web = args.web.empty() ? server::default_web_dir() : args.web;
  const std::string template_file = server::report_template_path(web);
  if (template_file.empty()) {
    if (!args.web.empty()) throw SpecError("", "--web " + args.web + ": has no report.html (the results page's build, web/build.mjs, writes it)");
    throw std::runtime_error("no results page found, whose report.html is the report's template: build web/ (cmake) or pass --web DIR");
  }
  server::ReplayCache cache;
  server::add_report_traces(folder.inputs, folder.job, server::Limits{}, cache);
  if (folder.job.kind == server::JobKind::simulate) {
    const auto run = folder.inputs.traces.find("0|");
    if (run == folder.inputs.traces.end())
      throw std::runtime_error("the scenario did not run: " + folder.inputs.omitted.value("sample 0|", std::string("no trace")));
    folder.inputs.result = {{"metrics", (*run)["metrics"]}};
  }
  const std::string html = server::report_html(read_file_text(template_file, "", "report template"), folder.inputs);
  const std::string out = args.out.empty() ? default_out(args.path) : args.out;
  write_file_atomic(out, html);
  std::printf("wrote %s (%s report, %zu replay%s, %.1f MiB)\n", out.c_str(), server::to_string(folder.job.kind),
              folder.inputs.traces.size(), folder.inputs.traces.size() == 1 ? "" : "s", static_cast<double>(html.size()) / (1 << 20));
  for (const auto& [what, why] : folder.inputs.omitted.items())
    std::fprintf(stderr, "ftclab report: not in the report: %s: %s\n", what.c_str(), why.get<std::string>().c_str());
  return kExitOk;
}

}  // namespace

Action add_report_command(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand("report", "Write one self-contained HTML report of a result folder (opens offline)");
  sub->add_option("RESULT_DIR", args->path,
                  "A folder written by ftclab mc, tune, compare or falsify (--out), or a scenario file for one run")->required();
  sub->add_option("--out", args->out, "The HTML file to write (default: RESULT_DIR/report.html)");
  sub->add_option("--web", args->web, "Folder of the results page, whose report.html is the template (default: the built web page)");
  return [args] { return run(*args); };
}

}  // namespace ftclab::cli
