#include "core/montecarlo/dispersion.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <boost/math/special_functions/erf.hpp>

#include "core/util/number_text.hpp"

namespace ftclab {
namespace {

// Truncated standard normal on [a, b] at probability u. The upper tail is
// mirrored to the lower one, where the CDF keeps full relative precision.
double truncated_standard_normal(double a, double b, double u) {
  if (a > 0) return -truncated_standard_normal(-b, -a, 1.0 - u);
  const double pa = normal_cdf(a), pb = normal_cdf(b);
  double p = pa + u * (pb - pa);
  p = std::clamp(p, 0x1p-1074, std::nextafter(1.0, 0.0));
  return std::clamp(normal_quantile(p), a, b);
}

}  // namespace

double normal_quantile(double p) { return -M_SQRT2 * boost::math::erfc_inv(2.0 * p); }
double normal_cdf(double x) { return 0.5 * std::erfc(-x / M_SQRT2); }
double normal_ccdf(double x) { return 0.5 * std::erfc(x / M_SQRT2); }

bool is_random(const Dispersion& d) { return d.distribution != Distribution::constant; }

bool is_continuous(const Dispersion& d) {
  return d.distribution == Distribution::uniform || d.distribution == Distribution::normal ||
         d.distribution == Distribution::loguniform;
}

double draw_code(const Dispersion& d, double u) {
  switch (d.distribution) {
    case Distribution::uniform: return std::clamp(d.low + u * (d.high - d.low), d.low, d.high);
    case Distribution::loguniform: {
      const double l = std::log(d.low), h = std::log(d.high);
      return std::clamp(std::exp(l + u * (h - l)), d.low, d.high);
    }
    case Distribution::normal: {
      const double a = (d.low - d.mean) / d.std, b = (d.high - d.mean) / d.std;
      return std::clamp(d.mean + d.std * truncated_standard_normal(a, b, u), d.low, d.high);
    }
    case Distribution::choice: {
      const double m = static_cast<double>(d.values.size());
      return std::min(m - 1, std::floor(u * m));
    }
    case Distribution::constant: return 0.0;
  }
  return 0.0;
}

nlohmann::json draw_json(const Dispersion& d, double code) {
  if (is_continuous(d)) return code;
  return d.values.at(static_cast<std::size_t>(code));
}

double draw_number(const Dispersion& d, double code) {
  if (is_continuous(d)) return code;
  const nlohmann::json& v = d.values.at(static_cast<std::size_t>(code));
  if (v.is_number()) return v.get<double>();
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  return code;
}

std::string draw_text(const Dispersion& d, double code) {
  if (is_continuous(d)) return number_text(code);
  const nlohmann::json& v = d.values.at(static_cast<std::size_t>(code));
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return number_text(v.get<double>());
  return v.dump();  // integers, booleans, null
}

std::vector<SupportPoint> support_points(const Dispersion& d) {
  // The interior point sits a golden-ratio fraction into the support, not at
  // its middle: a midpoint is often a round number (15 s between 10 and 20)
  // that passes a rule most draws break (a duration a multiple of dt).
  constexpr double kInside = 0.6180339887498949;
  std::vector<SupportPoint> points;
  switch (d.distribution) {
    case Distribution::uniform:
      points = {{d.low, "low"}, {d.high, "high"}, {d.low + kInside * (d.high - d.low), ""}};
      break;
    case Distribution::loguniform:
      points = {{d.low, "low"}, {d.high, "high"}, {d.low * std::pow(d.high / d.low, kInside), ""}};
      break;
    case Distribution::normal: {
      const bool lo_open = std::isinf(d.low), hi_open = std::isinf(d.high);
      points.push_back({lo_open ? -DBL_MAX : d.low, "low", lo_open});
      points.push_back({hi_open ? DBL_MAX : d.high, "high", hi_open});
      const double interior =
          !lo_open && !hi_open ? d.low + kInside * (d.high - d.low) : std::clamp(d.mean + kInside * d.std, d.low, d.high);
      points.push_back({interior, ""});
      break;
    }
    case Distribution::choice:
      for (std::size_t j = 0; j < d.values.size(); ++j) points.push_back({d.values[j], "values/" + std::to_string(j)});
      break;
    case Distribution::constant: points.push_back({d.values.at(0), "value"}); break;
  }
  return points;
}

}  // namespace ftclab
