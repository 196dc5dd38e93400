#include "core/util/json_parse.hpp"

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "core/util/json_reader.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// nlohmann's message without its "[json.exception.parse_error.101] " tag
// and the position it repeats: "parse error at line 1, column 5: syntax
// error ..." -> {"line 1, column 5", "syntax error ..."}.
std::pair<std::string, std::string> split_parse_message(const std::string& what) {
  std::string text = what;
  if (!text.empty() && text[0] == '[') {
    const auto close = text.find("] ");
    if (close != std::string::npos) text = text.substr(close + 2);
  }
  const std::string at = "parse error at ";
  if (text.rfind(at, 0) == 0) {
    const auto colon = text.find(": ", at.size());
    if (colon != std::string::npos) return {text.substr(at.size(), colon - at.size()), text.substr(colon + 2)};
  }
  if (text.rfind("parse error: ", 0) == 0) text = text.substr(13);
  return {"", text};
}

// A number's text for a message: long ones (a 400-digit integer) shortened.
std::string number_text(const std::string& token) {
  constexpr std::size_t kShown = 24;
  if (token.size() <= kShown + 8) return token;
  return token.substr(0, kShown) + "... (" + std::to_string(token.size()) + " characters)";
}

// Builds the value as nlohmann's own DOM parser does, and refuses what that
// parser lets through or reports without a place.
class StrictBuilder {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  explicit StrictBuilder(const JsonTextOptions& options) : options_(options) {}

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(number_integer_t v) { return put(v); }
  bool number_unsigned(number_unsigned_t v) { return put(v); }
  bool number_float(number_float_t v, const string_t& text) {
    if (!std::isfinite(v)) return out_of_range(text);  // the parser reports these itself; never let one through
    return put(v);
  }
  bool string(string_t& v) { return put(std::move(v)); }
  bool binary(binary_t&) {  // JSON text has no binary values
    return fail(JsonTextProblem::syntax, container_path(), "invalid JSON: a binary value");
  }

  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(string_t& k) {
    Frame& top = open_.back();
    if (top.value->contains(k))
      return fail(JsonTextProblem::duplicate_key, spec::join(top.path, k), "duplicate key " + json(k).dump() + in_source());
    key_ = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& ex) {
    if (ex.id == 406) return out_of_range(last_token);  // "number overflow": beyond a double
    const auto [where, why] = split_parse_message(ex.what());
    std::string message = "invalid JSON";
    if (!options_.source.empty()) message += " in " + options_.source;
    message += " at byte " + std::to_string(position);
    if (!where.empty()) message += " (" + where + ")";
    message += ": " + why;
    return fail(JsonTextProblem::syntax, container_path(), escape_invalid_utf8(message));
  }

  json take() { return std::move(root_); }
  const std::optional<JsonTextError>& error() const { return error_; }

 private:
  struct Frame {
    json* value;
    std::string path;  // without the prefix
  };

  std::string in_source() const { return options_.source.empty() ? "" : " (in " + options_.source + ")"; }

  // The pointer of the innermost open container ("" at the top level).
  std::string container_path() const { return open_.empty() ? "" : open_.back().path; }

  // The pointer of the value about to be placed.
  std::string value_path() const {
    if (open_.empty()) return "";
    const Frame& top = open_.back();
    return top.value->is_object() ? spec::join(top.path, key_) : spec::join(top.path, top.value->size());
  }

  bool out_of_range(const std::string& token) {
    return fail(JsonTextProblem::number_range, value_path(),
                "number out of range of a double: " + escape_invalid_utf8(number_text(token)) + in_source());
  }

  bool fail(JsonTextProblem problem, const std::string& path, const std::string& message) {
    if (!error_) error_.emplace(problem, options_.path_prefix + path, message);
    return false;
  }

  // Places a value where the parser is.
  bool put(json&& v) {
    place(std::move(v));
    return true;
  }

  // The stored value. Pointers to open containers stay valid: an array gets
  // no new element while one of its elements is open.
  json* place(json&& v) {
    if (open_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json& top = *open_.back().value;
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    json& slot = top[key_];
    slot = std::move(v);
    return &slot;
  }

  bool open(json&& container) {
    const std::string path = value_path();
    if (static_cast<int>(open_.size()) >= options_.max_depth)
      return fail(JsonTextProblem::too_deep, path,
                  "nests deeper than " + std::to_string(options_.max_depth) + " levels" + in_source());
    open_.push_back({place(std::move(container)), path});
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  const JsonTextOptions& options_;
  json root_;
  std::vector<Frame> open_;
  std::string key_;  // the key of the value about to be placed in the innermost object
  std::optional<JsonTextError> error_;
};

// Length of the well-formed UTF-8 sequence at text[i], 0 if there is none (RFC 3629).
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n;
  unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;       // overlong
    else if (c == 0xED) hi = 0x9F;  // surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;       // overlong
    else if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

json parse_json_text(std::string_view text, const JsonTextOptions& options) {
  // nlohmann's lexer takes a NUL byte for the end of the input, so that
  // "1\0<anything>" would read as 1 (found by tests/fuzz/fuzz_json_parse).
  // No JSON text holds a raw NUL: the text before it is parsed (its errors,
  // an unfinished value among them, reported as usual), and a complete value
  // followed by a NUL is refused at the whole document.
  const std::size_t nul = text.find('\0');
  StrictBuilder builder(options);
  const bool ok = json::sax_parse(text.substr(0, nul), &builder, json::input_format_t::json, /*strict=*/true);
  if (builder.error()) throw *builder.error();
  if (!ok) throw JsonTextError(JsonTextProblem::syntax, options.path_prefix, "invalid JSON");  // not expected
  if (nul != std::string_view::npos) {
    std::string message = "invalid JSON";
    if (!options.source.empty()) message += " in " + options.source;
    throw JsonTextError(JsonTextProblem::syntax, options.path_prefix,
                        message + " at byte " + std::to_string(nul + 1) + ": a NUL byte after the value");
  }
  return builder.take();
}

bool is_valid_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string escape_invalid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n > 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      static const char* const kHex = "0123456789ABCDEF";
      const auto c = static_cast<unsigned char>(text[i++]);
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

}  // namespace ftclab
