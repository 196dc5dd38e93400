#include "core/util/document_fields.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/util/error.hpp"
#include "core/util/json_reader.hpp"
#include "core/util/number_text.hpp"

namespace ftclab {
namespace {

std::string parent_of(const std::string& pointer) { return pointer.substr(0, pointer.rfind('/')); }

long long integer_bound(double v, long long infinite) {
  return std::isinf(v) ? infinite : static_cast<long long>(v);
}

}  // namespace

FieldDoc field(std::string pointer, FieldType type, std::string unit, std::string description, ValueRange range,
               std::vector<std::string> values, std::string default_text, int min_items, int max_items) {
  return {std::move(pointer),      type,      std::move(unit), std::move(description), range, std::move(values),
          std::move(default_text), min_items, max_items,       false,                  false, false, nullptr};
}

FieldDoc schema_key_field() {
  return field("/$schema", FieldType::string, "",
               "The JSON Schema this document follows (a path or URL, for editors; ignored by ftclab).");
}

FieldDoc scenario_file_field() {
  FieldDoc f = field("/scenario_file", FieldType::string, "",
                     "CLI only: a scenario file, relative to this file's folder, instead of \"scenario\" (the service "
                     "refuses file names).");
  f.cli_only = true;
  return f;
}

DocumentFields::DocumentFields(std::vector<FieldDoc> fields) : fields_(std::move(fields)) {
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const std::string& p = fields_[i].pointer;
    index_.emplace(p, i);  // the first of a pointer listed twice, as a scan would find
    if (!p.empty() && p.back() != '*') keys_[parent_of(p)].push_back(p.substr(p.rfind('/') + 1));
  }
}

const FieldDoc& DocumentFields::field(std::string_view pattern) const {
  const auto it = index_.find(pattern);
  if (it == index_.end()) throw std::logic_error("DocumentFields: no field " + std::string(pattern));
  return fields_[it->second];
}

const FieldDoc* DocumentFields::find(std::string_view pattern) const {
  const auto it = index_.find(pattern);
  return it == index_.end() ? nullptr : &fields_[it->second];
}

const std::vector<std::string>& DocumentFields::keys(std::string_view pattern) const {
  const auto it = keys_.find(pattern);
  if (it == keys_.end()) throw std::logic_error("DocumentFields: no object " + std::string(pattern));
  return it->second;
}

const FieldDoc& DocumentFields::at(std::string_view path) const { return field(field_pattern(path)); }

double DocumentFields::number(const nlohmann::json& v, const std::string& path) const {
  return read_number(at(path), v, path);
}

long long DocumentFields::integer(const nlohmann::json& v, const std::string& path) const {
  return read_integer(at(path), v, path);
}

double read_number(const FieldDoc& f, const nlohmann::json& v, const std::string& path) {
  const double d = spec::number(v, path);
  if (!f.range.contains(d)) throw SpecError::out_of_range(path, f.range.requirement(), number_text(d));
  return d;
}

long long read_integer(const FieldDoc& f, const nlohmann::json& v, const std::string& path) {
  // Integer fields have closed ranges (value_range.hpp's closed / at_least).
  return spec::integer(v, path, integer_bound(f.range.low, std::numeric_limits<long long>::min()),
                       integer_bound(f.range.high, std::numeric_limits<long long>::max()));
}

std::string field_pattern(std::string_view path) {
  std::string out;
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t next = path.find('/', i + 1);
    const std::string_view token = path.substr(i + 1, (next == std::string_view::npos ? path.size() : next) - i - 1);
    const bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string_view::npos;
    out += '/';
    out += index ? std::string("*") : std::string(token);
    i = next == std::string_view::npos ? path.size() : next;
  }
  return out;
}

std::vector<FieldDoc> prefixed(std::vector<FieldDoc> list, const std::string& prefix) {
  for (FieldDoc& f : list) f.pointer = prefix + f.pointer;
  return list;
}

}  // namespace ftclab
