// Joint reference q_d,i(t) = offset_i + A_i sin(w_i t + p_i) with analytic derivatives.
#pragma once

#include <cmath>

#include "core/scenario/scenario.hpp"

namespace ftclab {

template <class Vec>
inline void reference_at(const ReferenceParams& r, double t, Vec& qd, Vec& dqd, Vec& ddqd) {
  const int n = static_cast<int>(r.amplitude.size());
  qd.resize(n);
  dqd.resize(n);
  ddqd.resize(n);
  for (int i = 0; i < n; ++i) {
    const double w = r.frequency[i];
    const double arg = w * t + r.phase[i];
    const double s = std::sin(arg), c = std::cos(arg);
    qd[i] = r.offset[i] + r.amplitude[i] * s;
    dqd[i] = r.amplitude[i] * w * c;
    ddqd[i] = -r.amplitude[i] * w * w * s;
  }
}

}  // namespace ftclab
