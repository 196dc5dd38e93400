#include "server/http_exchange.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "core/util/json_parse.hpp"
#include "core/util/json_text.hpp"

namespace ftclab::server {

using nlohmann::json;

namespace {

// application/json, or any application/...+json, with or without parameters.
bool is_json_media_type(std::string type) {
  type = type.substr(0, type.find(';'));
  type.erase(std::remove_if(type.begin(), type.end(), [](unsigned char c) { return std::isspace(c); }), type.end());
  std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::tolower(c); });
  const std::string suffix = "+json";
  return type == "application/json" ||
         (type.rfind("application/", 0) == 0 && type.size() > suffix.size() &&
          type.compare(type.size() - suffix.size(), suffix.size(), suffix) == 0);
}

}  // namespace

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(json_text(body, 2) + "\n", kJsonType);
}

void send_error(httplib::Response& res, const ApiError& e) {
  res.status = e.status();
  res.set_content(json_text(error_json(e), 2) + "\n", kJsonType);
  if (e.status() == 401) res.set_header("WWW-Authenticate", "Bearer realm=\"ftclab\"");
}

void require_json_content_type(const httplib::Request& req) {
  // A body without a Content-Type is refused too: a cross-site form or a
  // text/plain fetch must not pass for JSON.
  const bool empty = req.get_header_value("Content-Length") == "0" && !req.has_header("Transfer-Encoding");
  if (!req.has_header("Content-Type") && empty) return;  // an empty POST (cancel, retry) needs no type
  if (!req.has_header("Content-Type"))
    throw ApiError(415, "unsupported_media_type", "the body must be JSON and say so: Content-Type: application/json");
  if (!is_json_media_type(req.get_header_value("Content-Type")))
    throw ApiError(415, "unsupported_media_type",
                   "the body must be JSON (Content-Type: application/json), got Content-Type: " +
                       req.get_header_value("Content-Type"));
}

json parse_body(const std::string& text, const Limits& limits) {
  if (text.size() > limits.max_body_bytes)
    throw ApiError(413, "payload_too_large", "the body is larger than " + std::to_string(limits.max_body_bytes) + " bytes");
  json body;
  try {
    body = parse_json_text(text, {"", "the body", limits.max_json_depth});
  } catch (const SpecError& e) {
    throw ApiError(400, "invalid_json", e.message(), e.path());
  }
  if (!body.is_object()) throw ApiError(400, "invalid_request", "the body must be a JSON object");
  return body;
}

long long path_id(const httplib::Request& req, std::size_t group) {
  const std::string s = req.matches[static_cast<int>(group)];
  try {
    std::size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  return -1;  // too large: no such job
}

long long query_int(const httplib::Request& req, const char* name, long long fallback, long long lo, long long hi) {
  if (!req.has_param(name)) return fallback;
  const std::string s = req.get_param_value(name);
  long long v = 0;
  try {
    std::size_t used = 0;
    v = std::stoll(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    throw ApiError(400, "invalid_parameter", std::string("query parameter ") + name + " must be an integer, got '" + s + "'");
  }
  if (v < lo || v > hi)
    throw ApiError(400, "invalid_parameter", std::string("query parameter ") + name + " must be in [" +
                                                 std::to_string(lo) + ", " + std::to_string(hi) + "], got " + s);
  return v;
}

}  // namespace ftclab::server
