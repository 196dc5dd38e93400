// One closed-loop run: plant (full free-floating dynamics, true parameters),
// actuators with faults, disturbance, sensors, and one controller (nominal
// model), integrated with fixed-step RK4.
#pragma once

#include <atomic>

#include "core/scenario/scenario.hpp"
#include "core/sim/metrics.hpp"
#include "core/sim/trace.hpp"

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

}  // namespace ftclab
