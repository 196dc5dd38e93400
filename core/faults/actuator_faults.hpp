// Actuator health over time: effectiveness rho_i(t) in [0, 1] and additive bias
// b_i(t) [N m] from a list of fault events. The applied torque is
// rho_i sat(tau_i, limit_i) + b_i. A later event on an actuator overrides the
// earlier ones from its start; a ramp starts from the value in force then.
#pragma once

#include <vector>

#include "core/scenario/scenario.hpp"

namespace ftclab {

class FaultSchedule {
 public:
  FaultSchedule(const std::vector<FaultEvent>& events, int n);

  // Effectiveness and bias of actuator i at time t [s].
  void at(int i, double t, double& rho, double& bias) const;

 private:
  struct Event {
    FaultEvent e;
    double from_rho = 1.0;   // value in force when the event starts (ramps start here)
    double from_bias = 0.0;
  };
  static void law(const Event& ev, double t, double& rho, double& bias);
  std::vector<std::vector<Event>> by_actuator_;  // sorted by start, stable
};

}  // namespace ftclab
