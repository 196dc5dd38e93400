// Without the optimizer: tune, compare and falsify are refused by name at validation.
#include "server/optimizer_jobs.hpp"

namespace ftclab::server {

bool optimizer_available() { return false; }

std::optional<nlohmann::json> optimizer_document_schema(const std::string&) { return std::nullopt; }

NormalisedSpec normalise_optimizer_spec(JobKind kind, const nlohmann::json&, const Limits&) {
  throw SpecError("", std::string(to_string(kind)) + " jobs are not available in this build");
}

JobOutcome run_optimizer_job(const JobRecord& job, JobStore&, JobControl&, const RunSettings&) {
  return {JobStatus::failed, "", "", {"unavailable", std::string(to_string(job.kind)) + " jobs are not available in this build", ""}};
}

}  // namespace ftclab::server
