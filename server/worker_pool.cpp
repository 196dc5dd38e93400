#include "server/worker_pool.hpp"

#include <iostream>
#include <thread>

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
  // A last attempt; what stays unrecorded is `running` in the store, which
  // the next start recovers (re-queued or interrupted, as after a crash).
  std::vector<long long> ids;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, end] : unrecorded_) ids.push_back(id);
  }
  for (const long long id : ids) record_unrecorded_end(id, Pace::now);
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, end] : unrecorded_)
    std::cerr << "ftclab serve: the end of job " << id << " (" << to_string(end.outcome.status)
              << ") is not recorded: the store refuses it (" << end.last_error << "); the next start recovers the job"
              << std::endl;
  unrecorded_.clear();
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
  if (unrecorded_.count(id)) return Cancel::ended_unrecorded;  // the store says running; the work is over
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

std::optional<WorkerPool::UnrecordedEnd> WorkerPool::unrecorded_end(long long id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = unrecorded_.find(id);
  if (it == unrecorded_.end()) return std::nullopt;
  return it->second;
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
        if (!unrecorded_.empty()) {
          lock.unlock();  // record_unrecorded_ends takes it per job
          record_unrecorded_ends();
          lock.lock();
          if (stopping_) return;
        }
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
        wake_.wait_for(lock, kWakeUp, [this] { return stopping_ || pending_; });
      }
      control = std::make_shared<JobControl>(job.resumed_from, job.progress_total);
      running_[job.id] = control;
    }

    const JobOutcome out = run_job(job, store_, *control, settings_);
    end_job(job.id, control, out);
  }
}

namespace {

// One write of a job's end; false with the store's refusal in `error`.
bool write_end(JobStore& store, long long id, const JobOutcome& out, long long progress_done, std::string& error) {
  try {
    if (out.status == JobStatus::queued) store.requeue_running(id);
    else store.finish(id, out.status, out.result, out.brief, out.error, progress_done);
    return true;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
}

// What is recorded when the store keeps refusing a job's outcome but takes a
// smaller change: the job failed, saying what ended and why it is not kept.
JobOutcome store_error_outcome(const WorkerPool::UnrecordedEnd& end) {
  const JobOutcome& o = end.outcome;
  std::string ended = to_string(o.status);
  if (!o.error.empty()) ended += ", " + o.error.code;
  return {JobStatus::failed, "", "",
          {"store_error",
           "the job ended (" + ended + ") but the store refused to record that end " + std::to_string(end.refusals) +
               " times (last: " + end.last_error +
               "); its result is not kept; POST .../retry runs it again (a campaign resumes from its stored rows)",
           ""}};
}

}  // namespace

void WorkerPool::end_job(long long id, const std::shared_ptr<JobControl>& control, const JobOutcome& out) {
  const long long progress_done = control->snapshot().done;
  {
    // The write and the bookkeeping under the pool's lock: no cancel or
    // claim sees the job between them.
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = running_.find(id);
    if (it != running_.end() && it->second == control) running_.erase(it);
    std::string error;
    if (write_end(store_, id, out, progress_done, error)) return;
    std::cerr << "ftclab serve: cannot record the end of job " << id << " (" << to_string(out.status)
              << "): " << error << "; kept in memory and written again until the store takes it" << std::endl;
    unrecorded_[id] = {out, progress_done, unix_now(), 1, relative_to_data(error, settings_.data_dir), std::chrono::steady_clock::now()};
  }
  // A transient error (a full disk that a cleaner frees, a flaky device) may
  // pass within moments: two more attempts at once, with short pauses.
  for (int attempt = 1; attempt < kAttemptsAtOnce; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100 * attempt));
    if (record_unrecorded_end(id, Pace::now)) return;
  }
}

bool WorkerPool::record_unrecorded_end(long long id, Pace pace) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = unrecorded_.find(id);
  if (it == unrecorded_.end()) return true;
  UnrecordedEnd& end = it->second;
  // Checked here, under the lock: several workers woken at once would
  // otherwise each retry the same end and use up its refusals in moments.
  const auto now = std::chrono::steady_clock::now();
  if (pace == Pace::at_most_once_a_second && now - end.last_attempt < kRetryPause) return false;
  end.last_attempt = now;
  std::string error;
  bool recorded = write_end(store_, id, end.outcome, end.progress_done, error);
  bool as_failure = false;
  if (!recorded) {
    ++end.refusals;
    end.last_error = relative_to_data(error, settings_.data_dir);
    if (end.refusals >= settings_.end_refusals_before_failing) {
      // The store may work and refuse only this outcome (too large, a bad
      // page): the job fails visibly rather than running forever.
      std::string ignored;
      recorded = as_failure = write_end(store_, id, store_error_outcome(end), end.progress_done, ignored);
    }
  }
  if (!recorded) return false;
  std::cerr << "ftclab serve: recorded the end of job " << id << " after " << end.refusals << " refusals: "
            << (as_failure ? "failed (store_error)" : to_string(end.outcome.status)) << std::endl;
  unrecorded_.erase(it);
  return true;
}

void WorkerPool::record_unrecorded_ends() {
  std::vector<long long> due;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    // At most one attempt a second per job: a burst of wake-ups (submits)
    // must not use up its refusals in moments.
    const auto now = std::chrono::steady_clock::now();
    for (const auto& [id, end] : unrecorded_)
      if (now - end.last_attempt >= kRetryPause) due.push_back(id);
  }
  for (const long long id : due) record_unrecorded_end(id, Pace::at_most_once_a_second);
}

}  // namespace ftclab::server
