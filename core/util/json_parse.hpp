// The one parser of JSON text that comes from outside (files, request bodies,
// command-line values): nlohmann's SAX parser with a handler that builds the
// value and knows the JSON Pointer of where it is, so that every refusal
// names a place in the document.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/util/error.hpp"

namespace ftclab {

struct JsonTextOptions {
  std::string path_prefix;  // JSON Pointer at which the document sits; errors are under it ("": its own document)
  std::string source;       // what the text is, named in messages ("'spec.json'", "the body"; "": nothing)
  int max_depth = 64;       // arrays and objects nested at most
};

enum class JsonTextProblem { syntax, duplicate_key, number_range, too_deep };

// A refusal of the parser: a SpecError that also says which kind it is.
class JsonTextError : public SpecError {
 public:
  JsonTextError(JsonTextProblem problem, const std::string& path, const std::string& message)
      : SpecError(path, message, /*whole_document=*/path.empty()), problem_(problem) {}
  JsonTextProblem problem() const { return problem_; }

 private:
  JsonTextProblem problem_;
};

// `text` as one JSON value (RFC 8259; a leading UTF-8 BOM is skipped). The
// value equals what nlohmann::json::parse gives, or JsonTextError is thrown:
//  - duplicate_key, at the repeated key: `duplicate key "dt"`
//  - number_range, at the number (1e999, -1e999, 400 digits; an underflow
//    such as 1e-999 reads as 0): `number out of range of a double: 1e999`
//  - too_deep, at the array or object that opens one level too deep
//  - syntax, invalid UTF-8 included, at the innermost array or object open
//    at that byte ("" for the whole document): `invalid JSON at byte 12
//    (line 1, column 12): syntax error while parsing value - ...`
// Paths are under options.path_prefix; messages are valid UTF-8 whatever
// the text holds.
nlohmann::json parse_json_text(std::string_view text, const JsonTextOptions& options = {});

// Whether `text` is well-formed UTF-8 (no overlong forms, surrogates or
// code points above U+10FFFF).
bool is_valid_utf8(std::string_view text);

// `text` with every byte that is not part of well-formed UTF-8 written as
// \xHH, so that it can be placed into JSON or a message.
std::string escape_invalid_utf8(std::string_view text);

}  // namespace ftclab
