// parse_json_text (core/util/json_parse.hpp), the one parser of JSON text
// from outside. Its contract, checked on every input:
//  - accepted: the text was valid UTF-8, the value equals what
//    nlohmann::json::parse gives, and it round-trips through dump and
//    parse_json_text equal;
//  - refused: a JsonTextError whose path is a JSON Pointer (under the
//    path_prefix given), whose message is valid UTF-8; and when nlohmann's own
//    parser accepts the text (and it holds no NUL byte, where that parser
//    stops), the refusal is one that parser does not make (a duplicate key
//    at a place that exists in nlohmann's value, or depth).
#include <cstdint>
#include <string>
#include <string_view>

#include "core/util/json_parse.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using nlohmann::json;
using namespace ftclab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  // nlohmann's own DOM parser, for comparison (it lets duplicates through, last wins).
  json reference;
  bool reference_ok = false;
  try {
    reference = json::parse(text);
    reference_ok = true;
  } catch (const json::exception&) {
  }

  json value;
  try {
    value = parse_json_text(text);
  } catch (const JsonTextError& e) {
    fuzz::check_spec_error(e);
    FTCLAB_FUZZ_CHECK(e.names_field(), e.what());
    // The same text under a prefix: the same refusal, its path under the prefix.
    try {
      (void)parse_json_text(text, JsonTextOptions{"/spec/a~1b", "the body"});
      fuzz::contract_broken("refused without a prefix, accepted with one", e.what());
    } catch (const JsonTextError& p) {
      FTCLAB_FUZZ_CHECK(p.problem() == e.problem(), p.what());
      FTCLAB_FUZZ_CHECK(p.path() == "/spec/a~1b" + e.path(), p.path() + " vs " + e.path());
      fuzz::check_spec_error(p, "/spec/a~1b");
    }
    // nlohmann's lexer ends the text at a NUL byte; parse_json_text refuses one.
    if (reference_ok && text.find('\0') == std::string_view::npos) {
      FTCLAB_FUZZ_CHECK(e.problem() == JsonTextProblem::duplicate_key || e.problem() == JsonTextProblem::too_deep, e.what());
      if (e.problem() == JsonTextProblem::duplicate_key) {
        FTCLAB_FUZZ_CHECK(!e.path().empty(), e.what());
        bool exists = false;
        try {
          exists = reference.contains(json::json_pointer(e.path()));
        } catch (const json::exception&) {
        }
        FTCLAB_FUZZ_CHECK(exists, e.what());
      }
    }
    return 0;
  }

  FTCLAB_FUZZ_CHECK(is_valid_utf8(text), "accepted text that is not UTF-8");
  FTCLAB_FUZZ_CHECK(reference_ok, "accepted text that nlohmann::json::parse refuses");
  FTCLAB_FUZZ_CHECK(value == reference, value.dump());
  // Accepted strings are valid UTF-8: the strict dump must not throw.
  std::string dumped;
  try {
    dumped = value.dump();
  } catch (const json::exception& e) {
    fuzz::contract_broken("an accepted value does not dump", e.what());
  }
  json again;
  try {
    again = parse_json_text(dumped);
  } catch (const JsonTextError& e) {
    fuzz::contract_broken("the dump of an accepted value is refused", std::string(e.what()) + "\n  " + dumped);
  }
  FTCLAB_FUZZ_CHECK(again == value, dumped);
  return 0;
}
