// Maintenance of a data folder's job store, safe while a server runs on it:
// the whole check (`ftclab store check`) and the online backup (`ftclab store
// backup`). docs/server.md, "Integrity", is the operator's guide.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "server/store_marker.hpp"

namespace ftclab::server {

// DATA/ftclab.db: the store file of a data folder.
std::string store_file_in(const std::string& data_dir);

// A stored row that fails its checksum.
struct StoreDamage {
  long long job_id = 0;
  std::string what;  // "result", "sample 12", "history row 3", "artifact history_header"
};

struct StoreCheckReport {
  std::string file;
  std::vector<std::string> problems;  // the file as a whole: unreadable, not ours, integrity check, lost jobs
  std::vector<StoreDamage> damaged;   // rows that fail their checksums
  std::vector<std::string> notes;     // worth saying, not damage (a version-1 store has no checksums yet, read-only media)
  std::string cannot_check;           // why the store could not be read here at all ("" : it was checked)
  int schema_version = 0;
  std::string store_id;
  long long highest_job_id = 0;       // the store's highest issued id
  std::optional<HighWater> marker;    // the folder's high-water marker
  long long jobs = 0, results = 0, samples = 0, history_rows = 0, artifacts = 0;  // rows read
  bool ok() const { return cannot_check.empty() && problems.empty() && damaged.empty(); }
  // The lines `ftclab store check` prints, ending with "ok", "DAMAGED: …" or
  // "NOT CHECKED: …".
  std::string text() const;
};

// Checks DATA/ftclab.db without changing it: SQLite's integrity_check, the
// schema, the high-water marker and every stored checksum, in one read
// snapshot. On read-only media (or a folder it may not write) a store whose
// write-ahead log holds no changes is read as immutable (a note says so).
// A damaged store is reported, not thrown; throws
// std::runtime_error only when the folder holds no store file.
StoreCheckReport check_store(const std::string& data_dir);

// Copies the store of `data_dir` to DEST/ftclab.db with SQLite's online
// backup (one consistent snapshot; a server on `data_dir` keeps serving and
// writing), checks the copy as check_store does, then renames it into place
// and writes DEST's high-water marker: DEST is a data folder a server can
// start on. DEST is created; an earlier backup there is replaced only by a
// copy that passed its check. Throws std::runtime_error when the copy cannot
// be made or fails its check (nothing is left in DEST then). A store on
// read-only media is read as check_store reads it. Returns the copy's report.
StoreCheckReport backup_store(const std::string& data_dir, const std::string& dest_dir);

}  // namespace ftclab::server
