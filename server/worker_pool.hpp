// Worker threads that take queued jobs from the store, oldest first, and run
// them (OpenMP inside a campaign). HTTP handlers only talk to the pool
// through cancel(), live(), unrecorded_end() and notify(): they never wait
// for a simulation.
#pragma once

#include <chrono>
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

  enum class Cancel { cancelled, requested, ended_unrecorded, not_active };
  // queued: cancelled now; running: asked to stop (the worker records the
  // outcome); ended but its end not recorded yet: ended_unrecorded (nothing
  // is left to stop); otherwise not_active.
  Cancel cancel(long long id);

  // A job whose work has ended but whose end the store refused to record
  // (disk full, an I/O error). The store still says `running`; the outcome
  // is kept here and written again: kAttemptsAtOnce times in all at the end,
  // then at each wake-up of an idle worker (at least every kWakeUp) and
  // after each job a worker ends, at most once per kRetryPause, until the
  // store takes it. After RunSettings::end_refusals_before_failing refusals,
  // a smaller record is tried as well: the job failed with error code
  // store_error (the store works but refuses this outcome).
  struct UnrecordedEnd {
    JobOutcome outcome;
    long long progress_done = 0;
    double ended_at = 0;     // Unix time [s]
    int refusals = 0;        // writes of the outcome the store refused
    std::string last_error;  // the store's last refusal
    std::chrono::steady_clock::time_point last_attempt;
  };
  std::optional<UnrecordedEnd> unrecorded_end(long long id);
  static constexpr std::chrono::seconds kWakeUp{2};
  static constexpr int kAttemptsAtOnce = 3;
  static constexpr std::chrono::seconds kRetryPause{1};

  // A running job's live progress.
  std::optional<JobControl::Snapshot> live(long long id);
  bool cancel_requested(long long id);

  int workers() const { return static_cast<int>(count_); }
  int busy();

 private:
  void loop();
  // Records the outcome of the job that `control` ran: a few attempts at
  // once (a transient error), else kept in unrecorded_.
  void end_job(long long id, const std::shared_ptr<JobControl>& control, const JobOutcome& out);
  // One attempt to write a kept end (under the pool's lock, as end_job's
  // first); true when it is recorded or no longer kept. The periodic retries
  // are paced (kRetryPause since the last attempt, whichever worker made it).
  enum class Pace { now, at_most_once_a_second };
  bool record_unrecorded_end(long long id, Pace pace);
  // One attempt for each kept end that is due (kRetryPause).
  void record_unrecorded_ends();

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
  std::map<long long, UnrecordedEnd> unrecorded_;  // under mutex_
};

}  // namespace ftclab::server
