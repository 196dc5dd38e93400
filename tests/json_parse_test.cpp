// The strict JSON text parser: the same value as nlohmann's parser where the
// text is good, and a JsonTextError at the exact JSON Pointer where it is not.
#include "core/util/json_parse.hpp"

#include <string>

#include <gtest/gtest.h>

namespace ftclab {
namespace {

using nlohmann::json;

struct Refusal {
  JsonTextProblem problem;
  std::string path;
  std::string message;
  bool names_field;
};

Refusal refusal(std::string_view text, const JsonTextOptions& options = {}) {
  try {
    const json j = parse_json_text(text, options);
    ADD_FAILURE() << "accepted: " << j.dump();
  } catch (const JsonTextError& e) {
    return {e.problem(), e.path(), e.message(), e.names_field()};
  }
  return {JsonTextProblem::syntax, "<accepted>", "", false};
}

TEST(JsonParse, GivesWhatNlohmannGives) {
  for (const char* text : {R"({"a": [1, -2, 3.5, 18446744073709551615, -9223372036854775808, 1e308], "b": {"c": null}})",
                           R"([true, false, "x\u00e9\ud83d\ude00", {}, [], [[]]])", "0", "\"s\"", "  [1,2]  ",
                           "\xEF\xBB\xBF{\"bom\": 1}", R"({"a~b/c": 1, "": 2})"}) {
    const json expected = json::parse(text);
    const json got = parse_json_text(text);
    EXPECT_EQ(got, expected) << text;
    EXPECT_EQ(got.dump(), expected.dump()) << text;  // same number types (unsigned, integer, float)
  }
  EXPECT_EQ(parse_json_text("1e-999"), json(0.0));  // an underflow is a double: 0
  EXPECT_EQ(parse_json_text("12345678901234567890123"), json(1.2345678901234568e22));  // beyond int64, within double
}

// nlohmann's lexer stops at a NUL byte; what follows one must not be ignored
// (found by tests/fuzz/fuzz_json_parse: "999...\0<garbage>" read as a number).
TEST(JsonParse, ANulByteIsNeverTheEndOfTheText) {
  using namespace std::string_literals;
  Refusal r = refusal("1\0garbage"s);
  EXPECT_EQ(r.problem, JsonTextProblem::syntax);
  EXPECT_EQ(r.path, "");
  EXPECT_TRUE(r.names_field);
  EXPECT_NE(r.message.find("NUL byte"), std::string::npos) << r.message;
  r = refusal("{\"a\":{\"b\":1}}\0\xff"s, JsonTextOptions{"/spec", "the body"});
  EXPECT_EQ(r.path, "/spec");
  EXPECT_NE(r.message.find("in the body at byte 14"), std::string::npos) << r.message;
  r = refusal("{\"a\":[1,\0]}"s);  // inside a value: an unfinished value, at its container
  EXPECT_EQ(r.problem, JsonTextProblem::syntax);
  EXPECT_EQ(r.path, "/a");
  r = refusal("[\"x\0y\"]"s);
  EXPECT_EQ(r.problem, JsonTextProblem::syntax);
  EXPECT_EQ(r.path, "");
}

TEST(JsonParse, NumbersBeyondADoubleAreRefusedAtTheNumber) {
  Refusal r = refusal(R"({"simulation": {"dt": 1e999}})");
  EXPECT_EQ(r.problem, JsonTextProblem::number_range);
  EXPECT_EQ(r.path, "/simulation/dt");
  EXPECT_EQ(r.message, "number out of range of a double: 1e999");
  r = refusal(R"({"simulation": {"duration": 1, "dt": -1e999}})");
  EXPECT_EQ(r.path, "/simulation/dt");
  EXPECT_EQ(r.message, "number out of range of a double: -1e999");
  const std::string digits(400, '7');
  r = refusal(R"({"samples": )" + digits + "}");
  EXPECT_EQ(r.problem, JsonTextProblem::number_range);
  EXPECT_EQ(r.path, "/samples");
  EXPECT_EQ(r.message, "number out of range of a double: " + digits.substr(0, 24) + "... (400 characters)");
  r = refusal("[1, 2, [3, -" + digits + "]]");
  EXPECT_EQ(r.path, "/2/1");
  r = refusal("1E400");
  EXPECT_EQ(r.path, "");
  EXPECT_TRUE(r.names_field);  // the whole document: the CLI prints "/"
  // Under a prefix, with the source named.
  r = refusal("1e999", {"/simulation/dt", "--set /simulation/dt", 64});
  EXPECT_EQ(r.path, "/simulation/dt");
  EXPECT_EQ(r.message, "number out of range of a double: 1e999 (in --set /simulation/dt)");
}

TEST(JsonParse, DuplicateKeysAreRefusedAtTheKey) {
  Refusal r = refusal(R"({"simulation": {"dt": 0.001, "duration": 2, "dt": 0.002}})");
  EXPECT_EQ(r.problem, JsonTextProblem::duplicate_key);
  EXPECT_EQ(r.path, "/simulation/dt");
  EXPECT_EQ(r.message, "duplicate key \"dt\"");
  r = refusal(R"({"faults": [{"joint": 1}, {"joint": 2, "start": 1, "joint": 3}]})");
  EXPECT_EQ(r.path, "/faults/1/joint");
  r = refusal(R"({"a": 1, "a": 1})");
  EXPECT_EQ(r.path, "/a");
  // The pointer is escaped (RFC 6901), the key in the message is JSON.
  r = refusal(R"({"x": {"a/b~c\"": 1, "a/b~c\"": 2}})");
  EXPECT_EQ(r.path, "/x/a~1b~0c\"");
  EXPECT_EQ(r.message, R"(duplicate key "a/b~c\"")");
  // The same key in sibling objects is no duplicate.
  EXPECT_NO_THROW(parse_json_text(R"([{"a": 1}, {"a": 2}, {"b": {"a": 3}, "a": 4}])"));
  r = refusal(R"({"a": 1, "a": 2})", {"/campaign/scenario", "'s.json'", 64});
  EXPECT_EQ(r.path, "/campaign/scenario/a");
  EXPECT_EQ(r.message, "duplicate key \"a\" (in 's.json')");
}

TEST(JsonParse, SyntaxErrorsAndInvalidUtf8AreAtTheInnermostContainer) {
  Refusal r = refusal("{\"name\": \"a\xff\"}");
  EXPECT_EQ(r.problem, JsonTextProblem::syntax);
  EXPECT_EQ(r.path, "");
  EXPECT_TRUE(r.names_field);
  EXPECT_TRUE(is_valid_utf8(r.message)) << r.message;
  EXPECT_NE(r.message.find("ill-formed UTF-8"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.rfind("invalid JSON at byte 12 (line 1, column 12): ", 0), 0u) << r.message;
  EXPECT_EQ(r.message.find("json.exception"), std::string::npos) << r.message;
  r = refusal("{\"a\": {\"b\": [1, \"\xc0\xae\"]}}");
  EXPECT_EQ(r.path, "/a/b");
  EXPECT_TRUE(is_valid_utf8(r.message)) << r.message;
  r = refusal("{\"a\": {\"\xed\xa0\x80\": 1}}");  // a surrogate in a key
  EXPECT_EQ(r.path, "/a");
  r = refusal(R"({"a": {"b": tru}})");
  EXPECT_EQ(r.path, "/a");
  EXPECT_NE(r.message.find("invalid literal"), std::string::npos) << r.message;
  r = refusal(R"({"a": [1, 2,]})");
  EXPECT_EQ(r.path, "/a");
  r = refusal(R"({"a": 1} x)");  // after the document
  EXPECT_EQ(r.path, "");
  r = refusal("");
  EXPECT_EQ(r.path, "");
  r = refusal("{\"a\": 1", {"", "'c.json'", 64});
  EXPECT_EQ(r.path, "");
  EXPECT_EQ(r.message.rfind("invalid JSON in 'c.json' at byte 8 (line 1, column 8): syntax error while parsing object - unexpected end of input", 0), 0u) << r.message;
}

TEST(JsonParse, NestingIsBounded) {
  const auto nested = [](int levels) { return std::string(levels, '[') + std::string(levels, ']'); };
  EXPECT_NO_THROW(parse_json_text(nested(64)));
  Refusal r = refusal(nested(65));
  EXPECT_EQ(r.problem, JsonTextProblem::too_deep);
  std::string at_65th;  // the array that opens the 65th level: element 0 of 64 arrays
  for (int i = 0; i < 64; ++i) at_65th += "/0";
  EXPECT_EQ(r.path, at_65th);
  EXPECT_EQ(r.message, "nests deeper than 64 levels");
  r = refusal(R"({"a": {"b": {"c": 1}}})", {"", "", 2});
  EXPECT_EQ(r.path, "/a/b");
  // Far too deep is refused as fast, without a deep value ever built.
  EXPECT_EQ(refusal(nested(1'000'000)).problem, JsonTextProblem::too_deep);
}

TEST(JsonParse, Utf8Helpers) {
  EXPECT_TRUE(is_valid_utf8("abc \xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"));
  for (const char* bad : {"\xff", "\xc0\xae", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xc3", "\xe2\x82"})
    EXPECT_FALSE(is_valid_utf8(bad)) << escape_invalid_utf8(bad);
  EXPECT_EQ(escape_invalid_utf8("a\xff\xc3\xa9\xc0"), "a\\xFF\xc3\xa9\\xC0");
}

}  // namespace
}  // namespace ftclab
