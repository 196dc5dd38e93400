#include "optimizer/gains.hpp"

#include <algorithm>
#include <limits>

#include "core/controllers/registry.hpp"

namespace ftclab {

std::vector<std::string> gain_names(const std::string& type) {
  std::vector<std::string> names;
  for (const GainDescription& g : controller_description(type).gains) names.push_back(g.name);
  return names;
}

bool is_gain(const std::string& type, const std::string& name) {
  return controller_description(type).find_gain(name) != nullptr;
}

double gain_value(const ControllerParams& c, const std::string& name) {
  const std::vector<double>& v = c.gain(name);
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const bool common = std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); });
  return common ? v.front() : std::numeric_limits<double>::quiet_NaN();
}

void set_gain(ControllerParams& c, const std::string& name, double value) { c.set_gain(name, value); }

}  // namespace ftclab
