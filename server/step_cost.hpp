// What one simulation step of a scenario costs the service, in reference
// steps: a step of the paper's 2-link robot in lanes under its dearest law
// is 1 (0.8 µs on the measured CPU). The work limit (--max-total-steps)
// counts these, so a 20-link robot's step counts about 100 times a 2-link
// one's. The model and its measurements: docs/server.md, "Cost of work".
#pragma once

#include "core/scenario/scenario.hpp"

namespace ftclab::server {

// Reference steps per step of `s` (at least 1); an upper bound of the
// measured cost of every built-in law within the model's accuracy. A plugin
// controller's own cost is not known before it runs and is not counted.
double step_cost(const Scenario& s);

}  // namespace ftclab::server
