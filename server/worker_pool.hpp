// Worker threads that take queued jobs from the store, oldest first, and run
// them (OpenMP inside a campaign). HTTP handlers only talk to the pool
// through cancel(), live() and notify(): they never wait for a simulation.
#pragma once

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "server/job_store.hpp"
#include "server/jobs.hpp"

namespace ftclab::server {

class WorkerPool {
 public:
  WorkerPool(JobStore& store, RunSettings settings, int workers);
  ~WorkerPool();  // stop()
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void start();
  // Stops taking jobs and stops the running ones at their next check: a
  // campaign keeps its stored rows and goes back to the queue (it resumes at
  // the next start), a tuning run is marked interrupted. Joins the workers.
  void stop();
  // A job was queued.
  void notify();

  enum class Cancel { cancelled, requested, not_active };
  // queued: cancelled now; running: asked to stop (the worker records the
  // outcome); otherwise not_active.
  Cancel cancel(long long id);

  // A running job's live progress.
  std::optional<JobControl::Snapshot> live(long long id);
  bool cancel_requested(long long id);

  int workers() const { return static_cast<int>(count_); }
  int busy();

 private:
  void loop();

  JobStore& store_;
  RunSettings settings_;
  std::size_t count_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::mutex stop_mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool pending_ = false;
  std::map<long long, std::shared_ptr<JobControl>> running_;
};

}  // namespace ftclab::server
