// The high-water marker beside a job store file (FILE.high-water): the
// store's id and the highest job id it has issued, rewritten atomically after
// each new job commits. A store that holds fewer ids than its marker names
// (replaced by an older backup or an empty file, or swapped for another
// store) has lost jobs, and the server refuses to start on it.
#pragma once

#include <optional>
#include <string>

namespace ftclab::server {

struct HighWater {
  std::string store_id;  // meta.store_id of the store that wrote the marker
  long long job_id = 0;  // highest job id issued (ids are never reused)
};

// FILE + ".high-water".
std::string high_water_file(const std::string& store_file);

// The marker of `store_file`; nothing when there is none (or it is empty). Throws
// std::runtime_error naming the marker when it cannot be read or parsed.
std::optional<HighWater> read_high_water(const std::string& store_file);

// Writes the marker through a temporary file renamed into place;
// `durable`: fsync the file and the folder (a power cut keeps it). Throws
// std::runtime_error on failure.
void write_high_water(const std::string& store_file, const HighWater& mark, bool durable);

// fsync of the folder holding `file`, so that a rename into it survives a
// power cut. Throws std::runtime_error on failure.
void sync_parent_folder(const std::string& file);

}  // namespace ftclab::server
