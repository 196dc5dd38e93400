// Time series of one run: named columns, rows stored contiguously.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ftclab {

struct Trace {
  std::vector<std::string> columns;
  std::vector<double> values;  // row-major, columns.size() per row

  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  double at(std::size_t row, std::size_t col) const { return values[row * columns.size() + col]; }
  // Index of a column by name; throws std::out_of_range when absent.
  std::size_t column(const std::string& name) const;
};

// Receives a run's trace row by row as the run makes it (SimOptions::
// trace_sink), so that a trace can go to a file while memory stays
// independent of its length.
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void begin(const std::vector<std::string>& columns) = 0;
  virtual void row(const double* values, std::size_t count) = 0;
};

// The columns of a run's trace: t, base_angle, the pose columns, q1..qn,
// dq1..dqn, q1_ref..qn_ref, e1..en, tau1..taun, rho1..rhon, the controller states.
std::vector<std::string> trace_columns(int n, const std::vector<std::string>& pose_columns,
                                       const std::vector<std::string>& state_names);
// One row of those columns; e = q - q_ref. No allocation once `v` has capacity.
struct TraceRow {
  double t = 0.0, base_angle = 0.0;
  const double* pose = nullptr;
  int pose_count = 0;
  const double *q = nullptr, *dq = nullptr, *q_ref = nullptr, *tau = nullptr, *rho = nullptr;
  int n = 0;
  const double* x = nullptr;
  int states = 0;
};
void append_trace_row(std::vector<double>& v, const TraceRow& row);

// CSV text: header line, then one line per row, each number the shortest
// text that reads back as the same double.
std::string trace_to_csv(const Trace& trace);
// The same text piece by piece (appended to `out`), for a streamed trace.
void append_csv_header(std::string& out, const std::vector<std::string>& columns);
void append_csv_row(std::string& out, const double* values, std::size_t count);
// Columnar JSON: {"columns": [...], "data": {"t": [...], ...}}; NaN becomes null.
nlohmann::json trace_to_json(const Trace& trace);

}  // namespace ftclab
