#include "core/montecarlo/sample_rows.hpp"

#include <cerrno>
#include <cstdlib>

#include "core/montecarlo/dispersion.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

// The next record of an RFC 4180 text from `at` (moved past it).
std::vector<std::string> next_record(const std::string& text, std::size_t& at) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  while (at < text.size()) {
    const char c = text[at++];
    if (quoted) {
      if (c == '"' && at < text.size() && text[at] == '"') {
        fields.back() += '"';
        ++at;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      return fields;
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

double code_of(const Dispersion& d, const std::string& text, const std::string& where) {
  if (d.distribution == Distribution::constant) return 0.0;
  if (d.distribution == Distribution::choice) {
    for (std::size_t k = 0; k < d.values.size(); ++k)
      if (draw_text(d, static_cast<double>(k)) == text) return static_cast<double>(k);
    throw SpecError("", where + ": \"" + text + "\" is none of " + d.path + "'s values");
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    throw SpecError("", where + ": " + d.path + " = \"" + text + "\" is not a number");
  return v;
}

}  // namespace

SampleRow find_sample_row(const CampaignSpec& spec, const std::string& csv_text, long long index,
                          const std::string& controller) {
  std::size_t at = 0;
  const std::vector<std::string> header = next_record(csv_text, at);
  const auto column = [&](const std::string& name) {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    throw SpecError("", "the samples.csv has no column \"" + name + "\": not the rows of this subset or importance campaign");
  };
  const std::size_t sample_col = column("sample"), controller_col = column("controller"), level_col = column("level");
  std::vector<std::size_t> draw_cols;
  for (const Dispersion& d : spec.dispersions) draw_cols.push_back(column(d.path));
  const std::string key = std::to_string(index);
  while (at < csv_text.size()) {
    const std::vector<std::string> f = next_record(csv_text, at);
    if (f.size() != header.size()) {
      if (f.size() == 1 && f[0].empty()) continue;
      throw SpecError("", "samples.csv: a row has " + std::to_string(f.size()) + " fields, the header " +
                              std::to_string(header.size()));
    }
    if (f[sample_col] != key || f[controller_col] != controller) continue;
    SampleRow row;
    row.index = index;
    row.level = std::atoi(f[level_col].c_str());
    const std::string where = "samples.csv, sample " + key + " of " + controller;
    for (std::size_t d = 0; d < spec.dispersions.size(); ++d)
      row.codes.push_back(code_of(spec.dispersions[d], f[draw_cols[d]], where));
    return row;
  }
  throw SpecError("", "samples.csv has no row of sample " + key + " and controller " + controller);
}

}  // namespace ftclab
