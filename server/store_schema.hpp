// The job store's schema (docs/server.md, "The store"): creating it, telling
// an ftclab store from any other file, SQLite's integrity check, and the
// migration of older versions. Used by JobStore when it opens a file and by
// the maintenance commands (store check, store backup).
#pragma once

#include <string>
#include <vector>

struct sqlite3;

namespace ftclab::server::schema {

inline constexpr int kVersion = 3;  // 1: no checksums; 2: no crash count

// Creates every table of a new store with this version and a new store id
// (the caller holds a write transaction).
void create(sqlite3* db);

// SQLite's `PRAGMA integrity_check`: empty when the file is sound, else its
// messages (at most `max`).
std::vector<std::string> integrity_errors(sqlite3* db, int max = 20);

// The schema version of an ftclab store. Throws std::runtime_error naming
// `file` when the tables or columns of an ftclab store are missing or the
// version is not one this build reads (kVersion, or an older one it migrates).
int check_ours(sqlite3* db, const std::string& file);

// Brings a store of version `from` to kVersion: adds and computes the
// checksums (register_checksum_function must be defined on `db`) and a store
// id. The caller holds a write transaction.
void migrate(sqlite3* db, int from);

// The highest job id the store has issued (AUTOINCREMENT's sqlite_sequence:
// deleted jobs count), 0 when none.
long long highest_issued_id(sqlite3* db);

// meta.store_id: random hex, fixed when the store is created (or migrated).
std::string store_id(sqlite3* db);

}  // namespace ftclab::server::schema
