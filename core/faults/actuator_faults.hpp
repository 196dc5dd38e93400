// Actuator health over time: effectiveness rho_i(t) in [0, 1] and additive bias
// b_i(t) [N m] from a list of fault events. The applied torque is
// rho_i sat(tau_i, limit_i) + b_i. A later event on an actuator overrides the
// earlier ones from its start; a ramp starts from the value in force then.
//
// rho and b are smooth between events: a step's start, a ramp's start and end,
// an intermittent fault's edges. The simulators integrate up to each event and
// restart after it (docs/model.md, "Events"), evaluating every stage of an
// interval on the piece in force inside it: at the interval's end that is the
// left limit, not the value the event switches to.
#pragma once

#include <vector>

#include "core/scenario/scenario.hpp"

namespace ftclab {

class FaultSchedule {
 public:
  FaultSchedule(const std::vector<FaultEvent>& events, int n);

  // Effectiveness and bias of actuator i at time t [s] (right-continuous: at an
  // event, the value it switches to).
  void at(int i, double t, double& rho, double& bias) const { at(i, t, t, rho, bias); }
  // The same on the smooth piece in force at time `piece`, continued to t: with
  // `piece` inside an interval free of events, exact on its closure.
  void at(int i, double t, double piece, double& rho, double& bias) const;

  // The first event of any actuator strictly after t [s], or +infinity.
  double next_event_after(double t) const;
  // Where the piece in force at `piece` ends when every actuator's
  // effectiveness and bias are constant on it (the next event after `piece`):
  // at() gives the same values for any t and any piece from `piece` up to
  // there. `piece` itself when some ramp is under way there.
  double steady_until(double piece) const;

 private:
  struct Event {
    FaultEvent e;
    double from_rho = 1.0;   // value in force when the event starts (ramps start here)
    double from_bias = 0.0;
  };
  // The last event of actuator i started at or before `piece`, or null.
  const Event* active(int i, double piece) const;
  static void law(const Event& ev, double t, double piece, double& rho, double& bias);
  static double next_edge(const FaultEvent& e, double t);
  std::vector<std::vector<Event>> by_actuator_;  // sorted by start, stable
};

}  // namespace ftclab
