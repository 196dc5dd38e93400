// A montecarlo job on Slurm (ftclab serve --executor slurm): a job array of
// shards (`ftclab mc SPEC --shard i/N`) and a merge job that depends on
// them (`ftclab merge`), in a folder of the shared workdir. The server
// follows them (progress as shards finish), resubmits a failed shard or
// merge by its index, and imports the merged rows into the store, so that
// the job's result and rows are those of a local run. The Slurm job ids and
// the folder are the job's "slurm" artifact: a server that stops or is
// killed re-attaches to them at its next start. docs/server.md, "Slurm executor".
#pragma once

#include <nlohmann/json.hpp>

#include "server/jobs.hpp"
#include "server/slurm_client.hpp"

namespace ftclab::server {

// `metrics` (may be null) counts the imported rows' simulations, as a local run counts its own.
JobOutcome run_montecarlo_on_slurm(const JobRecord& job, JobStore& store, JobControl& control,
                                   const SlurmClient& slurm, ServiceMetrics* metrics);

// The job document's "executor" for a job with a "slurm" artifact:
// {"kind": "slurm", "jobs": [ids], "workdir", "shards"}; null when it has none.
nlohmann::json slurm_executor_json(JobStore& store, long long job_id);

}  // namespace ftclab::server
