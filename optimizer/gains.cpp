#include "optimizer/gains.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ftclab {
namespace {

// One table per type: name -> member pointer (chi0 is special-cased).
template <class Gains>
struct Entry {
  const char* name;
  double Gains::*member;
};

const std::vector<Entry<AftcGains>>& aftc_entries() {
  static const std::vector<Entry<AftcGains>> e = {
      {"k1", &AftcGains::k1},         {"k2", &AftcGains::k2}, {"mu", &AftcGains::mu},
      {"beta", &AftcGains::beta},     {"epsilon", &AftcGains::epsilon}, {"lambda", &AftcGains::lambda},
      {"chi0", nullptr},              {"b_max", &AftcGains::b_max},
  };
  return e;
}

const std::vector<Entry<NtsmcGains>>& ntsmc_entries() {
  static const std::vector<Entry<NtsmcGains>> e = {
      {"alpha", &NtsmcGains::alpha}, {"phi", &NtsmcGains::phi}, {"sigma1", &NtsmcGains::sigma1},
      {"sigma2", &NtsmcGains::sigma2}, {"a", &NtsmcGains::a},   {"b", &NtsmcGains::b},
      {"c1", &NtsmcGains::c1},       {"c2", &NtsmcGains::c2},
  };
  return e;
}

const std::vector<Entry<CtcGains>>& ctc_entries() {
  static const std::vector<Entry<CtcGains>> e = {{"kv", &CtcGains::kv}, {"kp", &CtcGains::kp}};
  return e;
}

template <class Gains>
std::vector<std::string> names_of(const std::vector<Entry<Gains>>& entries) {
  std::vector<std::string> out;
  for (const auto& e : entries) out.emplace_back(e.name);
  return out;
}

template <class Gains>
double Gains::*member_of(const std::vector<Entry<Gains>>& entries, const std::string& name) {
  for (const auto& e : entries)
    if (name == e.name) return e.member;
  throw std::invalid_argument("unknown gain '" + name + "'");
}

}  // namespace

const std::vector<std::string>& gain_names(ControllerType type) {
  static const std::vector<std::string> aftc = names_of(aftc_entries());
  static const std::vector<std::string> ntsmc = names_of(ntsmc_entries());
  static const std::vector<std::string> ctc = names_of(ctc_entries());
  switch (type) {
    case ControllerType::aftc: return aftc;
    case ControllerType::ntsmc: return ntsmc;
    case ControllerType::ctc: return ctc;
  }
  return aftc;
}

bool is_gain(ControllerType type, const std::string& name) {
  const auto& names = gain_names(type);
  return std::find(names.begin(), names.end(), name) != names.end();
}

double gain_value(const ControllerParams& c, ControllerType type, const std::string& name) {
  switch (type) {
    case ControllerType::aftc: {
      if (name == "chi0") {
        if (c.aftc.chi0.empty()) return std::numeric_limits<double>::quiet_NaN();
        const double first = c.aftc.chi0.front();
        const bool common = std::all_of(c.aftc.chi0.begin(), c.aftc.chi0.end(), [&](double x) { return x == first; });
        return common ? first : std::numeric_limits<double>::quiet_NaN();
      }
      return c.aftc.*member_of(aftc_entries(), name);
    }
    case ControllerType::ntsmc: return c.ntsmc.*member_of(ntsmc_entries(), name);
    case ControllerType::ctc: return c.ctc.*member_of(ctc_entries(), name);
  }
  throw std::invalid_argument("unknown controller type");
}

void set_gain(ControllerParams& c, ControllerType type, const std::string& name, double value) {
  switch (type) {
    case ControllerType::aftc:
      if (name == "chi0") {
        std::fill(c.aftc.chi0.begin(), c.aftc.chi0.end(), value);
        return;
      }
      c.aftc.*member_of(aftc_entries(), name) = value;
      return;
    case ControllerType::ntsmc: c.ntsmc.*member_of(ntsmc_entries(), name) = value; return;
    case ControllerType::ctc: c.ctc.*member_of(ctc_entries(), name) = value; return;
  }
  throw std::invalid_argument("unknown controller type");
}

}  // namespace ftclab
