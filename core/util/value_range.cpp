#include "core/util/value_range.hpp"

#include "core/util/number_text.hpp"

namespace ftclab {

bool ValueRange::contains(double v) const {
  return std::isfinite(v) && (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
}

std::string ValueRange::text() const {
  const bool has_low = std::isfinite(low), has_high = std::isfinite(high);
  if (has_low && has_high)
    return std::string("in ") + (low_open ? "(" : "[") + number_text(low) + ", " + number_text(high) + (high_open ? ")" : "]");
  if (has_low) return std::string(low_open ? "> " : ">= ") + number_text(low);
  if (has_high) return std::string(high_open ? "< " : "<= ") + number_text(high);
  return "finite";
}

std::string ValueRange::requirement() const {
  const std::string t = text();
  return t == "finite" ? std::string() : "must be " + t;
}

void ValueRange::add_to_schema(nlohmann::json& schema) const {
  if (std::isfinite(low)) schema[low_open ? "exclusiveMinimum" : "minimum"] = low;
  if (std::isfinite(high)) schema[high_open ? "exclusiveMaximum" : "maximum"] = high;
}

}  // namespace ftclab
