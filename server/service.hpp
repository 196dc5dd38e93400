// What the HTTP handlers share: the options, the store, the workers, the
// page's files and the counters of one running service (held by Server).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>

#include "server/http_api.hpp"
#include "server/job_store.hpp"
#include "server/jobs.hpp"
#include "server/metrics.hpp"
#include "server/static_files.hpp"
#include "server/worker_pool.hpp"

namespace ftclab::server {

struct Service {
  Service(const ServerOptions& o, const std::string& db_file);

  ServerOptions options;
  std::unique_ptr<SlurmClient> slurm;  // with --executor slurm
  ServiceMetrics metrics;
  JobStore store;
  WorkerPool pool;
  StaticFiles web;
  ReplayCache replays;
  std::atomic<int> replays_running{0};
  std::chrono::steady_clock::time_point started;
};

}  // namespace ftclab::server
