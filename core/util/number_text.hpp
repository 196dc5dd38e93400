// The one way ftclab writes a double as text (error messages, CSV cells,
// dispersion codes): the shortest text that reads back as the same double,
// "1.3" rather than "1.3000000000000000444".
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace ftclab {

inline void append_number_text(std::string& out, double v) {
  char buf[32];  // the longest shortest form, "-2.2250738585072014e-308", is 24
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

inline std::string number_text(double v) {
  std::string out;
  append_number_text(out, v);
  return out;
}

// A CSV cell: the number, or empty when it is NaN or infinite (no value).
inline std::string csv_cell(double v) { return std::isfinite(v) ? number_text(v) : std::string(); }

}  // namespace ftclab
