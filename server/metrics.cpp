#include "server/metrics.hpp"

#include <cstdio>

namespace ftclab::server {

ServiceMetrics::ServiceMetrics() : start_(Clock::now()) { bucket_second_.fill(-1); }

long long ServiceMetrics::second_now() const {
  return std::chrono::duration_cast<std::chrono::seconds>(Clock::now() - start_).count();
}

void ServiceMetrics::add_simulations(long long n) {
  simulations_.fetch_add(n);
  const long long s = second_now();
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto slot = static_cast<std::size_t>(s % 64);
  if (bucket_second_[slot] != s) {
    bucket_second_[slot] = s;
    bucket_count_[slot] = 0;
  }
  bucket_count_[slot] += n;
}

double ServiceMetrics::simulations_per_second() {
  const long long now = second_now();
  const std::lock_guard<std::mutex> lock(mutex_);
  long long sum = 0;
  // The current second is still filling: the window is the kWindow before it
  // (or the seconds since the start, when fewer).
  const long long first = std::max(0LL, now - kWindow);
  for (long long s = first; s < now; ++s) {
    const auto slot = static_cast<std::size_t>(s % 64);
    if (bucket_second_[slot] == s) sum += bucket_count_[slot];
  }
  const long long span = now - first;
  return span > 0 ? static_cast<double>(sum) / static_cast<double>(span) : 0.0;
}

void ServiceMetrics::count_request(int status) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[status];
}

std::string ServiceMetrics::render(const Gauges& g) {
  std::string out;
  char line[256];
  const auto metric = [&](const char* name, const char* type, const char* help) {
    std::snprintf(line, sizeof line, "# HELP %s %s\n# TYPE %s %s\n", name, help, name, type);
    out += line;
  };
  metric("ftclab_jobs", "gauge", "Jobs in the store by state.");
  for (JobStatus s : all_statuses()) {
    const auto it = g.jobs.find(s);
    std::snprintf(line, sizeof line, "ftclab_jobs{state=\"%s\"} %lld\n", to_string(s), it == g.jobs.end() ? 0LL : it->second);
    out += line;
  }
  metric("ftclab_jobs_submitted_total", "counter", "Jobs accepted by POST /api/v1/jobs since the server started.");
  std::snprintf(line, sizeof line, "ftclab_jobs_submitted_total %lld\n", submitted_.load());
  out += line;
  metric("ftclab_simulations_total", "counter", "Closed-loop simulations run since the server started (jobs and trace replays).");
  std::snprintf(line, sizeof line, "ftclab_simulations_total %lld\n", simulations_.load());
  out += line;
  metric("ftclab_simulations_per_second", "gauge", "Simulations per second over the last 10 s.");
  std::snprintf(line, sizeof line, "ftclab_simulations_per_second %.6g\n", simulations_per_second());
  out += line;
  metric("ftclab_workers", "gauge", "Worker threads.");
  std::snprintf(line, sizeof line, "ftclab_workers %d\n", g.workers);
  out += line;
  metric("ftclab_workers_busy", "gauge", "Workers running a job.");
  std::snprintf(line, sizeof line, "ftclab_workers_busy %d\n", g.workers_busy);
  out += line;
  metric("ftclab_queue_limit", "gauge", "Queued jobs accepted at most (429 above).");
  std::snprintf(line, sizeof line, "ftclab_queue_limit %d\n", g.queue_limit);
  out += line;
  metric("ftclab_uptime_seconds", "gauge", "Seconds since the server started.");
  std::snprintf(line, sizeof line, "ftclab_uptime_seconds %.3f\n",
                std::chrono::duration<double>(Clock::now() - start_).count());
  out += line;
  metric("ftclab_http_requests_total", "counter", "HTTP requests answered, by status code.");
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [status, n] : requests_) {
    std::snprintf(line, sizeof line, "ftclab_http_requests_total{code=\"%d\"} %lld\n", status, n);
    out += line;
  }
  return out;
}

}  // namespace ftclab::server
