// The service's one error type and its JSON form. Every error response is
// {"error": {"code", "message", "path"}}: `code` a stable snake_case word,
// `message` for people, `path` the JSON Pointer of the offending field of the
// request body ("" when the error is not about one field). A 500 never
// carries internals: its message is generic and the details go to the log.
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "core/util/error.hpp"
#include "core/util/storage_error.hpp"
#include "server/job_store.hpp"

namespace ftclab::server {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message, std::string path = "")
      : std::runtime_error(message), status_(status), code_(std::move(code)), path_(std::move(path)) {}
  int status() const { return status_; }                // HTTP status, 4xx or 500
  const std::string& code() const { return code_; }    // e.g. "invalid_spec"
  const std::string& path() const { return path_; }    // JSON Pointer into the request body
  std::string message() const { return what(); }

 private:
  int status_;
  std::string code_;
  std::string path_;
};

// {"error": {"code": ..., "message": ..., "path": ...}}
nlohmann::json error_json(const std::string& code, const std::string& message, const std::string& path = "");
nlohmann::json error_json(const ApiError& e);

// A SpecError about a document that sits at `prefix` in the request body
// (e.g. "/spec"): 400 invalid_spec with the path prefixed.
ApiError invalid_spec(const SpecError& e, const std::string& prefix);

// 500 store_corrupt for damaged stored data: names the job (when one) and
// points to `ftclab store check`, never the damaged bytes.
ApiError store_corrupt_error(const StoreCorrupt& e);

// 503 storage_full or io_error: the server's storage refused an operation (the
// disk is full, an I/O error); it may pass, so the request can be repeated.
// The file and the system's message go to the log.
ApiError storage_error(const StorageError& e);

// The code word for a status without a more specific one ("not_found", ...).
std::string default_code(int status);

}  // namespace ftclab::server
