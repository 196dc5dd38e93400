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

// CSV text: header line, then one line per row, 17 significant digits.
std::string trace_to_csv(const Trace& trace);
// Columnar JSON: {"columns": [...], "data": {"t": [...], ...}}; NaN becomes null.
nlohmann::json trace_to_json(const Trace& trace);

}  // namespace ftclab
