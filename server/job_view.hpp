// A job's JSON document, as GET /api/v1/jobs/{id} answers it: status,
// progress (live from the workers while it runs), times, error, links, and
// `unrecorded_end` while the store has not recorded the end of its work.
#pragma once

#include <nlohmann/json.hpp>

#include "server/job_store.hpp"
#include "server/worker_pool.hpp"

namespace ftclab::server {

// `detail`: with the normalised spec (the list leaves it out).
// A montecarlo job says where it runs: "executor": {"kind": "local"} or the
// Slurm jobs of slurm_executor_json.
nlohmann::json job_json(WorkerPool& pool, JobStore& store, const JobRecord& r, bool detail);

}  // namespace ftclab::server
