// Bounded uncertain term on the joint equations: d_i(t) = A_i sin(w_i t + p_i),
// evaluated on lanes (core/loop/lane_signals.hpp), plus (in the driver) Gaussian noise
// held over each step.
#pragma once

#include "core/scenario/scenario.hpp"
#include "core/signals/sinusoids.hpp"

namespace ftclab {

class Disturbance {
 public:
  explicit Disturbance(const DisturbanceParams& d) : wave_(d.amplitude, d.frequency, d.phase) {}

  const SinusoidBank& wave() const { return wave_; }

 private:
  SinusoidBank wave_;
};

}  // namespace ftclab
