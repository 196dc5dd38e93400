#include "server/job_store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <stdexcept>

namespace ftclab::server {
namespace {

constexpr int kSchemaVersion = 1;

// The schema; docs/server.md explains each column.
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS jobs(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  kind TEXT NOT NULL,
  name TEXT NOT NULL DEFAULT '',
  status TEXT NOT NULL CHECK(status IN ('queued','running','succeeded','failed','cancelled','interrupted')),
  spec TEXT NOT NULL,
  created_at REAL NOT NULL,
  started_at REAL,
  finished_at REAL,
  progress_done INTEGER NOT NULL DEFAULT 0,
  progress_total INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  resumed_from INTEGER NOT NULL DEFAULT 0,
  error_code TEXT,
  error_message TEXT,
  error_path TEXT,
  brief TEXT NOT NULL DEFAULT '',
  result TEXT
);
CREATE INDEX IF NOT EXISTS jobs_by_status ON jobs(status, id);
CREATE INDEX IF NOT EXISTS jobs_by_kind ON jobs(kind, id);
CREATE TABLE IF NOT EXISTS samples(
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY(job_id, idx)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS history(
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  evaluation INTEGER NOT NULL,
  row TEXT NOT NULL,
  PRIMARY KEY(job_id, evaluation)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS artifacts(
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  content BLOB NOT NULL,
  PRIMARY KEY(job_id, name)
) WITHOUT ROWID;
)sql";

constexpr const char* kJobColumns =
    "id, kind, name, status, spec, created_at, started_at, finished_at, progress_done, progress_total, attempts, "
    "resumed_from, error_code, error_message, error_path, brief, result IS NOT NULL";

}  // namespace

const std::vector<JobKind>& all_kinds() {
  static const std::vector<JobKind> k = {JobKind::simulate, JobKind::montecarlo, JobKind::tune, JobKind::falsify};
  return k;
}

const std::vector<JobStatus>& all_statuses() {
  static const std::vector<JobStatus> s = {JobStatus::queued,    JobStatus::running,   JobStatus::succeeded,
                                           JobStatus::failed,    JobStatus::cancelled, JobStatus::interrupted};
  return s;
}

const char* to_string(JobKind k) {
  switch (k) {
    case JobKind::simulate: return "simulate";
    case JobKind::montecarlo: return "montecarlo";
    case JobKind::tune: return "tune";
    case JobKind::falsify: return "falsify";
  }
  return "unknown";
}

const char* to_string(JobStatus s) {
  switch (s) {
    case JobStatus::queued: return "queued";
    case JobStatus::running: return "running";
    case JobStatus::succeeded: return "succeeded";
    case JobStatus::failed: return "failed";
    case JobStatus::cancelled: return "cancelled";
    case JobStatus::interrupted: return "interrupted";
  }
  return "unknown";
}

std::optional<JobKind> parse_kind(const std::string& s) {
  for (JobKind k : all_kinds())
    if (s == to_string(k)) return k;
  return std::nullopt;
}

std::optional<JobStatus> parse_status(const std::string& s) {
  for (JobStatus k : all_statuses())
    if (s == to_string(k)) return k;
  return std::nullopt;
}

bool is_finished(JobStatus s) { return s != JobStatus::queued && s != JobStatus::running; }

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string iso8601(double t) {
  if (!std::isfinite(t)) return "";
  const auto whole = static_cast<std::time_t>(std::floor(t));
  int ms = static_cast<int>(std::lround((t - static_cast<double>(whole)) * 1000.0));
  std::time_t secs = whole;
  if (ms >= 1000) {
    ms -= 1000;
    ++secs;
  }
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

// A prepared statement, finalised on scope exit. Errors throw with SQLite's message.
class JobStore::Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("sqlite prepare: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, long long v) {
    check(sqlite3_bind_int64(stmt_, i, v));
    return *this;
  }
  Statement& bind(int i, double v) {
    if (std::isfinite(v)) check(sqlite3_bind_double(stmt_, i, v));
    else check(sqlite3_bind_null(stmt_, i));
    return *this;
  }
  Statement& bind(int i, const std::string& v) {
    check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind_blob(int i, const std::string& v) {
    check(sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind_null(int i) {
    check(sqlite3_bind_null(stmt_, i));
    return *this;
  }
  // true: a row is ready; false: done.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("sqlite step: ") + sqlite3_errmsg(db_));
  }
  void run() {
    while (step()) {
    }
  }
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  long long integer(int c) const { return sqlite3_column_int64(stmt_, c); }
  double real(int c) const {
    return sqlite3_column_type(stmt_, c) == SQLITE_NULL ? JobRecord::kNoTime : sqlite3_column_double(stmt_, c);
  }
  bool is_null(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  std::string text(int c) const {
    const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, c));
    const int n = sqlite3_column_bytes(stmt_, c);
    return p ? std::string(p, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) throw std::runtime_error(std::string("sqlite bind: ") + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

namespace {

// BEGIN IMMEDIATE ... COMMIT; rolled back when the scope is left by an exception.
class Transaction {
 public:
  // IMMEDIATE: takes the write lock at once (the writer); DEFERRED: a read snapshot.
  explicit Transaction(sqlite3* db, bool write = true) : db_(db) { exec(write ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED"); }
  ~Transaction() {
    if (!committed_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    exec("COMMIT");
    committed_ = true;
  }

 private:
  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string m = err ? err : "unknown";
      sqlite3_free(err);
      throw std::runtime_error(std::string("sqlite ") + sql + ": " + m);
    }
  }
  sqlite3* db_;
  bool committed_ = false;
};

}  // namespace

// A read-only connection from the pool (opened when none is idle), returned
// to the pool at scope exit.
class JobStore::Reader {
 public:
  explicit Reader(JobStore& store) : store_(store) {
    {
      const std::lock_guard<std::mutex> lock(store.pool_mutex_);
      if (!store.readers_.empty()) {
        db_ = store.readers_.back();
        store.readers_.pop_back();
        return;
      }
    }
    if (sqlite3_open_v2(store.file_.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
      const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw std::runtime_error("cannot open a reader on the job store: " + m);
    }
    sqlite3_busy_timeout(db_, 5000);
  }
  ~Reader() {
    const std::lock_guard<std::mutex> lock(store_.pool_mutex_);
    store_.readers_.push_back(db_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  sqlite3* db() const { return db_; }

 private:
  JobStore& store_;
  sqlite3* db_ = nullptr;
};

JobStore::JobStore(const std::string& file, bool full_sync) : file_(file) {
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr) !=
      SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open the job store " + file + ": " + m);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    {
      Statement wal(db_, "PRAGMA journal_mode=WAL");
      if (!wal.step() || wal.text(0) != "wal") throw std::runtime_error("WAL mode is not available");
    }
    exec(full_sync ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
    exec("PRAGMA foreign_keys=ON");
    Transaction t(db_);
    exec(kSchema);
    Statement get(db_, "SELECT value FROM meta WHERE key='schema_version'");
    if (get.step()) {
      const std::string v = get.text(0);
      if (v != std::to_string(kSchemaVersion))
        throw std::runtime_error("the job store " + file + " has schema version " + v + ", this build reads " +
                                 std::to_string(kSchemaVersion));
    } else {
      Statement put(db_, "INSERT INTO meta(key, value) VALUES('schema_version', ?)");
      put.bind(1, std::to_string(kSchemaVersion)).run();
    }
    t.commit();
  } catch (const std::exception& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("job store " + file + ": " + e.what());
  }
}

JobStore::~JobStore() {
  for (sqlite3* r : readers_) sqlite3_close(r);
  if (db_) sqlite3_close(db_);
}

void JobStore::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string m = err ? err : "unknown";
    sqlite3_free(err);
    throw std::runtime_error("sqlite: " + m);
  }
}

namespace {

JobRecord read_job(const auto& s) {
  JobRecord r;
  r.id = s.integer(0);
  r.kind = parse_kind(s.text(1)).value_or(JobKind::simulate);
  r.name = s.text(2);
  r.status = parse_status(s.text(3)).value_or(JobStatus::failed);
  r.spec = s.text(4);
  r.created_at = s.real(5);
  r.started_at = s.real(6);
  r.finished_at = s.real(7);
  r.progress_done = s.integer(8);
  r.progress_total = s.integer(9);
  r.attempts = static_cast<int>(s.integer(10));
  r.resumed_from = s.integer(11);
  if (!s.is_null(12)) r.error = {s.text(12), s.text(13), s.text(14)};
  r.brief = s.text(15);
  r.has_result = s.integer(16) != 0;
  return r;
}

}  // namespace

std::optional<JobRecord> JobStore::get_locked(sqlite3* db, long long id) {
  Statement s(db, std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id=?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_job(s);
}

JobRecord JobStore::insert(JobKind kind, const std::string& name, const std::string& spec, long long progress_total,
                           int max_queued) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  {
    Statement count(db_, "SELECT COUNT(*) FROM jobs WHERE status='queued'");
    count.step();
    if (count.integer(0) >= max_queued)
      throw QueueFull("the queue holds " + std::to_string(count.integer(0)) + " jobs, the limit is " +
                      std::to_string(max_queued));
  }
  Statement s(db_,
              "INSERT INTO jobs(kind, name, status, spec, created_at, progress_total) VALUES(?, ?, 'queued', ?, ?, ?)");
  s.bind(1, std::string(to_string(kind))).bind(2, name).bind(3, spec).bind(4, unix_now()).bind(5, progress_total).run();
  const long long id = sqlite3_last_insert_rowid(db_);
  auto job = get_locked(db_, id);
  t.commit();
  return *job;
}

std::optional<JobRecord> JobStore::get(long long id) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  return get_locked(db, id);
}

std::vector<JobRecord> JobStore::list(const JobFilter& f, long long* total) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  std::string where = " WHERE 1";
  if (f.status) where += " AND status=?1";
  if (f.kind) where += " AND kind=?2";
  const auto bind_filters = [&](Statement& s) {
    if (f.status) s.bind(1, std::string(to_string(*f.status)));
    if (f.kind) s.bind(2, std::string(to_string(*f.kind)));
  };
  // Both queries read one snapshot.
  Transaction t(db, false);
  if (total) {
    Statement c(db, "SELECT COUNT(*) FROM jobs" + where);
    bind_filters(c);
    c.step();
    *total = c.integer(0);
  }
  Statement s(db, std::string("SELECT ") + kJobColumns + " FROM jobs" + where + " ORDER BY id DESC LIMIT ?3 OFFSET ?4");
  bind_filters(s);
  s.bind(3, f.limit).bind(4, f.offset);
  std::vector<JobRecord> out;
  while (s.step()) out.push_back(read_job(s));
  t.commit();
  return out;
}

std::map<JobStatus, long long> JobStore::count_by_status() {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  std::map<JobStatus, long long> out;
  for (JobStatus st : all_statuses()) out[st] = 0;
  Statement s(db, "SELECT status, COUNT(*) FROM jobs GROUP BY status");
  while (s.step())
    if (auto st = parse_status(s.text(0))) out[*st] = s.integer(1);
  return out;
}

std::optional<JobRecord> JobStore::claim_next() {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  long long id = 0;
  {
    Statement s(db_, "SELECT id FROM jobs WHERE status='queued' ORDER BY id LIMIT 1");
    if (!s.step()) return std::nullopt;
    id = s.integer(0);
  }
  long long stored = 0;
  {
    Statement c(db_, "SELECT COUNT(*) FROM samples WHERE job_id=?");
    c.bind(1, id).step();
    stored = c.integer(0);
  }
  Statement u(db_,
              "UPDATE jobs SET status='running', started_at=?, finished_at=NULL, attempts=attempts+1, resumed_from=?, "
              "progress_done=? WHERE id=?");
  u.bind(1, unix_now()).bind(2, stored).bind(3, stored).bind(4, id).run();
  auto job = get_locked(db_, id);
  t.commit();
  return job;
}

bool JobStore::cancel_queued(long long id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_, "UPDATE jobs SET status='cancelled', finished_at=? WHERE id=? AND status='queued'");
  s.bind(1, unix_now()).bind(2, id).run();
  const bool changed = sqlite3_changes(db_) > 0;
  t.commit();
  return changed;
}

void JobStore::finish(long long id, JobStatus status, const std::string& result, const std::string& brief,
                      const JobError& error, long long progress_done) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_,
              "UPDATE jobs SET status=?, finished_at=?, result=?, brief=?, error_code=?, error_message=?, error_path=?, "
              "progress_done=? WHERE id=?");
  s.bind(1, std::string(to_string(status))).bind(2, unix_now());
  if (result.empty()) s.bind_null(3);
  else s.bind(3, result);
  s.bind(4, brief);
  if (error.empty()) s.bind_null(5).bind_null(6).bind_null(7);
  else s.bind(5, error.code).bind(6, error.message).bind(7, error.path);
  s.bind(8, progress_done).bind(9, id).run();
  t.commit();
}

void JobStore::requeue_running(long long id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_, "UPDATE jobs SET status='queued' WHERE id=? AND status='running'");
  s.bind(1, id).run();
  t.commit();
}

std::vector<long long> JobStore::recover_after_restart() {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  std::vector<long long> ids;
  {
    Statement s(db_, "SELECT id FROM jobs WHERE status='running' ORDER BY id");
    while (s.step()) ids.push_back(s.integer(0));
  }
  Statement q(db_, "UPDATE jobs SET status='queued' WHERE status='running' AND kind IN ('simulate','montecarlo')");
  q.run();
  Statement i(db_,
              "UPDATE jobs SET status='interrupted', finished_at=?, error_code='interrupted', "
              "error_message='the server stopped while the job ran; its history is kept; POST .../retry starts it again', "
              "error_path='' WHERE status='running'");
  i.bind(1, unix_now()).run();
  t.commit();
  return ids;
}

bool JobStore::retry(long long id, bool keep_samples, int max_queued) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  auto job = get_locked(db_, id);
  if (!job || !(job->status == JobStatus::failed || job->status == JobStatus::cancelled ||
                job->status == JobStatus::interrupted))
    return false;
  {
    Statement count(db_, "SELECT COUNT(*) FROM jobs WHERE status='queued'");
    count.step();
    if (count.integer(0) >= max_queued)
      throw QueueFull("the queue holds " + std::to_string(count.integer(0)) + " jobs, the limit is " +
                      std::to_string(max_queued));
  }
  if (!keep_samples) {
    Statement d(db_, "DELETE FROM samples WHERE job_id=?");
    d.bind(1, id).run();
  }
  Statement h(db_, "DELETE FROM history WHERE job_id=?");
  h.bind(1, id).run();
  Statement a(db_, "DELETE FROM artifacts WHERE job_id=?");
  a.bind(1, id).run();
  Statement u(db_,
              "UPDATE jobs SET status='queued', finished_at=NULL, result=NULL, brief='', error_code=NULL, "
              "error_message=NULL, error_path=NULL, progress_done=0 WHERE id=?");
  u.bind(1, id).run();
  t.commit();
  return true;
}

bool JobStore::remove(long long id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_, "DELETE FROM jobs WHERE id=? AND status NOT IN ('queued','running')");
  s.bind(1, id).run();
  const bool changed = sqlite3_changes(db_) > 0;
  t.commit();
  return changed;
}

std::optional<std::string> JobStore::result(long long id) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  Statement s(db, "SELECT result FROM jobs WHERE id=? AND result IS NOT NULL");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

void JobStore::append_samples(long long id, const std::vector<std::pair<long long, std::string>>& rows,
                              long long progress_done) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_, "INSERT OR REPLACE INTO samples(job_id, idx, data) VALUES(?, ?, ?)");
  for (const auto& [index, data] : rows) {
    s.bind(1, id).bind(2, index).bind_blob(3, data).run();
    s.reset();
  }
  Statement p(db_, "UPDATE jobs SET progress_done=? WHERE id=?");
  p.bind(1, progress_done).bind(2, id).run();
  t.commit();
}

long long JobStore::sample_count(long long id) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  Statement c(db, "SELECT COUNT(*) FROM samples WHERE job_id=?");
  c.bind(1, id).step();
  return c.integer(0);
}

void JobStore::read_samples(long long id, long long from, long long limit,
                            const std::function<void(long long, const std::string&)>& f) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  Statement s(db, "SELECT idx, data FROM samples WHERE job_id=? AND idx>=? ORDER BY idx LIMIT ?");
  s.bind(1, id).bind(2, from).bind(3, limit);
  while (s.step()) f(s.integer(0), s.text(1));
}

std::optional<std::string> JobStore::sample(long long id, long long index) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  Statement s(db, "SELECT data FROM samples WHERE job_id=? AND idx=?");
  s.bind(1, id).bind(2, index);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

void JobStore::append_history(long long id, const std::vector<std::pair<long long, std::string>>& rows,
                              long long progress_done) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_, "INSERT OR REPLACE INTO history(job_id, evaluation, row) VALUES(?, ?, ?)");
  for (const auto& [evaluation, row] : rows) {
    s.bind(1, id).bind(2, evaluation).bind(3, row).run();
    s.reset();
  }
  Statement p(db_, "UPDATE jobs SET progress_done=? WHERE id=?");
  p.bind(1, progress_done).bind(2, id).run();
  t.commit();
}

void JobStore::read_history(long long id, long long from, long long limit,
                            const std::function<void(long long, const std::string&)>& f) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  Statement s(db, "SELECT evaluation, row FROM history WHERE job_id=? AND evaluation>=? ORDER BY evaluation LIMIT ?");
  s.bind(1, id).bind(2, from).bind(3, limit);
  while (s.step()) f(s.integer(0), s.text(1));
}

void JobStore::clear_history(long long id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement h(db_, "DELETE FROM history WHERE job_id=?");
  h.bind(1, id).run();
  t.commit();
}

void JobStore::put_artifact(long long id, const std::string& name, const std::string& content) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_, "INSERT OR REPLACE INTO artifacts(job_id, name, content) VALUES(?, ?, ?)");
  s.bind(1, id).bind(2, name).bind_blob(3, content).run();
  t.commit();
}

std::optional<std::string> JobStore::artifact(long long id, const std::string& name) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  Statement s(db, "SELECT content FROM artifacts WHERE job_id=? AND name=?");
  s.bind(1, id).bind(2, name);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

}  // namespace ftclab::server
