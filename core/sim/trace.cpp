#include "core/sim/trace.hpp"

#include <cmath>
#include <stdexcept>

#include "core/util/number_text.hpp"

namespace ftclab {

std::size_t Trace::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return c;
  throw std::out_of_range("trace has no column '" + name + "'");
}

void append_csv_header(std::string& out, const std::vector<std::string>& columns) {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) out += ',';
    out += columns[c];
  }
  out += '\n';
}

void append_csv_row(std::string& out, const double* values, std::size_t count) {
  for (std::size_t c = 0; c < count; ++c) {
    if (c) out += ',';
    append_number_text(out, values[c]);
  }
  out += '\n';
}

std::string trace_to_csv(const Trace& trace) {
  std::string out;
  append_csv_header(out, trace.columns);
  out.reserve(out.size() + trace.values.size() * 24);
  const std::size_t nc = trace.columns.size();
  for (std::size_t r = 0; r < trace.rows(); ++r) append_csv_row(out, trace.values.data() + r * nc, nc);
  return out;
}

nlohmann::json trace_to_json(const Trace& trace) {
  nlohmann::json data = nlohmann::json::object();
  for (std::size_t c = 0; c < trace.columns.size(); ++c) {
    nlohmann::json col = nlohmann::json::array();
    for (std::size_t r = 0; r < trace.rows(); ++r) {
      const double v = trace.at(r, c);
      col.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    }
    data[trace.columns[c]] = std::move(col);
  }
  return {{"columns", trace.columns}, {"data", std::move(data)}};
}

}  // namespace ftclab
