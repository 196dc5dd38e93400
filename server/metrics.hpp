// Service counters and their Prometheus text exposition (GET /metrics).
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>

#include "server/job_store.hpp"

namespace ftclab::server {

class ServiceMetrics {
 public:
  ServiceMetrics();

  // Simulations finished (by jobs and by trace replays).
  void add_simulations(long long n);
  long long simulations() const { return simulations_.load(); }
  // Over the last `kWindow` whole seconds.
  double simulations_per_second();

  void count_request(int status);
  void count_submitted() { submitted_.fetch_add(1); }

  struct Gauges {
    std::map<JobStatus, long long> jobs;  // by state, from the store
    int workers = 0, workers_busy = 0;
    int queue_limit = 0;
  };
  // text/plain; version=0.0.4
  std::string render(const Gauges& g);

  static constexpr int kWindow = 10;

 private:
  using Clock = std::chrono::steady_clock;
  long long second_now() const;
  std::atomic<long long> simulations_{0};
  std::atomic<long long> submitted_{0};
  Clock::time_point start_;
  std::mutex mutex_;
  // Simulations finished in each of the last 64 seconds (slot = second % 64).
  std::array<long long, 64> bucket_count_{};
  std::array<long long, 64> bucket_second_{};
  std::map<int, long long> requests_;  // by HTTP status
};

}  // namespace ftclab::server
