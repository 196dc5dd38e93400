#include "cli/result_folder.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"
#include "core/util/json_text.hpp"

namespace ftclab::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// A CSV the report holds when it is not too large (else said in inputs.omitted).
void read_csv(server::ReportInputs& in, std::optional<std::string>& slot, const fs::path& file, const std::string& name) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    in.omitted[name] = "the folder has no " + file.filename().string();
    return;
  }
  const auto size = fs::file_size(file, ec);
  if (!ec && size > server::kReportMaxCsvBytes) {
    in.omitted[name] = "it has " + std::to_string(size >> 20) + " MiB, more than a report holds (" +
                       std::to_string(server::kReportMaxCsvBytes >> 20) + " MiB)";
    return;
  }
  server::add_report_csv(in, slot, name, read_file_text(file.string(), "", name, server::kReportMaxCsvBytes));
}

const json& spec_of(const json& result, const fs::path& file) {
  const auto it = result.find("spec");
  if (it == result.end() || !it->is_object())
    throw SpecError("", file.string() + ": has no \"spec\" object: not a result of this ftclab");
  return *it;
}

}  // namespace

std::string compare_history_from_tune_csvs(const std::vector<std::pair<std::string, std::string>>& contender_csvs) {
  std::vector<std::string> columns;
  std::string rows;
  for (const auto& [contender, csv] : contender_csvs) {
    std::istringstream in(csv);
    std::string line;
    if (!std::getline(in, line)) continue;
    const std::vector<std::string> header = split_csv_line(line);
    const auto index = [&](const std::string& name) {
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return static_cast<int>(i);
      return -1;
    };
    if (columns.empty() && index("generation") >= 0) {
      // Pareto histories (compare with "objectives"): every column but the gains, as the service's history.
      columns = {"evaluation", "generation"};
      bool after_gains = false;
      for (const std::string& c : header) {
        after_gains = after_gains || c.rfind("objective", 0) == 0;
        if (after_gains) columns.push_back(c);
      }
    }
    if (columns.empty()) {
      columns = {"evaluation"};
      if (index("round") >= 0) columns.push_back("round");
      for (const char* c : {"objective", "feasible", "success_rate", "seconds"}) columns.emplace_back(c);
    }
    std::vector<int> at;
    for (const std::string& c : columns) at.push_back(index(c));
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const std::vector<std::string> cells = split_csv_line(line);
      rows += contender;
      for (const int i : at) rows += "," + (i >= 0 && i < static_cast<int>(cells.size()) ? cells[i] : std::string());
      rows += '\n';
    }
  }
  if (columns.empty()) return "";
  std::string out = "contender";
  for (const std::string& c : columns) out += "," + c;
  return out + '\n' + rows;
}

ResultFolder read_result_folder(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (path.empty() || !fs::exists(p, ec))
    throw SpecError("", path + ": no such folder (a result folder of ftclab mc, tune, compare or falsify, or a scenario file)");
  ResultFolder out;
  server::JobRecord& job = out.job;
  server::ReportInputs& in = out.inputs;
  json spec;
  fs::path result_file;  // the document whose writing ended the run
  if (fs::is_directory(p, ec)) {
    const fs::path summary = p / "summary.json", result = p / "result.json";
    if (fs::is_regular_file(summary, ec)) {
      job.kind = server::JobKind::montecarlo;
      result_file = summary;
      in.result = read_json_file(summary.string(), "", "campaign summary");
      spec = spec_of(in.result, summary);
      read_csv(in, in.samples_csv, p / "samples.csv", "samples.csv");
    } else if (fs::is_regular_file(result, ec)) {
      result_file = result;
      in.result = read_json_file(result.string(), "", "result document");
      if (!in.result.is_object()) throw SpecError("", result.string() + ": is not a JSON object");
      spec = spec_of(in.result, result);
      if (in.result.contains("contenders")) {
        job.kind = server::JobKind::compare;
        std::vector<std::pair<std::string, std::string>> csvs;
        for (const json& c : in.result["contenders"]) {
          const std::string name = c.value("controller", "");
          const fs::path file = p / ("history-" + name + ".csv");
          if (!name.empty() && fs::is_regular_file(file, ec))
            csvs.emplace_back(name, read_file_text(file.string(), "", "history file", server::kReportMaxCsvBytes));
        }
        if (csvs.empty()) in.omitted["history.csv"] = "the folder has no history-<controller>.csv";
        else server::add_report_csv(in, in.history_csv, "history.csv", compare_history_from_tune_csvs(csvs));
      } else {
        job.kind = in.result.contains("worst") && in.result.contains("nominal") ? server::JobKind::falsify : server::JobKind::tune;
        read_csv(in, in.history_csv, p / "history.csv", "history.csv");
      }
    } else {
      throw SpecError("", path + ": holds neither summary.json (ftclab mc --out) nor result.json (ftclab tune, compare or falsify --out)");
    }
  } else {
    // One run: the scenario normalised as the service stores a simulate job's spec.
    job.kind = server::JobKind::simulate;
    spec = scenario_to_json(scenario_from_json(read_scenario_document(path)));
  }
  job.spec = json_text(spec);
  job.status = server::JobStatus::succeeded;
  job.has_result = true;
  const fs::path absolute = fs::absolute(p, ec).lexically_normal();
  std::string id = (absolute.has_filename() ? absolute : absolute.parent_path()).filename().string();
  if (job.kind == server::JobKind::simulate) id = fs::path(id).stem().string();
  // The work done and the times, as far as the folder tells them: the result
  // file was written when the run finished, its wall time before that.
  const json r = in.result.is_object() ? in.result : json::object();  // a scenario's result comes with its run
  const long long done = r.value("samples_run", r.value("evaluations", 1LL));
  const long long total = r.value("samples_requested", done);
  const double wall = r.value("wall_time_s", r.value("wall_s", std::nan("")));
  double finished = std::nan("");
  if (!result_file.empty()) {
    const auto written = fs::last_write_time(result_file, ec);
    if (!ec)
      finished = std::chrono::duration<double>(
                     std::chrono::file_clock::to_sys(written).time_since_epoch()).count();
  }
  const auto time = [](double t) { return std::isfinite(t) ? json(server::iso8601(t)) : json(nullptr); };
  in.job = {{"id", id},
            {"kind", server::to_string(job.kind)},
            {"name", ""},
            {"status", "succeeded"},
            {"progress", {{"done", done}, {"total", total}, {"fraction", total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0},
                          {"rate", nullptr}, {"eta_seconds", 0.0}, {"unit", server::work_unit(job.kind)}}},
            {"created_at", nullptr},
            {"started_at", time(finished - wall)},
            {"finished_at", time(finished)},
            {"error", nullptr},
            {"brief", ""},
            {"has_result", true},
            {"spec", spec}};
  in.from = (fs::is_directory(p, ec) ? "folder " : "scenario file ") + path;
  return out;
}

}  // namespace ftclab::cli
