// Bounded uncertain term on the joint equations: d_i(t) = A_i sin(w_i t + p_i),
// plus (in the simulator) Gaussian noise held over each step.
#pragma once

#include "core/scenario/scenario.hpp"
#include "core/signals/sinusoids.hpp"

namespace ftclab {

class Disturbance {
 public:
  explicit Disturbance(const DisturbanceParams& d) : wave_(d.amplitude, d.frequency, d.phase) {}

  template <class Vec>
  void at(double t, Vec& out) const {
    out.resize(wave_.size());
    wave_.at<Vec>(t, &out, nullptr, nullptr);
  }

  // at() from the bank's phases() at t (shared by disturbances with the same waves).
  template <class Vec>
  void from_phases(const double* s, const double* c, Vec& out) const {
    out.resize(wave_.size());
    wave_.apply<Vec>(s, c, &out, nullptr, nullptr);
  }
  const SinusoidBank& wave() const { return wave_; }

 private:
  SinusoidBank wave_;
};

}  // namespace ftclab
