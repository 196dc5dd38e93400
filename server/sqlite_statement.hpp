// Thin RAII wrappers over SQLite's C API for the job store and its
// maintenance commands: a prepared statement, a transaction, one-shot SQL.
// Errors throw std::runtime_error with SQLite's message; a file SQLite finds
// damaged (SQLITE_CORRUPT, SQLITE_NOTADB) throws StoreCorrupt; a write the
// disk refused (SQLITE_FULL, SQLITE_IOERR) throws StorageError.
#pragma once

#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/util/storage_error.hpp"
#include "server/job_store.hpp"

namespace ftclab::server::sqlite {

inline bool is_damage(int rc) {
  const int primary = rc & 0xff;
  return primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB;
}

// SQLite could not write or read its files: the disk is full (SQLITE_FULL,
// or an I/O error whose errno says no room) or the device failed.
inline bool is_storage_failure(int rc) {
  const int primary = rc & 0xff;
  return primary == SQLITE_FULL || primary == SQLITE_IOERR;
}

// The errno of SQLite's last failed file operation on `db` (0: none known).
// sqlite3_system_errno reads errno after SQLite has made other calls, so the
// unix VFS's own record of the failing file comes first: the WAL's (where
// WAL-mode writes go), then the main file's.
inline int last_errno(sqlite3* db) {
  int err = 0;
  sqlite3_file* wal = nullptr;
  if (sqlite3_file_control(db, "main", SQLITE_FCNTL_JOURNAL_POINTER, &wal) == SQLITE_OK && wal && wal->pMethods &&
      wal->pMethods->xFileControl(wal, SQLITE_FCNTL_LAST_ERRNO, &err) == SQLITE_OK && err != 0)
    return err;
  err = 0;
  if (sqlite3_file_control(db, "main", SQLITE_FCNTL_LAST_ERRNO, &err) == SQLITE_OK && err != 0) return err;
  return sqlite3_system_errno(db);
}

// Throws the error of `rc`: StoreCorrupt for damage, StorageError naming the
// database file for a storage failure, else std::runtime_error.
[[noreturn]] inline void throw_error(sqlite3* db, int rc, const std::string& what, const std::string& message) {
  if (is_damage(rc)) throw StoreCorrupt(what + ": " + message);
  if (db && is_storage_failure(rc)) {
    const int err = last_errno(db);
    const char* name = sqlite3_db_filename(db, "main");
    const std::string file = name ? name : "";
    const bool no_space = (rc & 0xff) == SQLITE_FULL || is_no_space_errno(err);
    const int extended = sqlite3_extended_errcode(db);
    const bool reading = extended == SQLITE_IOERR_READ || extended == SQLITE_IOERR_SHORT_READ;
    throw StorageError(file, no_space,
                       std::string(reading ? "cannot read" : "cannot write") + " the job store " + file + ": " + message +
                           (err != 0 ? std::string(" (") + std::strerror(err) + ")" : std::string()));
  }
  throw std::runtime_error(what + ": " + message);
}

[[noreturn]] inline void fail(sqlite3* db, int rc, const std::string& what) {
  throw_error(db, rc, what, db ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
}

// Runs SQL without results (several statements allowed).
inline void exec(sqlite3* db, const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string m = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw_error(db, rc, "sqlite", m);
  }
}

// A prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    const int rc = sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr);
    if (rc != SQLITE_OK) fail(db, rc, "sqlite prepare");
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
    fail(db_, rc, "sqlite step");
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
    return sqlite3_column_type(stmt_, c) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                        : sqlite3_column_double(stmt_, c);
  }
  bool is_null(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  std::string text(int c) const {
    const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, c));
    const int n = sqlite3_column_bytes(stmt_, c);
    return p ? std::string(p, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail(db_, rc, "sqlite bind");
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN ... COMMIT; rolled back when the scope is left by an exception.
class Transaction {
 public:
  // write: BEGIN IMMEDIATE, the write lock at once; else a read snapshot.
  explicit Transaction(sqlite3* db, bool write = true) : db_(db) { exec(db, write ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED"); }
  ~Transaction() {
    if (!committed_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() {
    exec(db_, "COMMIT");
    committed_ = true;
  }

 private:
  sqlite3* db_;
  bool committed_ = false;
};

}  // namespace ftclab::server::sqlite
