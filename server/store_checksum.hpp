// The checksum stored beside every result, sample, history row and artifact
// of the job store (docs/server.md, "Integrity"). FNV-1a 64 over a short
// header that names the row ("7/samples/12\n": job id, table, key) and then
// the row's bytes, so that a row moved to another job or key fails as well
// as a flipped bit. Stored as SQLite INTEGER (the 64 bits as signed).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/util/fnv1a.hpp"

struct sqlite3;

namespace ftclab::server {

using ftclab::fnv1a64;  // core/util/fnv1a.hpp

// The stored checksum of the row (`table`, `job_id`, `key`) holding `data`.
long long row_checksum(std::string_view table, long long job_id, std::string_view key, std::string_view data);

// Defines the SQL function ftclab_checksum(table, job_id, key, data) =
// row_checksum on the connection (NULL when data is NULL; an integer key is
// taken as its decimal text), for migrations and whole-store checks.
void register_checksum_function(sqlite3* db);

}  // namespace ftclab::server
