// The AFTC controller's description; its law is aftc_law.hpp.
#include <cmath>

#include "core/controllers/aftc_law.hpp"
#include "core/controllers/law_controller.hpp"

namespace ftclab {
namespace {

constexpr int kBHat = AftcLaw<double, 1>::kBHat;
constexpr int kKHat = AftcLaw<double, 1>::kKHat;

template <int N>
using Aftc = LawController<N, AftcLaw>;

}  // namespace

ControllerDescription aftc_controller() {
  const GainRange positive{0.0, INFINITY, true, false};
  ControllerDescription d;
  d.name = "aftc";
  d.description = "adaptive fault-tolerant control: adaptive actuator-effectiveness and uncertainty-bound estimates";
  d.gains = {
      {"k1", "sign gain of the integral sliding variable chi", GainKind::scalar, 0.15, positive, true, "rad/s²"},
      {"k2", "linear gain of chi", GainKind::scalar, 0.2, positive, true, "1/s"},
      {"mu", "damping on J", GainKind::scalar, 0.5, positive, true, "N m s/rad"},
      {"beta", "boundary layer of sat_beta [rad/s]", GainKind::scalar, 0.001, positive, true, "rad/s"},
      {"epsilon", "adaptation rate of b_hat and K_hat", GainKind::scalar, 1.0, {0.0, INFINITY, false, false}, false},
      {"lambda", "sliding-surface slope [1/s]", GainKind::scalar, 3.0, positive, false, "1/s"},
      {"chi0", "initial chi, per joint", GainKind::per_joint, 0.1, {}, false, "rad/s"},
      {"b_max", "upper bound of b_hat's projection", GainKind::scalar, 0.95, {0.0, 1.0, true, true}, false, ""},
  };
  d.states = {{"b_hat", GainKind::scalar}, {"k_hat", GainKind::scalar}, {"chi", GainKind::per_joint}};
  d.estimates = {
      {"b_hat_final", "", "b_hat at the end of the run", [](const double* x) { return x[kBHat]; }},
      {"k_hat_final", "N m", "K_hat at the end of the run", [](const double* x) { return x[kKHat]; }},
      {"effectiveness_estimate_final", "", "1 - b_hat: the estimated lowest actuator effectiveness",
       [](const double* x) { return 1.0 - x[kBHat]; }},
  };
  d.law = law_factories<Aftc>();
  return d;
}

}  // namespace ftclab
