// The PD controller's description; its law is pd_law.hpp.
#include <cmath>

#include "core/controllers/pd_law.hpp"
#include "core/controllers/law_controller.hpp"

namespace ftclab {
namespace {

template <int N>
using Pd = LawController<N, PdLaw>;

}  // namespace

ControllerDescription pd_controller() {
  const GainRange non_negative{0.0, INFINITY, false, false};
  ControllerDescription d;
  d.name = "pd";
  d.description = "proportional-derivative control per joint, no model (baseline)";
  d.gains = {
      {"kp", "angle gain per joint [N m/rad]", GainKind::per_joint, 1000.0, non_negative, true, "N m/rad"},
      {"kd", "rate gain per joint [N m s/rad]", GainKind::per_joint, 60.0, non_negative, true, "N m s/rad"},
  };
  d.law = law_factories<Pd>();
  return d;
}

}  // namespace ftclab
