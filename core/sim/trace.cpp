#include "core/sim/trace.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace ftclab {

std::size_t Trace::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return c;
  throw std::out_of_range("trace has no column '" + name + "'");
}

std::string trace_to_csv(const Trace& trace) {
  std::string out;
  const std::size_t nc = trace.columns.size();
  for (std::size_t c = 0; c < nc; ++c) {
    if (c) out += ',';
    out += trace.columns[c];
  }
  out += '\n';
  out.reserve(out.size() + trace.values.size() * 24);
  char buf[32];
  for (std::size_t r = 0; r < trace.rows(); ++r) {
    for (std::size_t c = 0; c < nc; ++c) {
      if (c) out += ',';
      // Shortest text that round-trips to the same double.
      const auto res = std::to_chars(buf, buf + sizeof buf, trace.at(r, c));
      out.append(buf, res.ptr);
    }
    out += '\n';
  }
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
