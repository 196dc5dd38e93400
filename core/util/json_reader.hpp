// Typed reads of spec documents (campaign, tune, falsify) that throw
// SpecError with the JSON Pointer of the field, in the words every parser
// uses ("expected a number, got string", "unknown key").
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace ftclab::spec {

// Shortest text that reads back as the same double.
std::string fmt(double v);

// RFC 6901 pointer token: "/" + key with '~' as "~0" and '/' as "~1".
std::string join(const std::string& path, const std::string& key);
std::string join(const std::string& path, std::size_t index);

double finite_number(const nlohmann::json& v, const std::string& path);
long long integer(const nlohmann::json& v, const std::string& path, long long lo, long long hi);
std::uint64_t seed(const nlohmann::json& v, const std::string& path);
const std::string& string(const nlohmann::json& v, const std::string& path);
bool boolean(const nlohmann::json& v, const std::string& path);

// An object whose keys were checked against `keys` (unknown key: SpecError at it).
class Object {
 public:
  Object(const nlohmann::json& j, std::string path, std::initializer_list<const char*> keys);
  const nlohmann::json* find(const char* key) const;  // nullptr when absent or JSON null
  const nlohmann::json& required(const char* key) const;  // SpecError "required" when absent
  std::string path(const char* key) const { return join(path_, key); }
  const std::string& path() const { return path_; }

 private:
  const nlohmann::json& j_;
  std::string path_;
};

}  // namespace ftclab::spec
