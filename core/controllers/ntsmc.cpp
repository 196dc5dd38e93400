// The NTSMC controller's description; its law is ntsmc_law.hpp.
#include <cmath>

#include "core/controllers/ntsmc_law.hpp"
#include "core/controllers/law_controller.hpp"

namespace ftclab {
namespace {

template <int N>
using Ntsmc = LawController<N, NtsmcLaw>;

}  // namespace

ControllerDescription ntsmc_controller() {
  const GainRange positive{0.0, INFINITY, true, false};
  ControllerDescription d;
  d.name = "ntsmc";
  d.description = "nonsingular fast terminal sliding mode control on the nominal model";
  d.gains = {
      {"alpha", "weight 1/alpha of sig(e)^a in s", GainKind::scalar, 1.8, positive, true},
      {"phi", "weight 1/phi of sig(edot)^b in s", GainKind::scalar, 3.0, positive, true},
      {"sigma1", "reaching gain on sig(s)^c1", GainKind::scalar, 2.0, positive, true},
      {"sigma2", "reaching gain on sig(s)^c2", GainKind::scalar, 3.0, positive, true},
      {"a", "exponent of e in s", GainKind::scalar, 2.0, {1.0, INFINITY, true, false}, false, ""},
      {"b", "exponent of edot in s", GainKind::scalar, 5.0 / 3.0, {1.0, 2.0, true, true}, false, ""},
      {"c1", "fast reaching exponent", GainKind::scalar, 1.1, positive, false, ""},
      {"c2", "slow reaching exponent", GainKind::scalar, 0.1, positive, false, ""},
  };
  d.law = law_factories<Ntsmc>();
  return d;
}

}  // namespace ftclab
