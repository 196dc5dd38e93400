// What every harness of tests/fuzz shares: a contract check that stops the
// run (libFuzzer reports an abort as a crash and keeps the input), and the
// checks of a SpecError that every parser's refusal must pass.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/util/error.hpp"
#include "core/util/json_parse.hpp"

namespace ftclab::fuzz {

[[noreturn]] inline void contract_broken(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz contract broken: %s\n  %.*s\n", what, static_cast<int>(std::min<std::size_t>(detail.size(), 2000)),
               detail.data());
  std::abort();
}

#define FTCLAB_FUZZ_CHECK(cond, detail)                        \
  do {                                                         \
    if (!(cond)) ::ftclab::fuzz::contract_broken(#cond, (detail)); \
  } while (0)

// RFC 6901: "" or a sequence of "/" + reference token, in which "~" is only
// ever followed by "0" or "1"; and valid UTF-8, as it is placed into JSON.
inline bool is_json_pointer(std::string_view p) {
  if (!p.empty() && p.front() != '/') return false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p[i] == '~' && (i + 1 >= p.size() || (p[i + 1] != '0' && p[i + 1] != '1'))) return false;
  return is_valid_utf8(p);
}

// A parser's refusal: a path that is a JSON Pointer under `prefix`, and a
// message and what() that are valid UTF-8 (they go into JSON answers).
inline void check_spec_error(const SpecError& e, std::string_view prefix = "") {
  FTCLAB_FUZZ_CHECK(is_json_pointer(e.path()), e.path());
  FTCLAB_FUZZ_CHECK(e.path().compare(0, prefix.size(), prefix) == 0 || !e.names_field(), e.path());
  FTCLAB_FUZZ_CHECK(is_valid_utf8(e.message()), e.message());
  FTCLAB_FUZZ_CHECK(is_valid_utf8(e.what()), e.what());
  FTCLAB_FUZZ_CHECK(!e.message().empty(), e.what());
}

// The document a spec harness parses: the fuzzer's bytes through the one
// JSON text parser (its refusals checked), or nothing.
inline bool read_document(const std::uint8_t* data, std::size_t size, nlohmann::json& doc) {
  try {
    doc = parse_json_text(std::string_view(reinterpret_cast<const char*>(data), size));
    return true;
  } catch (const SpecError& e) {
    check_spec_error(e);
    return false;
  }
}

// Runs `parse`, `to_json` and `parse` again on a document: a refusal must
// be a well-formed SpecError; an accepted document's normalised form must be
// accepted again and normalise to itself.
template <class Parse, class ToJson>
void check_spec_round_trip(const nlohmann::json& doc, Parse parse, ToJson to_json) {
  nlohmann::json normal;
  try {
    normal = to_json(parse(doc));
  } catch (const SpecError& e) {
    check_spec_error(e);
    return;
  }
  nlohmann::json again;
  try {
    again = to_json(parse(normal));
  } catch (const SpecError& e) {
    contract_broken("the normalised document is refused", std::string(e.what()) + "\n  normalised: " + normal.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  FTCLAB_FUZZ_CHECK(again == normal, "normalised: " + normal.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                                         "\n  again: " + again.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

}  // namespace ftclab::fuzz
