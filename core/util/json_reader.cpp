#include "core/util/json_reader.hpp"

#include <algorithm>
#include <cmath>

#include "core/util/error.hpp"
#include "core/util/number_text.hpp"

namespace ftclab::spec {

using nlohmann::json;

std::string join(const std::string& path, std::string_view key) {
  std::string out = path + "/";
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string join(const std::string& path, std::size_t index) { return path + "/" + std::to_string(index); }

void wrong_type(const std::string& path, const char* what, const json& v) {
  // The top of a document is "" and is still a field (the CLI prints "/").
  throw SpecError(path, std::string("expected ") + what + ", got " + v.type_name(), path.empty());
}

double number(const json& v, const std::string& path) {
  if (!v.is_number()) wrong_type(path, "a number", v);
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw SpecError::out_of_range(path, "must be finite", number_text(d));
  return d;
}

long long integer(const json& v, const std::string& path, long long lo, long long hi) {
  if (!v.is_number()) wrong_type(path, "an integer", v);
  const std::string range = "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (d != std::floor(d)) throw SpecError(path, "expected an integer, got " + number_text(d));
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi)) throw SpecError::out_of_range(path, range, number_text(d));
    return static_cast<long long>(d);
  }
  const bool too_big = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi);
  if (too_big || v.get<long long>() < lo || v.get<long long>() > hi) throw SpecError::out_of_range(path, range, v.dump());
  return v.get<long long>();
}

std::uint64_t seed(const json& v, const std::string& path) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (!v.is_number()) wrong_type(path, "an integer", v);
  const double d = v.get<double>();
  if (v.is_number_float() && d != std::floor(d)) throw SpecError(path, "expected an integer, got " + number_text(d));
  if (d < 0 || d >= 0x1p64) throw SpecError::out_of_range(path, "must be a non-negative integer", v.dump());
  return static_cast<std::uint64_t>(d);
}

const std::string& string(const json& v, const std::string& path) {
  if (!v.is_string()) wrong_type(path, "a string", v);
  return v.get_ref<const std::string&>();
}

bool boolean(const json& v, const std::string& path) {
  if (!v.is_boolean()) wrong_type(path, "a boolean", v);
  return v.get<bool>();
}

const json& array(const json& v, const std::string& path) {
  if (!v.is_array()) wrong_type(path, "an array", v);
  return v;
}

std::string per_joint_count_message(int n, std::size_t got) {
  return "expected " + std::to_string(n) + (n == 1 ? " entry" : " entries") + " (one per link), got " +
         std::to_string(got);
}

std::vector<double> per_joint(const json& v, const std::string& path, int n) {
  if (array(v, path).size() != static_cast<std::size_t>(n)) throw SpecError(path, per_joint_count_message(n, v.size()));
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) out[i] = number(v[i], join(path, i));
  return out;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "\"" : ", \"") + name + "\"";
  return out;
}

std::size_t one_of(const json& v, const std::string& path, const std::vector<std::string>& names) {
  const auto it = std::find(names.begin(), names.end(), string(v, path));
  if (it == names.end()) throw SpecError::out_of_range(path, "must be one of " + quoted_list(names), v.dump());
  return static_cast<std::size_t>(it - names.begin());
}

template <class Keys>
void Object::check_keys(const Keys& keys) const {
  if (!j_.is_object()) wrong_type(path_, "an object", j_);
  for (const auto& item : j_.items()) {
    const auto known = [&](const auto& k) { return item.key() == k; };
    if (std::none_of(keys.begin(), keys.end(), known)) throw SpecError(join(path_, item.key()), "unknown key");
  }
}

Object::Object(const json& j, std::string path, std::initializer_list<const char*> keys) : j_(j), path_(std::move(path)) {
  check_keys(keys);
}

Object::Object(const json& j, std::string path, const std::vector<std::string>& keys) : j_(j), path_(std::move(path)) {
  check_keys(keys);
}

const json* Object::find(const char* key) const {
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

const json* Object::find_nullable(const char* key) const {
  const json* v = find(key);
  return v && v->is_null() ? nullptr : v;
}

const json& Object::required(const char* key) const {
  const json* v = find(key);
  if (!v) throw SpecError(path(key), "required");
  return *v;
}

const json& Object::object_or_empty(const char* key) const {
  static const json empty = json::object();
  const json* v = find(key);
  return v ? *v : empty;
}

void Object::read(const char* key, double& out) const {
  if (const json* v = find(key)) out = number(*v, path(key));
}

void Object::check_schema_key() const {
  if (const nlohmann::json* v = find("$schema")) string(*v, this->path("$schema"));
}

}  // namespace ftclab::spec
