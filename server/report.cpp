#include "server/report.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/registry_document.hpp"
#include "core/util/json_text.hpp"
#include "server/document_schemas.hpp"

#ifndef FTCLAB_VERSION
#define FTCLAB_VERSION "0.0.0"
#endif

namespace ftclab::server {

using nlohmann::json;

namespace {

// The data element as web/build.mjs leaves it in the template (checked there: exactly once).
constexpr std::string_view kSlotOpen = "<script id=\"ftclab-report-data\" type=\"application/json\">";
constexpr std::string_view kSlotEmpty = "null</script>";

// The `every` that keeps a trace of `s` within kReportTraceRows rows (0: its own record_every does).
int report_every(const Scenario& s) {
  const long long steps = s.steps();
  const long long every = std::max(1, s.simulation.record_every);
  if (steps / every + 2 <= kReportTraceRows) return 0;
  return static_cast<int>((steps + kReportTraceRows - 3) / (kReportTraceRows - 2));
}

std::string trace_key(const std::string& sample, const std::string& controller) { return sample + "|" + controller; }
std::string trace_key(long long sample, const std::string& controller) { return trace_key(std::to_string(sample), controller); }

// A falsify report's runs of its worst cases (the search's, random sampling's):
// each the spec's scenario with the case's box values, as the page's "Simulate
// the worst case" submits it, run as that simulate job's replay would be.
void add_case_traces(ReportInputs& in, const Limits& limits, ReplayCache& cache) {
  const json& result = in.result;
  const json& spec = result.value("spec", json::object());
  if (!spec.contains("scenario") || !spec.contains("box")) return;
  const json none = json::object();
  const json& random = result.contains("random_sampling") ? result.at("random_sampling") : none;
  const std::pair<const char*, const json&> cases[] = {{kReportSearchWorst, result.contains("worst") ? result.at("worst") : none},
                                                       {kReportRandomWorst, random.contains("worst") ? random.at("worst") : none}};
  for (const auto& [name, c] : cases) {
    if (!c.value("found", false)) continue;
    try {
      json scenario = spec.at("scenario");
      for (const json& b : spec.at("box")) {
        const std::string path = b.at("path").get<std::string>();
        scenario[json::json_pointer(path)] = c.at("values").at(path);
      }
      JobRecord run;
      run.kind = JobKind::simulate;
      run.spec = scenario.dump();
      json trace = replay_trace(run, 0, "", report_every(scenario_from_json(scenario)), limits, cache);
      trace["values"] = c.at("values");
      in.traces[trace_key(name, "")] = std::move(trace);
    } catch (const ApiError& e) {
      in.omitted[std::string("case ") + name] = e.message();
    } catch (const std::exception& e) {
      in.omitted[std::string("case ") + name] = e.what();
    }
  }
}

}  // namespace

std::string report_template_path(const std::string& web_dir) {
  if (web_dir.empty()) return "";
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::path(web_dir) / "report.html";
  return std::filesystem::is_regular_file(file, ec) ? file.string() : "";
}

void add_report_traces(ReportInputs& in, const JobRecord& job, const Limits& limits, ReplayCache& cache) {
  std::vector<std::pair<long long, std::string>> wanted;
  int every = 0;
  if (job.kind == JobKind::falsify) {
    add_case_traces(in, limits, cache);
    return;
  }
  if (job.kind == JobKind::simulate) {
    every = report_every(scenario_from_json(json::parse(job.spec)));
    wanted.emplace_back(0, "");
  } else if (job.kind == JobKind::montecarlo) {
    const CampaignSpec spec = campaign_from_json(json::parse(job.spec));
    if (spec.estimator.reliability()) {
      in.omitted["replays"] = "a subset or importance-sampling campaign's samples are replayed by `ftclab mc --replay`";
      return;
    }
    every = report_every(scenario_from_json(spec.scenario));
    const json& controllers = in.result.value("controllers", json::object());
    for (const auto& [name, c] : controllers.items()) {
      const json& worst = c.value("worst", json::array());
      for (std::size_t k = 0; k < worst.size() && k < static_cast<std::size_t>(kReportReplaysPerController); ++k)
        if (worst[k].contains("sample")) wanted.emplace_back(worst[k]["sample"].get<long long>(), name);
    }
  }
  for (const auto& [sample, controller] : wanted) {
    try {
      in.traces[trace_key(sample, controller)] = replay_trace(job, sample, controller, every, limits, cache);
    } catch (const ApiError& e) {
      in.omitted["sample " + trace_key(sample, controller)] = e.message();
    } catch (const std::exception& e) {
      in.omitted["sample " + trace_key(sample, controller)] = e.what();
    }
  }
}

void add_report_csv(ReportInputs& in, std::optional<std::string>& slot, const std::string& name, std::string csv) {
  if (csv.size() > kReportMaxCsvBytes) {
    in.omitted[name] = "it has " + std::to_string(csv.size() >> 20) + " MiB, more than a report holds (" +
                       std::to_string(kReportMaxCsvBytes >> 20) + " MiB): download it from ftclab";
    return;
  }
  slot = std::move(csv);
}

std::string script_json(const json& doc) {
  const std::string text = json_text(doc);
  std::string out;
  out.reserve(text.size() + text.size() / 64);
  for (const char ch : text) {
    switch (ch) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string report_html(const std::string& template_text, const ReportInputs& in) {
  const std::size_t at = template_text.find(std::string(kSlotOpen) + std::string(kSlotEmpty));
  if (at == std::string::npos)
    throw std::runtime_error("the report template has no data element (rebuild the results page: web/build.mjs)");
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  json data = {{"job", in.job},
               {"result", in.result},
               {"traces", in.traces},
               {"omitted", in.omitted},
               {"controllers", registry_document()},
               {"scenario_schema", document_schema("scenario").value_or(json())},  // the fields' units
               {"generated", {{"by", std::string("ftclab ") + FTCLAB_VERSION}, {"at", iso8601(now)}, {"from", in.from}}}};
  if (in.samples_csv) data["samples_csv"] = *in.samples_csv;
  if (in.history_csv) data["history_csv"] = *in.history_csv;
  const std::string payload = script_json(data);
  std::string out;
  out.reserve(template_text.size() + payload.size());
  out.append(template_text, 0, at + kSlotOpen.size());
  out += payload;
  out += "</script>";
  out.append(template_text, at + kSlotOpen.size() + kSlotEmpty.size());
  return out;
}

}  // namespace ftclab::server
