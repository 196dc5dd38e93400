#include "core/util/json_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/util/error.hpp"

namespace ftclab::spec {
namespace {

using nlohmann::json;

std::string got_type(const json& v) { return std::string("got ") + v.type_name(); }

}  // namespace

std::string fmt(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string join(const std::string& path, const std::string& key) {
  std::string out = path + "/";
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string join(const std::string& path, std::size_t index) { return path + "/" + std::to_string(index); }

double finite_number(const json& v, const std::string& path) {
  if (!v.is_number()) throw SpecError(path, "expected a number, " + got_type(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw SpecError(path, "must be finite, got " + fmt(d));
  return d;
}

long long integer(const json& v, const std::string& path, long long lo, long long hi) {
  if (!v.is_number()) throw SpecError(path, "expected an integer, " + got_type(v));
  const double d = v.get<double>();
  if (v.is_number_float() && d != std::floor(d)) throw SpecError(path, "expected an integer, got " + fmt(d));
  const bool too_big = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi);
  if (too_big || d < static_cast<double>(lo) || d > static_cast<double>(hi))
    throw SpecError(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
  return v.is_number_float() ? static_cast<long long>(d) : v.get<long long>();
}

std::uint64_t seed(const json& v, const std::string& path) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (!v.is_number()) throw SpecError(path, "expected an integer, " + got_type(v));
  const double d = v.get<double>();
  if (v.is_number_float() && d != std::floor(d)) throw SpecError(path, "expected an integer, got " + fmt(d));
  if (d < 0 || d >= 0x1p64) throw SpecError(path, "must be a non-negative integer, got " + v.dump());
  return static_cast<std::uint64_t>(d);
}

const std::string& string(const json& v, const std::string& path) {
  if (!v.is_string()) throw SpecError(path, "expected a string, " + got_type(v));
  return v.get_ref<const std::string&>();
}

bool boolean(const json& v, const std::string& path) {
  if (!v.is_boolean()) throw SpecError(path, "expected a boolean, " + got_type(v));
  return v.get<bool>();
}

Object::Object(const json& j, std::string path, std::initializer_list<const char*> keys) : j_(j), path_(std::move(path)) {
  if (!j.is_object()) throw SpecError(path_, "expected an object, " + got_type(j));
  for (const auto& item : j.items()) {
    const auto known = [&](const char* k) { return item.key() == k; };
    if (std::none_of(keys.begin(), keys.end(), known)) throw SpecError(join(path_, item.key()), "unknown key");
  }
}

const json* Object::find(const char* key) const {
  const auto it = j_.find(key);
  return it == j_.end() || it->is_null() ? nullptr : &*it;
}

const json& Object::required(const char* key) const {
  const json* v = find(key);
  if (!v) throw SpecError(path(key), "required");
  return *v;
}

}  // namespace ftclab::spec
