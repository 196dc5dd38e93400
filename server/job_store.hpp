// The persistent job store: one SQLite database (WAL mode) in the data
// folder. Every state change is one transaction, so a crash (kill -9) leaves
// each job in the state of its last committed change; campaign samples are
// committed in batches together with the job's progress. docs/server.md
// describes the schema and the crash semantics.
//
// Thread-safe: changes go through one writer connection, serialised by a
// mutex; reads use a pool of read-only connections, which in WAL mode see the
// last committed state without waiting for a writer (a long read such as
// samples.csv is done page by page).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;

namespace ftclab::server {

enum class JobKind { simulate, montecarlo, tune, compare, falsify };
enum class JobStatus { queued, running, succeeded, failed, cancelled, interrupted };

const char* to_string(JobKind k);
const char* to_string(JobStatus s);
std::optional<JobKind> parse_kind(const std::string& s);
std::optional<JobStatus> parse_status(const std::string& s);
const std::vector<JobKind>& all_kinds();
const std::vector<JobStatus>& all_statuses();
// succeeded, failed, cancelled, interrupted: nothing runs and nothing will
// unless the job is retried.
bool is_finished(JobStatus s);

struct JobError {
  std::string code, message, path;
  bool empty() const { return code.empty(); }
};

// One row of the jobs table.
struct JobRecord {
  static constexpr double kNoTime = std::numeric_limits<double>::quiet_NaN();
  long long id = 0;
  JobKind kind = JobKind::simulate;
  std::string name;
  JobStatus status = JobStatus::queued;
  std::string spec;  // the normalised spec, JSON text
  double created_at = kNoTime, started_at = kNoTime, finished_at = kNoTime;  // Unix time [s]
  long long progress_done = 0, progress_total = 0;  // as last committed
  int attempts = 0;            // times a worker started the job
  long long resumed_from = 0;  // samples found in the store when the last attempt started
  JobError error;
  std::string brief;        // one line about the result
  bool has_result = false;  // a result document is stored
};

struct JobFilter {
  std::optional<JobStatus> status;
  std::optional<JobKind> kind;
  long long limit = 50, offset = 0;
};

// Thrown by insert/requeue when the queue already holds `max_queued` jobs.
struct QueueFull : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The store's bytes are damaged: a stored row fails its checksum, or SQLite
// finds the file malformed. `job_id`: the job whose data is damaged (0: not
// one job's).
struct StoreCorrupt : std::runtime_error {
  explicit StoreCorrupt(const std::string& what, long long job = 0) : std::runtime_error(what), job_id(job) {}
  long long job_id;
};

struct StoreOptions {
  // synchronous=FULL: a committed change survives a power cut too (one fsync
  // per commit); else NORMAL: it survives a crash of the process (kill -9)
  // but the last commits may be lost with the machine.
  bool full_sync = true;
  // Open a store that holds fewer jobs than its high-water marker names (a
  // backup restored on purpose) and reset the marker to the store's highest id.
  bool accept_lost_jobs = false;
};

class JobStore {
 public:
  // Opens the database file, or creates a new store when no file exists
  // (built under FILE.new and renamed into place, so that a crash never
  // leaves a half-made store). Throws std::runtime_error naming the file
  // when it cannot be opened, is empty (0 bytes), is not an ftclab store, is
  // a newer schema, has lost jobs (high-water marker), or fails SQLite's
  // integrity check (StoreCorrupt). A version-1 store is migrated: its
  // checksums are computed once.
  JobStore(const std::string& file, const StoreOptions& options);
  explicit JobStore(const std::string& file, bool full_sync = true) : JobStore(file, StoreOptions{full_sync, false}) {}
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // Inserts a queued job, unless `max_queued` jobs are queued already
  // (QueueFull). Returns the new job.
  JobRecord insert(JobKind kind, const std::string& name, const std::string& spec, long long progress_total,
                   int max_queued);

  std::optional<JobRecord> get(long long id);
  // Newest first; `total` receives the number of matching jobs.
  std::vector<JobRecord> list(const JobFilter& filter, long long* total);
  std::map<JobStatus, long long> count_by_status();

  // The oldest queued job, now running (started_at set, attempts + 1,
  // resumed_from = the samples already stored), or nothing.
  std::optional<JobRecord> claim_next();

  // queued -> cancelled; false when the job was not queued.
  bool cancel_queued(long long id);

  // Ends a running job: status, result document (empty: none), brief, error,
  // and the progress reached.
  void finish(long long id, JobStatus status, const std::string& result, const std::string& brief,
              const JobError& error, long long progress_done);
  // running -> queued (a campaign resumes from its stored samples).
  void requeue_running(long long id);
  // After a restart: every `running` job counts one crash more; one that has
  // crashed the server kMaxCrashes times fails (error code "crashed"); the
  // others are queued again (simulate, montecarlo: they resume) or marked
  // interrupted (tune, falsify: history kept). Returns the ids changed.
  std::vector<long long> recover_after_restart();
  static constexpr int kMaxCrashes = 3;

  // failed, cancelled or interrupted -> queued, its crash count reset
  // (QueueFull when the queue is full). `keep_samples`: a campaign keeps its rows and resumes. Returns
  // false when the job is not in one of those states.
  bool retry(long long id, bool keep_samples, int max_queued);

  // Deletes a finished job and all its data; false when not finished or absent.
  bool remove(long long id);

  // The result document, verified against its checksum (StoreCorrupt).
  std::optional<std::string> result(long long id);

  // Campaign samples: opaque encoded rows (sample_codec.hpp) keyed by index.
  // One transaction: the rows and the job's progress_done.
  void append_samples(long long id, const std::vector<std::pair<long long, std::string>>& rows, long long progress_done);
  long long sample_count(long long id);
  // Rows with index >= from, ascending, at most `limit`; `f(index, data)`.
  // Every row read is verified against its checksum (StoreCorrupt).
  void read_samples(long long id, long long from, long long limit,
                    const std::function<void(long long, const std::string&)>& f);
  std::optional<std::string> sample(long long id, long long index);
  // Verifies every stored sample of the job (StoreCorrupt at the first bad
  // one), before a response that streams them commits to a 200.
  void check_samples(long long id);

  // Tuning history: CSV lines (without the header) keyed by evaluation;
  // verified when read, as artifacts are.
  void append_history(long long id, const std::vector<std::pair<long long, std::string>>& rows, long long progress_done);
  void read_history(long long id, long long from, long long limit,
                    const std::function<void(long long, const std::string&)>& f);
  void clear_history(long long id);

  // Named documents of a job (e.g. "history_header").
  void put_artifact(long long id, const std::string& name, const std::string& content);
  std::optional<std::string> artifact(long long id, const std::string& name);

  const std::string& file() const { return file_; }
  // meta.store_id: fixed when the store was created.
  const std::string& store_id() const { return store_id_; }

 private:
  class Reader;
  void open_checked(const StoreOptions& options);
  void exec(const char* sql);
  static std::optional<JobRecord> get_locked(sqlite3* db, long long id);

  std::string file_;
  bool full_sync_ = true;
  std::string store_id_;
  sqlite3* db_ = nullptr;  // the writer
  std::mutex mutex_;       // serialises the writer
  std::mutex pool_mutex_;
  std::vector<sqlite3*> readers_;  // idle read-only connections
};

// Wall-clock now, Unix time [s].
double unix_now();
// "2025-01-31T12:34:56.789Z"; "" for NaN.
std::string iso8601(double unix_seconds);

}  // namespace ftclab::server
