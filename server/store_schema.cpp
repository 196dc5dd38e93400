#include "server/store_schema.hpp"

#include <random>
#include <stdexcept>

#include "server/sqlite_statement.hpp"

namespace ftclab::server::schema {
namespace {

// The schema of version 3; docs/server.md explains each column. Every
// stored document carries its checksum (server/store_checksum.hpp).
constexpr const char* kSchema = R"sql(
CREATE TABLE meta(
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE jobs(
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
  result TEXT,
  result_sum INTEGER,
  crashes INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX jobs_by_status ON jobs(status, id);
CREATE INDEX jobs_by_kind ON jobs(kind, id);
CREATE TABLE samples(
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  data BLOB NOT NULL,
  sum INTEGER NOT NULL,
  PRIMARY KEY(job_id, idx)
) WITHOUT ROWID;
CREATE TABLE history(
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  evaluation INTEGER NOT NULL,
  row TEXT NOT NULL,
  sum INTEGER NOT NULL,
  PRIMARY KEY(job_id, evaluation)
) WITHOUT ROWID;
CREATE TABLE artifacts(
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  content BLOB NOT NULL,
  sum INTEGER NOT NULL,
  PRIMARY KEY(job_id, name)
) WITHOUT ROWID;
)sql";

// The columns each version's tables must have (a prepared SELECT of them
// fails when one is missing).
struct TableColumns {
  const char* table;
  const char* v1;
  const char* v2;  // added in version 2
  const char* v3;  // added in version 3
};
constexpr TableColumns kColumns[] = {
    {"meta", "key, value", "", ""},
    {"jobs",
     "id, kind, name, status, spec, created_at, started_at, finished_at, progress_done, progress_total, attempts, "
     "resumed_from, error_code, error_message, error_path, brief, result",
     ", result_sum", ", crashes"},
    {"samples", "job_id, idx, data", ", sum", ""},
    {"history", "job_id, evaluation, row", ", sum", ""},
    {"artifacts", "job_id, name, content", ", sum", ""},
};

std::string new_store_id() {
  std::random_device rd;
  std::string id;
  const char* hex = "0123456789abcdef";
  for (int i = 0; i < 32; ++i) id += hex[rd() % 16];
  return id;
}

bool has_table(sqlite3* db, const std::string& name) {
  sqlite::Statement s(db, "SELECT 1 FROM sqlite_schema WHERE type='table' AND name=?");
  s.bind(1, name);
  return s.step();
}

void migrate_1_to_2(sqlite3* db);  // checksums and a store id

}  // namespace

void create(sqlite3* db) {
  sqlite::exec(db, kSchema);
  sqlite::Statement put(db, "INSERT INTO meta(key, value) VALUES('schema_version', ?), ('store_id', ?)");
  put.bind(1, std::to_string(kVersion)).bind(2, new_store_id()).run();
}

std::vector<std::string> integrity_errors(sqlite3* db, int max) {
  sqlite::Statement s(db, "PRAGMA integrity_check(" + std::to_string(max) + ")");
  std::vector<std::string> out;
  while (s.step()) {
    const std::string m = s.text(0);
    if (m != "ok") out.push_back(m);
  }
  return out;
}

int check_ours(sqlite3* db, const std::string& file) {
  const std::string not_ours = "the file " + file + " is an SQLite database but not an ftclab job store: ";
  for (const TableColumns& t : kColumns)
    if (!has_table(db, t.table)) throw std::runtime_error(not_ours + "it has no table " + t.table);
  std::string version;
  {
    sqlite::Statement get(db, "SELECT value FROM meta WHERE key='schema_version'");
    if (!get.step()) throw std::runtime_error(not_ours + "meta has no schema_version");
    version = get.text(0);
  }
  int v = 0;
  for (int known = 1; known <= kVersion; ++known)
    if (version == std::to_string(known)) v = known;
  if (v == 0)
    throw std::runtime_error("the job store " + file + " has schema version " + version + "; this build reads " +
                             std::to_string(kVersion) + " (and migrates 1 and 2)");
  for (const TableColumns& t : kColumns) {
    const std::string columns = std::string(t.v1) + (v >= 2 ? t.v2 : "") + (v >= 3 ? t.v3 : "");
    try {
      sqlite::Statement probe(db, "SELECT " + columns + " FROM " + t.table + " LIMIT 0");
    } catch (const StoreCorrupt&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error(not_ours + "table " + t.table + " lacks columns of schema version " + version + " (" +
                               e.what() + ")");
    }
  }
  return v;
}

void migrate(sqlite3* db, int from) {
  if (from == kVersion) return;
  if (from < 1 || from > kVersion) throw std::logic_error("no migration from schema version " + std::to_string(from));
  if (from == 1) migrate_1_to_2(db);
  sqlite::exec(db, R"sql(
ALTER TABLE jobs ADD COLUMN crashes INTEGER NOT NULL DEFAULT 0;
UPDATE meta SET value='3' WHERE key='schema_version';
)sql");
}

namespace {
void migrate_1_to_2(sqlite3* db) {
  sqlite::exec(db, R"sql(
ALTER TABLE jobs ADD COLUMN result_sum INTEGER;
UPDATE jobs SET result_sum = ftclab_checksum('jobs', id, 'result', result) WHERE result IS NOT NULL;
ALTER TABLE samples ADD COLUMN sum INTEGER NOT NULL DEFAULT 0;
UPDATE samples SET sum = ftclab_checksum('samples', job_id, idx, data);
ALTER TABLE history ADD COLUMN sum INTEGER NOT NULL DEFAULT 0;
UPDATE history SET sum = ftclab_checksum('history', job_id, evaluation, row);
ALTER TABLE artifacts ADD COLUMN sum INTEGER NOT NULL DEFAULT 0;
UPDATE artifacts SET sum = ftclab_checksum('artifacts', job_id, name, content);
UPDATE meta SET value='2' WHERE key='schema_version';
)sql");
  sqlite::Statement put(db, "INSERT OR REPLACE INTO meta(key, value) VALUES('store_id', ?)");
  put.bind(1, new_store_id()).run();
}
}  // namespace

long long highest_issued_id(sqlite3* db) {
  if (!has_table(db, "sqlite_sequence")) return 0;
  sqlite::Statement s(db, "SELECT seq FROM sqlite_sequence WHERE name='jobs'");
  return s.step() ? s.integer(0) : 0;
}

std::string store_id(sqlite3* db) {
  sqlite::Statement s(db, "SELECT value FROM meta WHERE key='store_id'");
  return s.step() ? s.text(0) : std::string();
}

}  // namespace ftclab::server::schema
