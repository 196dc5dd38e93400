// A job's report file: one self-contained HTML file (docs/web.md, "Report
// file") that shows the job's view as the results page does, with no server.
// The page's build writes the template (web/build.mjs: report.html beside
// index.html, with the page's CSS, plotly and view modules inlined); this
// writer puts the job's documents into its data element. `ftclab report` and
// GET /api/v1/jobs/{id}/report.html both fill it here.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "server/job_store.hpp"
#include "server/jobs.hpp"

namespace ftclab::server {

// What the results page reads from the API for one job, held by the report.
struct ReportInputs {
  nlohmann::json job;     // as GET /api/v1/jobs/{id} answers it, with its spec
  nlohmann::json result;  // the result document (summary.json, result.json, {"metrics"})
  std::optional<std::string> samples_csv;  // montecarlo
  std::optional<std::string> history_csv;  // tune, compare, falsify: the service's history.csv
  nlohmann::json traces = nlohmann::json::object();   // "sample|controller" (a falsify job's: "case|") -> trace document (replay_trace)
  nlohmann::json omitted = nlohmann::json::object();  // document name -> why the report does not hold it
  std::string from;  // where the documents came from, said in the report ("folder ftclab-mc")
};

// Replays a report holds: per controller of a campaign, its first worst
// samples (the worst-samples table's first rows), each with at most
// kReportTraceRows rows (record_every raised to fit; the dynamics do not
// depend on it). A simulate job's run is its sample 0; a falsify job's are
// its two worst cases, under these names (traces "worst|", "random_worst|").
inline constexpr int kReportReplaysPerController = 3;
inline constexpr const char* kReportSearchWorst = "worst";
inline constexpr const char* kReportRandomWorst = "random_worst";
inline constexpr long long kReportTraceRows = 1500;
// A CSV larger than this is left out of the report (said in it): a file for
// e-mail, not an archive.
inline constexpr std::size_t kReportMaxCsvBytes = std::size_t{32} << 20;

// The template beside the results page: `web_dir`/report.html ("" when
// `web_dir` is empty or has none).
std::string report_template_path(const std::string& web_dir);

// Adds the replays the report holds to `in.traces` (see above). A replay that
// fails is left out and said in `in.omitted`: the rest of the report stands.
void add_report_traces(ReportInputs& in, const JobRecord& job, const Limits& limits, ReplayCache& cache);

// `csv` when it fits the report, else nullopt and the reason in in.omitted[name].
void add_report_csv(ReportInputs& in, std::optional<std::string>& slot, const std::string& name, std::string csv);

// The report: `template_text` with the inputs (and the controller registry,
// and who made it when) in its data element. Throws std::runtime_error when
// the template has no data element.
std::string report_html(const std::string& template_text, const ReportInputs& in);

// `doc` as the text of a <script type="application/json"> element: compact
// JSON with <, > and & written as \u escapes, so that no string in it (a job
// name holding "</script>") can end the element.
std::string script_json(const nlohmann::json& doc);

}  // namespace ftclab::server
