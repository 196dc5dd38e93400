// One closed-loop run: plant (full free-floating dynamics, true parameters),
// actuators with faults, disturbance, sensors, and one controller (nominal
// model), integrated with fixed-step RK4.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>

#include "core/scenario/scenario.hpp"
#include "core/sim/metrics.hpp"
#include "core/sim/trace.hpp"
#include "core/util/random.hpp"

namespace ftclab {

struct SimOptions {
  bool record_trace = false;  // fill SimResult::trace (rows at t = 0, every record_every steps, and the end)
  // Rows go to this sink as they are made instead (SimResult::trace stays
  // empty): memory independent of the trace's length.
  TraceSink* trace_sink = nullptr;
  // Checked every kCancelCheckSteps steps: once set, the run ends there with
  // SimResult::interrupted (its metrics cover the steps run so far).
  const std::atomic<bool>* cancel = nullptr;
};

inline constexpr long long kCancelCheckSteps = 1024;

// A run diverges once a joint angle or rate (and a planar base angle or
// rate, a spatial base twist) exceeds this bound [rad, rad/s, m/s], a
// position is not finite, or a controller state is not finite
// (core/loop/lane_simulate.cpp).
inline constexpr double kDivergenceBound = 1e3;
// The noise streams of one run: the draw for joint i at step k is
// random_normal(seed, stream + i, k) (core/util/random.hpp).
enum NoiseStream : std::uint64_t { kDisturbanceNoise = 0, kAngleNoise = 1000, kRateNoise = 2000 };
// Whether a run has any noise: without, its draws are all 0 and are skipped.
inline bool has_noise(const Scenario& s) {
  return s.disturbance.noise_std > 0.0 || s.sensors.angle_noise_std > 0.0 || s.sensors.rate_noise_std > 0.0;
}
// The noise held over step k on joint i (0 where a noise's std is 0).
struct StepNoise {
  double disturbance = 0.0, angle = 0.0, rate = 0.0;
};
inline StepNoise step_noise(const Scenario& s, int i, long long k) {
  const auto seed = s.simulation.seed;
  const auto step = static_cast<std::uint64_t>(k);
  const auto draw = [&](double std_dev, NoiseStream stream) {
    return std_dev > 0.0 ? std_dev * random_normal(seed, stream + static_cast<std::uint64_t>(i), step) : 0.0;
  };
  return {draw(s.disturbance.noise_std, kDisturbanceNoise), draw(s.sensors.angle_noise_std, kAngleNoise),
          draw(s.sensors.rate_noise_std, kRateNoise)};
}
// One interval of step [t, t_next) from a to the next fault event `upcoming`
// or t_next (docs/model.md, "Events"): its end, its length h (exactly dt for
// a whole step, so that a step's bits do not depend on whether others split)
// and its midpoint, where the fault piece in force over it is read.
struct StepInterval {
  double end, h, mid;
};
inline StepInterval step_interval(double a, double t, double t_next, double dt, double upcoming) {
  const double end = upcoming < t_next ? upcoming : t_next;
  const double h = a == t && end == t_next ? dt : end - a;
  return {end, h, a + 0.5 * h};
}

// Steps per control period; 0 for continuous control.
inline int control_period_steps(const Scenario& s) {
  return s.simulation.control_period > 0.0 ? static_cast<int>(std::llround(s.simulation.control_period / s.simulation.dt))
                                           : 0;
}

struct SimResult {
  Metrics metrics;
  Trace trace;  // empty unless SimOptions::record_trace
  bool interrupted = false;  // ended early by SimOptions::cancel: not a finished run
};

// Runs `scenario` to its duration or to divergence. A diverging run is a
// result (metrics.diverged), never an exception; a scenario that does not
// pass validate() (scenario_json.hpp) throws its SpecError, with the JSON
// Pointer of the field, before anything runs.
// Trace columns: t, base_angle, q1..qn, dq1..dqn, q1_ref..qn_ref, e1..en,
// tau1..taun (commanded), rho1..rhon, then the controller states.
SimResult simulate(const Scenario& scenario, const SimOptions& options = {});

// Whether a scenario given to a runner has passed validate() already (a
// campaign's sample: SampleBuilder::build validates it once), so that the
// runner does not check it again.
enum class Validated { no, yes };
// simulate() of a scenario that has passed validate(): the run without the check.
SimResult simulate_validated(const Scenario& scenario, const SimOptions& options = {});

// The number of those columns for `s` (its controller's state size among
// them, a plugin's as its law declares it), known before anything runs.
std::size_t trace_column_count(const Scenario& s);

}  // namespace ftclab
