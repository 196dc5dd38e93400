#include "server/limits_check.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include "core/montecarlo/dispersion.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"

namespace ftclab::server {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The extreme numeric support point of a dispersion (largest or smallest),
// with its key; nullopt when no point is a number.
struct Extreme {
  double value;
  std::string where;
};
std::optional<Extreme> extreme(const Dispersion& d, bool largest) {
  std::optional<Extreme> e;
  for (const SupportPoint& p : support_points(d)) {
    if (!p.value.is_number()) continue;
    double v = p.value.get<double>();
    if (p.unbounded) v = largest ? INFINITY : -INFINITY;
    if (!e || (largest ? v > e->value : v < e->value)) e = Extreme{v, p.where};
  }
  return e;
}

}  // namespace

// The service's limits on one scenario; paths under `prefix`.
void check_scenario_limits(const Scenario& s, const std::string& prefix, const Limits& limits) {
  if (s.n() > limits.max_links)
    throw SpecError(prefix + "/robot/links", "this service takes at most " + std::to_string(limits.max_links) +
                                                 " links, got " + std::to_string(s.n()));
  if (s.simulation.dt < limits.min_dt)
    throw SpecError(prefix + "/simulation/dt",
                    "this service takes dt >= " + fmt(limits.min_dt) + " s, got " + fmt(s.simulation.dt));
  if (s.steps() > limits.max_steps)
    throw SpecError(prefix + "/simulation/duration",
                    "duration / dt = " + std::to_string(s.steps()) + " steps, this service takes at most " +
                        std::to_string(limits.max_steps) + " per simulation");
}

// Dispersions of duration and dt can raise the steps of a sample above the
// limit or dt below it: checked at the ends of their supports.
void check_campaign_limits(const CampaignSpec& spec, const Limits& limits, const std::string& prefix) {
  if (spec.samples > limits.max_samples)
    throw SpecError(prefix + "/samples", "this service takes at most " + std::to_string(limits.max_samples) +
                                    " samples, got " + std::to_string(spec.samples));
  const Scenario nominal = scenario_from_json(spec.scenario);
  check_scenario_limits(nominal, prefix + "/scenario", limits);
  double duration = nominal.simulation.duration, dt = nominal.simulation.dt;
  std::string duration_at = prefix + "/scenario/simulation/duration", dt_at = prefix + "/scenario/simulation/dt";
  const auto key = [&prefix](std::size_t i, const std::string& where) {
    return prefix + "/dispersions/" + std::to_string(i) + (where.empty() ? "" : "/" + where);
  };
  for (std::size_t i = 0; i < spec.dispersions.size(); ++i) {
    const Dispersion& d = spec.dispersions[i];
    if (d.path == "/simulation/duration") {
      if (auto e = extreme(d, true)) {
        duration = e->value;
        duration_at = key(i, e->where);
      }
    } else if (d.path == "/simulation/dt") {
      if (auto e = extreme(d, false)) {
        dt = e->value;
        dt_at = key(i, e->where);
        if (dt < limits.min_dt)
          throw SpecError(dt_at, "the support reaches dt = " + fmt(dt) + " s, this service takes dt >= " +
                                     fmt(limits.min_dt));
      }
    }
  }
  const double steps = duration / dt;
  if (!(steps <= static_cast<double>(limits.max_steps)))
    throw SpecError(duration_at == prefix + "/scenario/simulation/duration" ? dt_at : duration_at,
                    "a sample can reach duration / dt = " + fmt(steps) + " steps, this service takes at most " +
                        std::to_string(limits.max_steps) + " per simulation");
}

}  // namespace ftclab::server
