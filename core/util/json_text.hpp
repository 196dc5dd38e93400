// The one way ftclab turns a JSON value into text. Strings that reach a
// document from outside (a request path, a query parameter, a file name) may
// hold bytes that are not UTF-8; nlohmann's plain dump() throws on them, and
// a throw while answering an error took the service down. Here such bytes
// become U+FFFD, so serialising never throws and its output is valid UTF-8.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ftclab {

// `indent` < 0: compact; otherwise pretty-printed with that many spaces.
inline std::string json_text(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace ftclab
