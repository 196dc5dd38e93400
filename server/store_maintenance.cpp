#include "server/store_maintenance.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "server/sqlite_statement.hpp"
#include "server/store_checksum.hpp"
#include "server/store_schema.hpp"

namespace ftclab::server {
namespace {

namespace fs = std::filesystem;
using sqlite::Statement;

// A connection closed at scope exit. `name` is a file name, or a file: URI
// with SQLITE_OPEN_URI among the flags.
class Connection {
 public:
  Connection(const std::string& name, int flags, const std::string& file) {
    if (sqlite3_open_v2(name.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
      const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw std::runtime_error("cannot open " + file + ": " + m);
    }
    sqlite3_busy_timeout(db_, 5000);
  }
  Connection(const std::string& file, int flags) : Connection(file, flags, file) {}
  ~Connection() { sqlite3_close(db_); }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  sqlite3* get() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

// One table's rows against their checksums: `sql` selects job_id, key, and
// whether the row fails (1) or passes (0).
void check_rows(sqlite3* db, const std::string& sql, const std::string& label, long long& count,
                StoreCheckReport& report) {
  try {
    Statement s(db, sql);
    while (s.step()) {
      ++count;
      if (s.integer(2) != 0) report.damaged.push_back({s.integer(0), label + s.text(1)});
    }
  } catch (const std::exception& e) {
    report.problems.push_back("reading the " + (label.empty() ? std::string("results") : label) + " rows: " + e.what());
  }
}

// file:PATH?immutable=1 with PATH percent-encoded (RFC 3986 unreserved and
// '/' kept), for SQLite's URI open.
std::string immutable_uri(const std::string& file) {
  const std::string absolute = fs::absolute(file).string();
  std::string uri = "file:";
  for (const unsigned char ch : absolute) {
    if (std::isalnum(ch) || ch == '/' || ch == '-' || ch == '.' || ch == '_' || ch == '~') {
      uri += static_cast<char>(ch);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", ch);
      uri += hex;
    }
  }
  return uri + "?immutable=1";
}

// How the check opens a store. A reader of a WAL store needs its -shm file
// (created when missing) and its -wal: on read-only media, or in a folder it
// may not write, SQLite cannot make them and answers "unable to open
// database file" for a sound store. A -shm file that is there is used (a
// server that may be writing keeps one; SQLite reads through it read-only).
// Without one no connection is open, and when no write-ahead log holds
// changes everything is in the main file: it is read as immutable. A log
// with changes but no -shm cannot be read here at all.
struct CheckOpen {
  std::string name;  // what sqlite3_open_v2 gets
  int flags = SQLITE_OPEN_READONLY;
  std::string note;           // said in the report
  std::string cannot_check;   // why the store cannot be read here ("" : it can)
};

CheckOpen how_to_open(const std::string& file) {
  std::error_code ec;
  const fs::path folder = fs::absolute(file, ec).parent_path();
  if (::access(folder.c_str(), W_OK) == 0) return {file, SQLITE_OPEN_READONLY, "", ""};
  const std::string why = errno == EROFS ? "read-only media" : "a folder this user may not write";
  const bool log_with_changes = fs::exists(file + "-wal", ec) && fs::file_size(file + "-wal", ec) > 0;
  // A connection that may be writing (a server run by another user) keeps a
  // -shm file: then the store is read through it, never as immutable.
  if (fs::exists(file + "-shm", ec))
    return {file, SQLITE_OPEN_READONLY, "the store is on " + why + ": its write-ahead log was read through its -shm file", ""};
  if (!log_with_changes)
    return {immutable_uri(file), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI,
            "the store is on " + why + " and no connection is open (no -shm file); its write-ahead log holds no "
            "changes: read as immutable", ""};
  return {file, SQLITE_OPEN_READONLY, "",
          "the store is on " + why + " and its write-ahead log " + file +
              "-wal holds changes, but its -shm file is missing and cannot be made here; copy the data folder to "
              "writable media and check the copy"};
}

// check_store on one file, with the marker it is compared with (if any).
StoreCheckReport check_file(const std::string& file, const std::optional<HighWater>& marker) {
  StoreCheckReport report;
  report.file = file;
  report.marker = marker;
  std::error_code ec;
  if (fs::is_regular_file(file, ec) && fs::file_size(file, ec) == 0) {
    report.problems.push_back("the file is empty (0 bytes): no ftclab store ever is");
    return report;
  }
  const CheckOpen open = how_to_open(file);
  if (!open.cannot_check.empty()) {
    report.cannot_check = open.cannot_check;
    return report;
  }
  if (!open.note.empty()) report.notes.push_back(open.note);
  try {
    const Connection conn(open.name, open.flags, file);
    sqlite3* db = conn.get();
    register_checksum_function(db);
    sqlite::Transaction snapshot(db, false);
    for (const std::string& m : schema::integrity_errors(db, 100)) report.problems.push_back("integrity_check: " + m);
    report.schema_version = schema::check_ours(db, file);
    report.store_id = schema::store_id(db);
    report.highest_job_id = schema::highest_issued_id(db);
    {
      Statement c(db, "SELECT COUNT(*) FROM jobs");
      c.step();
      report.jobs = c.integer(0);
    }
    if (report.schema_version < 2) {
      report.notes.push_back("schema version 1 has no checksums: ftclab serve computes them when it next opens the store");
    } else {
      check_rows(db,
                 "SELECT id, '', result_sum IS NOT ftclab_checksum('jobs', id, 'result', result) FROM jobs "
                 "WHERE result IS NOT NULL",
                 "result", report.results, report);
      check_rows(db, "SELECT job_id, idx, sum IS NOT ftclab_checksum('samples', job_id, idx, data) FROM samples",
                 "sample ", report.samples, report);
      check_rows(db,
                 "SELECT job_id, evaluation, sum IS NOT ftclab_checksum('history', job_id, evaluation, row) FROM history",
                 "history row ", report.history_rows, report);
      check_rows(db, "SELECT job_id, name, sum IS NOT ftclab_checksum('artifacts', job_id, name, content) FROM artifacts",
                 "artifact ", report.artifacts, report);
    }
    snapshot.commit();
  } catch (const std::exception& e) {
    report.problems.push_back(e.what());
    return report;
  }
  if (marker) {
    if (marker->store_id != report.store_id)
      report.problems.push_back("the high-water marker was written by store " + marker->store_id + ", this file is store " +
                                report.store_id + ": the file was replaced by another store");
    else if (marker->job_id > report.highest_job_id)
      report.problems.push_back("lost jobs: the high-water marker says jobs up to " + std::to_string(marker->job_id) +
                                " were issued, the store's highest is " + std::to_string(report.highest_job_id));
  }
  return report;
}

}  // namespace

std::string store_file_in(const std::string& data_dir) { return (fs::path(data_dir) / "ftclab.db").string(); }

std::string StoreCheckReport::text() const {
  std::ostringstream o;
  o << file << "\n";
  if (schema_version > 0) {
    o << "  schema version " << schema_version << ", store " << store_id << ", " << jobs << " jobs, highest id issued "
      << highest_job_id;
    if (marker) o << " (high-water marker: " << marker->job_id << ")";
    else o << " (no high-water marker)";
    o << "\n  checksums verified: " << results << " results, " << samples << " samples, " << history_rows
      << " history rows, " << artifacts << " artifacts\n";
  }
  for (const std::string& n : notes) o << "  note: " << n << "\n";
  for (const std::string& p : problems) o << "  problem: " << p << "\n";
  for (const StoreDamage& d : damaged) o << "  damaged: job " << d.job_id << " " << d.what << " (checksum mismatch)\n";
  if (!cannot_check.empty()) {
    o << "NOT CHECKED: " << cannot_check << "\n";
  } else if (ok()) {
    o << "ok\n";
  } else {
    std::set<long long> jobs_hit;
    for (const StoreDamage& d : damaged) jobs_hit.insert(d.job_id);
    o << "DAMAGED: " << problems.size() << " problem(s), " << damaged.size() << " damaged row(s)";
    if (!jobs_hit.empty()) {
      o << " in job(s)";
      for (long long id : jobs_hit) o << " " << id;
    }
    o << "\n";
  }
  return o.str();
}

StoreCheckReport check_store(const std::string& data_dir) {
  const std::string file = store_file_in(data_dir);
  std::error_code ec;
  if (!fs::exists(file, ec)) throw std::runtime_error("no job store in " + data_dir + " (no file " + file + ")");
  StoreCheckReport report;
  std::optional<HighWater> marker;
  try {
    marker = read_high_water(file);
  } catch (const std::exception& e) {
    report = check_file(file, std::nullopt);
    report.problems.push_back(e.what());
    return report;
  }
  return check_file(file, marker);
}

StoreCheckReport backup_store(const std::string& data_dir, const std::string& dest_dir) {
  const std::string source = store_file_in(data_dir);
  std::error_code ec;
  if (!fs::exists(source, ec) || fs::file_size(source, ec) == 0)
    throw std::runtime_error("no job store to back up in " + data_dir + " (" + source + " is missing or empty)");
  fs::create_directories(dest_dir, ec);
  if (ec) throw std::runtime_error("cannot create the backup folder " + dest_dir + ": " + ec.message());
  const std::string dest = store_file_in(dest_dir);
  if (fs::exists(dest, ec) && fs::equivalent(source, dest, ec))
    throw std::runtime_error("the backup folder " + dest_dir + " is the data folder itself");
  if (fs::exists(dest + "-wal", ec))
    throw std::runtime_error("the backup folder " + dest_dir + " holds " + dest +
                             "-wal: a server may be running on it; back up into another folder");
  const std::string tmp = dest + ".partial";
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) fs::remove(tmp + suffix, ec);

  // A store on read-only media (a snapshot to restore from) is read as the check reads it.
  const CheckOpen open = how_to_open(source);
  if (!open.cannot_check.empty()) throw std::runtime_error("cannot back up " + source + ": " + open.cannot_check);
  try {
    const Connection from(open.name, open.flags, source);
    const Connection to(tmp, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    sqlite3_backup* b = sqlite3_backup_init(to.get(), "main", from.get(), "main");
    if (!b) throw std::runtime_error(std::string("cannot start the backup: ") + sqlite3_errmsg(to.get()));
    // All pages in one step: one read snapshot of the source; a busy or
    // locked source (a checkpoint) is retried.
    int rc = SQLITE_OK;
    for (int attempt = 0; attempt < 200; ++attempt) {
      rc = sqlite3_backup_step(b, -1);
      if (rc != SQLITE_BUSY && rc != SQLITE_LOCKED) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    sqlite3_backup_finish(b);
    if (rc != SQLITE_DONE) throw std::runtime_error(std::string("the backup failed: ") + sqlite3_errstr(rc));
    // The copy keeps the source's WAL flag; as a rollback-journal file it is
    // one self-contained file (a server switches it back to WAL when it opens it).
    sqlite::exec(to.get(), "PRAGMA journal_mode=DELETE");
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  StoreCheckReport report = check_file(tmp, std::nullopt);
  for (const char* suffix : {"-journal", "-wal", "-shm"}) fs::remove(tmp + suffix, ec);
  if (!report.ok()) {
    fs::remove(tmp, ec);
    throw std::runtime_error("the copy of " + source + " fails its check, so it was not kept:\n" + report.text() +
                             "run ftclab store check --data " + data_dir);
  }
  fs::rename(tmp, dest);
  sync_parent_folder(dest);
  write_high_water(dest, {report.store_id, report.highest_job_id}, true);
  report.file = dest;
  report.marker = HighWater{report.store_id, report.highest_job_id};
  return report;
}

}  // namespace ftclab::server
