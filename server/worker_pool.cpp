#include "server/worker_pool.hpp"

#include <iostream>

namespace ftclab::server {

WorkerPool::WorkerPool(JobStore& store, RunSettings settings, int workers)
    : store_(store), settings_(settings), count_(static_cast<std::size_t>(std::max(1, workers))) {}

WorkerPool::~WorkerPool() { stop(); }

void WorkerPool::start() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!threads_.empty() || stopping_) return;
  for (std::size_t i = 0; i < count_; ++i) threads_.emplace_back([this] { loop(); });
}

void WorkerPool::stop() {
  const std::lock_guard<std::mutex> once(stop_mutex_);  // callers from several threads join once
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    for (auto& [id, control] : running_) {
      control->shutdown.store(true);
      control->stop.store(true);
    }
  }
  wake_.notify_all();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void WorkerPool::notify() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
  }
  wake_.notify_all();
}

WorkerPool::Cancel WorkerPool::cancel(long long id) {
  // Under the pool's lock, so that a job cannot be claimed between the two checks.
  const std::lock_guard<std::mutex> lock(mutex_);
  if (store_.cancel_queued(id)) return Cancel::cancelled;
  const auto it = running_.find(id);
  if (it == running_.end()) return Cancel::not_active;
  it->second->stop.store(true);
  return Cancel::requested;
}

std::optional<JobControl::Snapshot> WorkerPool::live(long long id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = running_.find(id);
  if (it == running_.end()) return std::nullopt;
  return it->second->snapshot();
}

bool WorkerPool::cancel_requested(long long id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = running_.find(id);
  return it != running_.end() && it->second->stop.load() && !it->second->shutdown.load();
}

int WorkerPool::busy() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(running_.size());
}

void WorkerPool::loop() {
  for (;;) {
    JobRecord job;
    std::shared_ptr<JobControl> control;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      for (;;) {
        if (stopping_) return;
        pending_ = false;
        std::optional<JobRecord> next;
        try {
          next = store_.claim_next();
        } catch (const std::exception& e) {
          std::cerr << "ftclab serve: cannot take a job from the store: " << e.what() << std::endl;
        }
        if (next) {
          job = std::move(*next);
          break;
        }
        // The timeout is a safety net; notify() wakes the workers at once.
        wake_.wait_for(lock, std::chrono::seconds(2), [this] { return stopping_ || pending_; });
      }
      control = std::make_shared<JobControl>(job.resumed_from, job.progress_total);
      running_[job.id] = control;
    }

    const JobOutcome out = run_job(job, store_, *control, settings_);

    const std::lock_guard<std::mutex> lock(mutex_);
    try {
      if (out.status == JobStatus::queued) store_.requeue_running(job.id);
      else store_.finish(job.id, out.status, out.result, out.brief, out.error, control->snapshot().done);
    } catch (const std::exception& e) {
      // The job stays `running` in the store; the next start recovers it.
      std::cerr << "ftclab serve: cannot record the end of job " << job.id << ": " << e.what() << std::endl;
    }
    running_.erase(job.id);
  }
}

}  // namespace ftclab::server
