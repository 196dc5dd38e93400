// Reading a request and writing an answer, as every handler does: JSON
// bodies and error bodies, the body's size, depth and syntax checked, path
// and query parameters read with an ApiError for a bad one.
#pragma once

#include <httplib.h>

#include <string>

#include <nlohmann/json.hpp>

#include "server/errors.hpp"
#include "server/jobs.hpp"

namespace ftclab::server {

inline constexpr const char* kJsonType = "application/json";

void send_json(httplib::Response& res, int status, const nlohmann::json& body);
void send_error(httplib::Response& res, const ApiError& e);

// 415 unless the request's Content-Type is absent or JSON (application/json,
// application/...+json, any parameters): checked before a body is read.
void require_json_content_type(const httplib::Request& req);
// A request body as a JSON object, within the limits (413 too large, 400
// too deep or not JSON).
nlohmann::json parse_body(const std::string& body, const Limits& limits);

// The integer of a route's {id} group; -1 when it does not fit (no such job).
long long path_id(const httplib::Request& req, std::size_t group);
// A query parameter as an integer in [lo, hi] (absent: `fallback`); 400 otherwise.
long long query_int(const httplib::Request& req, const char* name, long long fallback, long long lo, long long hi);

}  // namespace ftclab::server
