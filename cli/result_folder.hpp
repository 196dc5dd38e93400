// A result folder as `ftclab mc`, `tune`, `compare` or `falsify` writes it (or
// a scenario file, for one run), read as the job it would be in the service:
// its record and the documents the results page would ask the service for.
#pragma once

#include <string>

#include "server/job_store.hpp"
#include "server/report.hpp"

namespace ftclab::cli {

struct ResultFolder {
  server::JobRecord job;         // kind and normalised spec (for the replays)
  server::ReportInputs inputs;   // the job document, result, CSVs
};

// The kind is told by the files: summary.json is a campaign; result.json with
// "contenders" a comparison, with "worst" and "nominal" a falsification,
// otherwise a tuning run; a file is a scenario, whose result (its metrics)
// comes with its replay. A compare folder's history-<controller>.csv files
// become the service's one history.csv. Throws SpecError for a missing path,
// a folder without those files, or a document that does not read.
ResultFolder read_result_folder(const std::string& path);

// The service's compare history.csv (contender,evaluation,[round,]objective,
// feasible,success_rate,seconds) from each contender's tune history CSV.
std::string compare_history_from_tune_csvs(const std::vector<std::pair<std::string, std::string>>& contender_csvs);

}  // namespace ftclab::cli
