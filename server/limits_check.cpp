#include "server/limits_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/results.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "server/step_cost.hpp"

namespace ftclab::server {
namespace {

constexpr const char* kDuration = "/simulation/duration";
constexpr const char* kDt = "/simulation/dt";

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A count (of steps or simulations) as an integer while a double holds it exactly.
std::string count_text(double v) {
  if (v >= 0 && v < 0x1p53) return std::to_string(std::llround(v));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A step's cost in reference steps, to 4 digits.
std::string cost_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The dearest step of the nominal robot under any of the job's controllers.
double dearest_step(const Scenario& nominal, const std::vector<std::string>& controllers) {
  double cost = step_cost(nominal);
  Scenario other = nominal;
  for (const std::string& c : controllers) {
    other.controller.type = c;
    cost = std::max(cost, step_cost(other));
  }
  return cost;
}

}  // namespace

// The service's limits on one scenario; paths under `prefix`.
void check_scenario_limits(const Scenario& s, const std::string& prefix, const Limits& limits) {
  if (s.n() > limits.max_links)
    throw SpecError(prefix + (!s.robot.is_spatial()                  ? "/robot/links"
                              : s.robot.urdf_joints.actuated.empty() ? "/robot/urdf"
                                                                     : "/robot/actuated_joints"),
                    "this service takes at most " + std::to_string(limits.max_links) + " links, got " +
                        std::to_string(s.n()));
  if (s.simulation.dt < limits.min_dt)
    throw SpecError(prefix + kDt, "this service takes dt >= " + fmt(limits.min_dt) + " s, got " + fmt(s.simulation.dt));
  if (s.steps() > limits.max_steps)
    throw SpecError(prefix + kDuration, "duration / dt = " + std::to_string(s.steps()) +
                                            " steps, this service takes at most " + std::to_string(limits.max_steps) +
                                            " per simulation");
}

WorstSimulation check_worst_simulation(const Scenario& nominal, const std::string& scenario_at,
                                       const std::vector<ReachableValue>& reachable, const Limits& limits,
                                       const std::vector<std::string>& controllers) {
  check_scenario_limits(nominal, scenario_at, limits);
  double duration = nominal.simulation.duration, dt = nominal.simulation.dt;
  std::string duration_at = scenario_at + kDuration, dt_at = scenario_at + kDt;
  bool duration_reached = false, dt_reached = false;
  for (const ReachableValue& r : reachable) {
    if (r.field == kDuration && (!duration_reached || r.value > duration)) {
      duration = r.value;
      duration_at = r.at;
      duration_reached = true;
    } else if (r.field == kDt && (!dt_reached || r.value < dt)) {
      dt = r.value;
      dt_at = r.at;
      dt_reached = true;
    }
  }
  if (dt_reached && !(dt >= limits.min_dt))
    throw SpecError(dt_at, "reaches dt = " + fmt(dt) + " s, this service takes dt >= " + fmt(limits.min_dt) + " s");
  // Blame the field that lengthens the simulation most from the nominal one.
  const double longer = duration / nominal.simulation.duration, finer = nominal.simulation.dt / dt;
  std::string at = duration_at;
  if (dt_reached && (!duration_reached || finer > longer)) at = dt_at;
  const double steps = std::round(duration / dt);  // as Scenario::steps()
  if (!(steps <= static_cast<double>(limits.max_steps)))
    throw SpecError(at, "a simulation can reach duration / dt = " + fmt(duration) + " / " + fmt(dt) + " = " +
                            count_text(steps) + " steps, this service takes at most " +
                            std::to_string(limits.max_steps) + " per simulation");
  return {steps, at, dearest_step(nominal, controllers)};
}

std::vector<ReachableValue> reachable_values(const CampaignSpec& spec, const std::string& prefix) {
  std::vector<ReachableValue> out;
  for (std::size_t i = 0; i < spec.dispersions.size(); ++i) {
    const Dispersion& d = spec.dispersions[i];
    if (d.path != kDuration && d.path != kDt) continue;
    const std::string at = prefix + "/dispersions/" + std::to_string(i);
    for (const SupportPoint& p : support_points(d))
      if (p.value.is_number()) out.push_back({d.path, p.value.get<double>(), p.where.empty() ? at : at + "/" + p.where});
  }
  return out;
}

namespace {

// A sobol design's bootstrap: each resample re-estimates every index of
// every metric and contender over the N base rows, about 5 ns a row and
// dispersion (sobol_test: 6e7 in 0.32 s). It runs after the simulations, in
// the summary; bounded here so that no job spends more than about 100 s on it.
constexpr double kMaxBootstrapOperations = 2e10;

void check_bootstrap(const CampaignSpec& spec, const std::string& prefix) {
  if (!spec.sensitivity.sobol()) return;
  const auto varying = static_cast<double>(
      std::count_if(spec.dispersions.begin(), spec.dispersions.end(), [](const Dispersion& d) { return is_random(d); }));
  const double operations = static_cast<double>(spec.sensitivity.bootstrap) *
                            static_cast<double>(spec.sensitivity.base_samples) * varying *
                            static_cast<double>(sensitivity_metrics().size()) *
                            static_cast<double>(spec.controllers.size());
  if (operations > kMaxBootstrapOperations)
    throw SpecError(prefix + "/sensitivity/bootstrap",
                    "bootstrap x base_samples x varying dispersions x metrics x contenders = " + count_text(operations) +
                        " operations, this service takes at most " + count_text(kMaxBootstrapOperations) +
                        " (about 100 s of one core); ask for fewer resamples");
}

}  // namespace

WorstSimulation check_campaign_limits(const CampaignSpec& spec, const Limits& limits, const std::string& prefix) {
  check_bootstrap(spec, prefix);
  // A sobol design's samples are base_samples x (varying dispersions + 2), counted whole; a
  // subset or importance estimator's are its worst-case budget per controller (EstimatorSpec::budget).
  if (spec.samples > limits.max_samples)
    throw SpecError(prefix + spec.samples_pointer(),
                    "this service takes at most " + std::to_string(limits.max_samples) + " samples, got " +
                        std::to_string(spec.samples) +
                        (spec.sensitivity.sobol() ? " (the sobol design's base_samples x (varying dispersions + 2))"
                         : spec.estimator.method == EstimatorMethod::subset
                             ? " (the subset estimator's worst case per controller, max_levels x samples_per_level)"
                         : spec.estimator.method == EstimatorMethod::importance
                             ? " (the importance estimator's worst case per controller, max_stages x samples_per_stage + samples)"
                             : ""));
  const Scenario nominal = scenario_from_json(spec.scenario);
  std::vector<std::string> types;  // a step's cost depends on the law, not on its gains
  for (const Contender& c : spec.controllers) types.push_back(c.type);
  return check_worst_simulation(nominal, prefix + "/scenario", reachable_values(spec, prefix), limits, types);
}

void check_total_work(const WorstSimulation& worst, const std::vector<std::vector<WorkFactor>>& terms,
                      const Limits& limits) {
  double simulations = 0, largest = -1;
  std::string count_text_all, blame;
  for (const std::vector<WorkFactor>& term : terms) {
    double product = 1, most = -1;
    std::string text, at;
    for (const WorkFactor& f : term) {
      product *= f.count;
      text += (text.empty() ? "" : " x ") + count_text(f.count) + " " + f.what;
      if (!f.at.empty() && f.count > most) {
        most = f.count;
        at = f.at;
      }
    }
    simulations += product;
    count_text_all += (count_text_all.empty() ? "" : " + ") + text;
    if (product > largest) {
      largest = product;
      blame = at;
    }
  }
  if (blame.empty()) blame = worst.at;  // one simulation: its length is the work
  const double total = simulations * worst.steps * worst.step_cost;
  if (!(total <= static_cast<double>(limits.max_total_steps)))
    throw SpecError(blame, "the job can run " + count_text_all + " = " + count_text(simulations) +
                               " simulations of up to " + count_text(worst.steps) + " steps (at " + worst.at +
                               ") of " + cost_text(worst.step_cost) + " reference steps each = " + count_text(total) +
                               " reference steps, this service takes at most " +
                               std::to_string(limits.max_total_steps) + " per job (docs/server.md, \"Cost of work\")");
}

}  // namespace ftclab::server
