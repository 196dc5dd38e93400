#include "server/store_checksum.hpp"

#include <sqlite3.h>

#include <stdexcept>

namespace ftclab::server {

long long row_checksum(std::string_view table, long long job_id, std::string_view key, std::string_view data) {
  const std::string header = std::to_string(job_id) + "/" + std::string(table) + "/" + std::string(key) + "\n";
  return static_cast<long long>(fnv1a64(data, fnv1a64(header)));
}

namespace {

std::string_view text_of(sqlite3_value* v) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_value_text(v));  // an integer becomes its decimal text
  return p ? std::string_view(p, static_cast<std::size_t>(sqlite3_value_bytes(v))) : std::string_view();
}

void checksum_function(sqlite3_context* ctx, int, sqlite3_value** args) {
  if (sqlite3_value_type(args[3]) == SQLITE_NULL) {
    sqlite3_result_null(ctx);
    return;
  }
  const auto* data = static_cast<const char*>(sqlite3_value_blob(args[3]));
  const std::string_view bytes(data ? data : "", static_cast<std::size_t>(sqlite3_value_bytes(args[3])));
  sqlite3_result_int64(ctx, row_checksum(text_of(args[0]), sqlite3_value_int64(args[1]), text_of(args[2]), bytes));
}

}  // namespace

void register_checksum_function(sqlite3* db) {
  if (sqlite3_create_function(db, "ftclab_checksum", 4, SQLITE_UTF8 | SQLITE_DETERMINISTIC, nullptr, checksum_function,
                              nullptr, nullptr) != SQLITE_OK)
    throw std::runtime_error(std::string("sqlite: cannot define ftclab_checksum: ") + sqlite3_errmsg(db));
}

}  // namespace ftclab::server
