// The CTC controller's description; its law is ctc_law.hpp.
#include <cmath>

#include "core/controllers/ctc_law.hpp"
#include "core/controllers/law_controller.hpp"

namespace ftclab {
namespace {

template <int N>
using Ctc = LawController<N, CtcLaw>;

}  // namespace

ControllerDescription ctc_controller() {
  const GainRange non_negative{0.0, INFINITY, false, false};
  ControllerDescription d;
  d.name = "ctc";
  d.description = "computed torque control on the nominal model";
  d.gains = {
      {"kv", "rate gain [1/s]", GainKind::scalar, 0.28, non_negative, true, "1/s"},
      {"kp", "angle gain [1/s^2]", GainKind::scalar, 0.4, non_negative, true, "1/s²"},
  };
  d.law = law_factories<Ctc>();
  return d;
}

}  // namespace ftclab
