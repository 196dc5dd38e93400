// Bounded uncertain term on the joint equations: d_i(t) = A_i sin(w_i t + p_i),
// plus (in the simulator) Gaussian noise held over each step.
#pragma once

#include <cmath>

#include "core/scenario/scenario.hpp"

namespace ftclab {

template <class Vec>
inline void disturbance_at(const DisturbanceParams& d, double t, Vec& out) {
  const int n = static_cast<int>(d.amplitude.size());
  out.resize(n);
  for (int i = 0; i < n; ++i) out[i] = d.amplitude[i] * std::sin(d.frequency[i] * t + d.phase[i]);
}

}  // namespace ftclab
