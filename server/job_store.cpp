#include "server/job_store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "server/sqlite_statement.hpp"
#include "server/store_checksum.hpp"
#include "server/store_marker.hpp"
#include "server/store_schema.hpp"

namespace ftclab::server {

using sqlite::Statement;
using sqlite::Transaction;
namespace fs = std::filesystem;

namespace {

constexpr const char* kJobColumns =
    "id, kind, name, status, spec, created_at, started_at, finished_at, progress_done, progress_total, attempts, "
    "resumed_from, error_code, error_message, error_path, brief, result IS NOT NULL";

}  // namespace

const std::vector<JobKind>& all_kinds() {
  static const std::vector<JobKind> k = {JobKind::simulate, JobKind::montecarlo, JobKind::tune, JobKind::compare,
                                          JobKind::falsify};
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
    case JobKind::compare: return "compare";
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

namespace {

constexpr const char* kSeeDocs = " (docs/server.md, \"Integrity\")";

[[noreturn]] void refuse(const std::string& file, const std::string& why) {
  throw std::runtime_error("refusing the job store " + file + ": " + why + kSeeDocs);
}

sqlite3* open_connection(const std::string& file, int flags) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string m = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error("cannot open the job store " + file + ": " + m);
  }
  sqlite3_busy_timeout(db, 5000);
  return db;
}

void use_wal(sqlite3* db) {
  Statement wal(db, "PRAGMA journal_mode=WAL");
  if (!wal.step() || wal.text(0) != "wal") throw std::runtime_error("WAL mode is not available");
}

// A new, empty store: made under FILE.new and renamed into place, so that
// FILE exists only as a whole store (an empty FILE is then never ours).
void create_store(const std::string& file) {
  const std::string tmp = file + ".new";
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(tmp + suffix);
  sqlite3* db = open_connection(tmp, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  try {
    use_wal(db);
    Transaction t(db);
    schema::create(db);
    t.commit();
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
  // The last connection's close checkpoints the WAL into the file and removes it.
  if (sqlite3_close(db) != SQLITE_OK) throw std::runtime_error("cannot close the new job store " + tmp);
  std::filesystem::rename(tmp, file);
  sync_parent_folder(file);
}

}  // namespace

JobStore::JobStore(const std::string& file, const StoreOptions& options) : file_(file), full_sync_(options.full_sync) {
  try {
    open_checked(options);
  } catch (const std::exception& e) {
    for (sqlite3* r : readers_) sqlite3_close(r);
    readers_.clear();
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string what = e.what();
    const std::string named = what.find(file) == std::string::npos ? "the job store " + file + ": " + what : what;
    if (dynamic_cast<const StoreCorrupt*>(&e)) throw StoreCorrupt(named);
    throw std::runtime_error(named);
  }
}

void JobStore::open_checked(const StoreOptions& options) {
  const std::string& file = file_;
  const std::string marker_file = high_water_file(file);
  const std::optional<HighWater> mark = read_high_water(file);
  std::error_code ec;
  const bool existed = fs::exists(file, ec);
  if (!existed) {
    if (fs::exists(file + "-wal", ec) && fs::file_size(file + "-wal", ec) > 0)
      refuse(file, "the file is missing but its write-ahead log " + file +
                       "-wal is there (changes not yet in the file); put the file back or restore a backup");
    if (mark && mark->job_id > 0 && !options.accept_lost_jobs)
      refuse(file, "the file is missing but the high-water marker " + marker_file + " says jobs up to " +
                       std::to_string(mark->job_id) +
                       " were issued: they would all be lost; put the file back or restore a backup, or start "
                       "with --accept-lost-jobs to begin an empty store");
    create_store(file);
  } else if (fs::is_regular_file(file, ec) && fs::file_size(file, ec) == 0) {
    refuse(file, "the file is empty (0 bytes), which no ftclab store ever is (a new store is made only where no "
                 "file exists); restore it from a backup, or move it away to begin an empty store");
  }

  // Only reads until the file is known to be a sound ftclab store: a foreign
  // file is left exactly as it was (not even switched to WAL).
  db_ = open_connection(file, SQLITE_OPEN_READWRITE);
  std::vector<std::string> errors;
  try {
    errors = schema::integrity_errors(db_, 10);
  } catch (const StoreCorrupt& e) {
    throw StoreCorrupt("the job store " + file + " is damaged or is not a database (" + e.what() +
                       "); restore it from a backup" + kSeeDocs);
  }
  if (!errors.empty()) {
    std::string list;
    for (const std::string& m : errors) list += (list.empty() ? "" : "; ") + m;
    throw StoreCorrupt("the job store " + file + " fails SQLite's integrity check (" + list +
                       "); restore it from a backup" + kSeeDocs);
  }
  int version = 0;
  {
    Transaction snapshot(db_, false);
    version = schema::check_ours(db_, file);
    snapshot.commit();
  }
  use_wal(db_);
  exec(full_sync_ ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
  exec("PRAGMA foreign_keys=ON");
  register_checksum_function(db_);
  long long highest = 0;
  {
    Transaction t(db_);
    if (version != schema::kVersion) {
      schema::migrate(db_, version);
      std::cerr << "ftclab: migrated the job store " << file << " from schema version " << version << " to "
                << schema::kVersion << std::endl;
    }
    store_id_ = schema::store_id(db_);
    highest = schema::highest_issued_id(db_);
    t.commit();
  }

  if (existed && mark && !options.accept_lost_jobs) {
    if (mark->store_id != store_id_)
      refuse(file, "the high-water marker " + marker_file + " was written by store " + mark->store_id +
                       ", this file is store " + store_id_ +
                       ": the file was replaced by another store; put the right file back, or start with "
                       "--accept-lost-jobs to go on with this one");
    if (mark->job_id > highest)
      refuse(file, "the high-water marker " + marker_file + " says jobs up to " + std::to_string(mark->job_id) +
                       " were issued, but the store's highest is " + std::to_string(highest) + ": jobs " +
                       std::to_string(highest + 1) + " to " + std::to_string(mark->job_id) +
                       " are lost (the file was replaced by an older copy or an empty store, or lost its last "
                       "commits); restore the latest backup, or start with --accept-lost-jobs to go on without them");
  }
  if (!mark || mark->store_id != store_id_ || mark->job_id != highest)
    write_high_water(file, {store_id_, highest}, full_sync_);
}
JobStore::~JobStore() {
  for (sqlite3* r : readers_) sqlite3_close(r);
  if (db_) sqlite3_close(db_);
}

void JobStore::exec(const char* sql) { sqlite::exec(db_, sql); }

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

namespace {

// Throws StoreCorrupt unless `data` matches the checksum stored with it.
void verify(const Statement& s, int sum_column, std::string_view table, long long job_id, std::string_view key,
            const std::string& data, const std::string& what) {
  if (!s.is_null(sum_column) && s.integer(sum_column) == row_checksum(table, job_id, key, data)) return;
  throw StoreCorrupt("job " + std::to_string(job_id) + ": the stored " + what +
                         " fails its checksum: the store is damaged (ftclab store check lists what is)",
                     job_id);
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
  // After the commit: the marker never names a job the store lacks. Not
  // fsynced (two fsyncs would double the cost of a submit): a marker that a
  // power cut sets back, or a failed write, only lags behind the store, which
  // no check mistakes for a loss.
  try {
    write_high_water(file_, {store_id_, id}, false);
  } catch (const std::exception& e) {
    std::cerr << "ftclab: job " << id << " is stored but the high-water marker was not updated: " << e.what()
              << std::endl;
  }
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
              "progress_done=?, result_sum=? WHERE id=?");
  s.bind(1, std::string(to_string(status))).bind(2, unix_now());
  if (result.empty()) s.bind_null(3).bind_null(9);
  else s.bind(3, result).bind(9, row_checksum("jobs", id, "result", result));
  s.bind(4, brief);
  if (error.empty()) s.bind_null(5).bind_null(6).bind_null(7);
  else s.bind(5, error.code).bind(6, error.message).bind(7, error.path);
  s.bind(8, progress_done).bind(10, id).run();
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
  // A job that was running when the server died may be what killed it (a
  // plugin that crashes the process): after kMaxCrashes it is not run again.
  Statement c(db_, "UPDATE jobs SET crashes=crashes+1 WHERE status='running'");
  c.run();
  Statement f(db_,
              "UPDATE jobs SET status='failed', finished_at=?, error_code='crashed', error_message='the server stopped ' "
              "|| crashes || ' times while this job ran (a plugin controller, or the job itself, may be crashing it): "
              "it is not run again by itself; POST .../retry runs it again', error_path='' "
              "WHERE status='running' AND crashes>=?");
  f.bind(1, unix_now()).bind(2, static_cast<long long>(kMaxCrashes)).run();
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
              "UPDATE jobs SET status='queued', finished_at=NULL, result=NULL, result_sum=NULL, brief='', error_code=NULL, "
              "error_message=NULL, error_path=NULL, progress_done=0, crashes=0 WHERE id=?");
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
  Statement s(db, "SELECT result, result_sum FROM jobs WHERE id=? AND result IS NOT NULL");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  std::string doc = s.text(0);
  verify(s, 1, "jobs", id, "result", doc, "result document");
  return doc;
}

void JobStore::append_samples(long long id, const std::vector<std::pair<long long, std::string>>& rows,
                              long long progress_done) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_, "INSERT OR REPLACE INTO samples(job_id, idx, data, sum) VALUES(?, ?, ?, ?)");
  for (const auto& [index, data] : rows) {
    s.bind(1, id).bind(2, index).bind_blob(3, data).bind(4, row_checksum("samples", id, std::to_string(index), data)).run();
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
  Statement s(db, "SELECT idx, data, sum FROM samples WHERE job_id=? AND idx>=? ORDER BY idx LIMIT ?");
  s.bind(1, id).bind(2, from).bind(3, limit);
  while (s.step()) {
    const long long index = s.integer(0);
    const std::string data = s.text(1);
    verify(s, 2, "samples", id, std::to_string(index), data, "sample " + std::to_string(index));
    f(index, data);
  }
}

void JobStore::check_samples(long long id) {
  read_samples(id, 0, std::numeric_limits<long long>::max(), [](long long, const std::string&) {});
}

std::optional<std::string> JobStore::sample(long long id, long long index) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  Statement s(db, "SELECT data, sum FROM samples WHERE job_id=? AND idx=?");
  s.bind(1, id).bind(2, index);
  if (!s.step()) return std::nullopt;
  std::string data = s.text(0);
  verify(s, 1, "samples", id, std::to_string(index), data, "sample " + std::to_string(index));
  return data;
}

void JobStore::append_history(long long id, const std::vector<std::pair<long long, std::string>>& rows,
                              long long progress_done) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Transaction t(db_);
  Statement s(db_, "INSERT OR REPLACE INTO history(job_id, evaluation, row, sum) VALUES(?, ?, ?, ?)");
  for (const auto& [evaluation, row] : rows) {
    s.bind(1, id).bind(2, evaluation).bind(3, row).bind(4, row_checksum("history", id, std::to_string(evaluation), row)).run();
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
  Statement s(db, "SELECT evaluation, row, sum FROM history WHERE job_id=? AND evaluation>=? ORDER BY evaluation LIMIT ?");
  s.bind(1, id).bind(2, from).bind(3, limit);
  while (s.step()) {
    const long long evaluation = s.integer(0);
    const std::string row = s.text(1);
    verify(s, 2, "history", id, std::to_string(evaluation), row, "history row " + std::to_string(evaluation));
    f(evaluation, row);
  }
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
  Statement s(db_, "INSERT OR REPLACE INTO artifacts(job_id, name, content, sum) VALUES(?, ?, ?, ?)");
  s.bind(1, id).bind(2, name).bind_blob(3, content).bind(4, row_checksum("artifacts", id, name, content)).run();
  t.commit();
}

std::optional<std::string> JobStore::artifact(long long id, const std::string& name) {
  const Reader reader(*this);
  sqlite3* const db = reader.db();
  Statement s(db, "SELECT content, sum FROM artifacts WHERE job_id=? AND name=?");
  s.bind(1, id).bind(2, name);
  if (!s.step()) return std::nullopt;
  std::string content = s.text(0);
  verify(s, 1, "artifacts", id, name, content, "artifact " + name);
  return content;
}

}  // namespace ftclab::server
