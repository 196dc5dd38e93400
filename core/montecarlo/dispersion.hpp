// A dispersion's draw: every sampler produces a point u in the open unit
// cube, one coordinate per dispersion, and each coordinate is mapped through
// the distribution's inverse CDF. A draw is stored as one double, its "code":
// the value itself for continuous distributions, the index into `values` for
// choice and 0 for constant.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/montecarlo/campaign_spec.hpp"

namespace ftclab {

// Inverse of the standard normal CDF, p in (0, 1).
double normal_quantile(double p);
// Standard normal CDF and its complement, accurate in both tails.
double normal_cdf(double x);
double normal_ccdf(double x);

// Whether the draw varies (false for constant).
bool is_random(const Dispersion& d);
// Whether the distribution is continuous (uniform, normal, loguniform).
bool is_continuous(const Dispersion& d);

// Maps u in (0, 1) to the draw's code: inverse CDF (normal: truncated to
// [low, high] when given), floor(u m) for a choice of m values, 0 for constant.
double draw_code(const Dispersion& d, double u);

// The JSON value that a draw sets at d.path.
nlohmann::json draw_json(const Dispersion& d, double code);
// The draw as a number for statistics: the value; a choice's numeric or
// boolean value (0/1), or its index when the value is a string.
double draw_number(const Dispersion& d, double code);
// The draw as CSV text: numbers as the shortest text that reads back the same,
// strings as they are (the caller quotes them).
std::string draw_text(const Dispersion& d, double code);

// The points that decide whether the distribution's support stays in the
// field's valid range: for continuous distributions low, high (the largest
// finite magnitude when unbounded) and an interior point; each choice value;
// the constant value. `where` is the key of the dispersion the point comes
// from ("low", "high", "values/2", ""), `unbounded` marks an open end.
struct SupportPoint {
  nlohmann::json value;
  std::string where;
  bool unbounded = false;
};
std::vector<SupportPoint> support_points(const Dispersion& d);

}  // namespace ftclab
