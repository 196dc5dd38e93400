#include "server/service.hpp"

#include <algorithm>
#include <thread>

namespace ftclab::server {

namespace {

RunSettings run_settings(const ServerOptions& o, ServiceMetrics& metrics, const SlurmClient* slurm) {
  RunSettings s;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  s.threads = o.job_threads > 0 ? o.job_threads : std::max(1, cores / std::max(1, o.workers));
  s.flush_seconds = o.flush_seconds;
  s.metrics = &metrics;
  s.slurm = slurm;
  s.end_refusals_before_failing = o.end_refusals_before_failing;
  s.data_dir = o.data_dir;
  return s;
}

}  // namespace

Service::Service(const ServerOptions& o, const std::string& db_file)
    : options(o),
      slurm(o.executor == "slurm" ? std::make_unique<SlurmClient>(o.slurm) : nullptr),
      store(db_file, StoreOptions{o.full_sync, o.accept_lost_jobs}),
      pool(store, run_settings(o, metrics, slurm.get()), o.workers),
      web(o.web_dir),
      started(std::chrono::steady_clock::now()) {}

}  // namespace ftclab::server
