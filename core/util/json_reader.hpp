// The one reader of JSON documents and request bodies (scenario, campaign,
// tune, falsify, the server's requests): typed reads that throw SpecError
// at the RFC 6901 JSON Pointer of the field, in the words every parser uses
// ("expected a number, got string", "unknown key", "must be one of ...").
//
// JSON null is a value of its own type: a typed read of null is a type error
// ("expected a number, got null"). Only the fields whose documentation gives
// null a meaning read it, with Object::find_nullable (docs/scenario.md, "Errors").
#pragma once

#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace ftclab::spec {

// RFC 6901 pointer token: "/" + key with '~' as "~0" and '/' as "~1".
std::string join(const std::string& path, std::string_view key);
std::string join(const std::string& path, std::size_t index);

// SpecError at `path`: "expected <what>, got <v's type>".
[[noreturn]] void wrong_type(const std::string& path, const char* what, const nlohmann::json& v);

double number(const nlohmann::json& v, const std::string& path);  // finite
// Integral floats (3.0) count: JSON does not tell them from 3, and JavaScript
// and Python floats write them.
long long integer(const nlohmann::json& v, const std::string& path, long long lo, long long hi);
std::uint64_t seed(const nlohmann::json& v, const std::string& path);  // the full unsigned 64-bit range
const std::string& string(const nlohmann::json& v, const std::string& path);
bool boolean(const nlohmann::json& v, const std::string& path);
const nlohmann::json& array(const nlohmann::json& v, const std::string& path);
// An array of exactly n numbers, one per joint (link).
std::vector<double> per_joint(const nlohmann::json& v, const std::string& path, int n);
std::string per_joint_count_message(int n, std::size_t got);  // "expected 2 entries (one per link), got 3"

// "\"a\", \"b\", \"c\"": the allowed names of a "must be one of" message.
std::string quoted_list(const std::vector<std::string>& names);
// The string v must be one of `names`; returns its index.
std::size_t one_of(const nlohmann::json& v, const std::string& path, const std::vector<std::string>& names);

// An enum read by its to_string() name.
template <class Enum, class Values>
Enum enum_value(const nlohmann::json& v, const std::string& path, const Values& values) {
  std::vector<std::string> names;
  for (Enum e : values) names.emplace_back(to_string(e));
  return *(std::begin(values) + one_of(v, path, names));
}

// An object whose keys were checked against `keys` (unknown key: SpecError at it).
class Object {
 public:
  Object(const nlohmann::json& j, std::string path, std::initializer_list<const char*> keys);
  Object(const nlohmann::json& j, std::string path, const std::vector<std::string>& keys);

  const nlohmann::json* find(const char* key) const;           // nullptr when absent
  const nlohmann::json* find_nullable(const char* key) const;  // nullptr when absent or null
  const nlohmann::json& required(const char* key) const;       // SpecError "required" when absent
  // A sub-object; an absent one reads as {} so that its fields take defaults.
  const nlohmann::json& object_or_empty(const char* key) const;
  // A number field that leaves `out` (the default) alone when absent.
  void read(const char* key, double& out) const;

  std::string path(const char* key) const { return join(path_, key); }
  // A document's "$schema" (for editors; otherwise ignored) must be a string.
  void check_schema_key() const;
  const std::string& path() const { return path_; }

 private:
  template <class Keys>
  void check_keys(const Keys& keys) const;

  const nlohmann::json& j_;
  std::string path_;
};

}  // namespace ftclab::spec
