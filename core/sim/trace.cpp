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

std::vector<std::string> trace_columns(int n, const std::vector<std::string>& pose_columns,
                                       const std::vector<std::string>& state_names) {
  // Built with += (GCC 12 warns falsely on "literal" + std::string).
  auto column = [](const char* prefix, int i, const char* suffix) {
    std::string name(prefix);
    name += std::to_string(i);
    name += suffix;
    return name;
  };
  std::vector<std::string> c = {"t", "base_angle"};
  for (const std::string& name : pose_columns) c.push_back(name);
  for (const char* g : {"q", "dq"})
    for (int i = 1; i <= n; ++i) c.push_back(column(g, i, ""));
  for (int i = 1; i <= n; ++i) c.push_back(column("q", i, "_ref"));
  for (const char* g : {"e", "tau", "rho"})
    for (int i = 1; i <= n; ++i) c.push_back(column(g, i, ""));
  for (const std::string& name : state_names) c.push_back(name);
  return c;
}

void append_trace_row(std::vector<double>& v, const TraceRow& r) {
  v.push_back(r.t);
  v.push_back(r.base_angle);
  for (int i = 0; i < r.pose_count; ++i) v.push_back(r.pose[i]);
  for (int i = 0; i < r.n; ++i) v.push_back(r.q[i]);
  for (int i = 0; i < r.n; ++i) v.push_back(r.dq[i]);
  for (int i = 0; i < r.n; ++i) v.push_back(r.q_ref[i]);
  for (int i = 0; i < r.n; ++i) v.push_back(r.q[i] - r.q_ref[i]);
  for (int i = 0; i < r.n; ++i) v.push_back(r.tau[i]);
  for (int i = 0; i < r.n; ++i) v.push_back(r.rho[i]);
  for (int i = 0; i < r.states; ++i) v.push_back(r.x[i]);
}

}  // namespace ftclab
