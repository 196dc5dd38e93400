#include "server/errors.hpp"

namespace ftclab::server {

nlohmann::json error_json(const std::string& code, const std::string& message, const std::string& path) {
  return {{"error", {{"code", code}, {"message", message}, {"path", path}}}};
}

nlohmann::json error_json(const ApiError& e) { return error_json(e.code(), e.message(), e.path()); }

ApiError invalid_spec(const SpecError& e, const std::string& prefix) {
  return ApiError(400, "invalid_spec", e.message(), prefix + e.path());
}

ApiError store_corrupt_error(const StoreCorrupt& e) {
  const std::string whose = e.job_id > 0 ? "the stored data of job " + std::to_string(e.job_id) : std::string("the job store");
  return ApiError(500, "store_corrupt", whose + " is damaged and is not served; the server log has the details, and "
                                                "ftclab store check lists what is damaged");
}

ApiError storage_error(const StorageError& e) {
  return ApiError(503, e.code(),
                  std::string("the server's storage refused an operation (") +
                      (e.no_space() ? "no space left" : "an I/O error") +
                      "); try again later (the server log has the details)");
}

std::string default_code(int status) {
  switch (status) {
    case 400: return "bad_request";
    case 401: return "unauthorized";
    case 403: return "forbidden";
    case 404: return "not_found";
    case 405: return "method_not_allowed";
    case 409: return "conflict";
    case 413: return "payload_too_large";
    case 414: return "uri_too_long";
    case 408: return "request_timeout";
    case 415: return "unsupported_media_type";
    case 416: return "range_not_satisfiable";
    case 431: return "header_too_large";
    case 429: return "too_many_requests";
    case 503: return "unavailable";
    default: return status >= 500 ? "internal" : "error";
  }
}

}  // namespace ftclab::server
