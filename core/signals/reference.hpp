// Joint reference q_d,i(t) = offset_i + A_i sin(w_i t + p_i) with analytic
// derivatives, evaluated on lanes (core/loop/lane_signals.hpp).
#pragma once

#include "core/scenario/scenario.hpp"
#include "core/signals/sinusoids.hpp"

namespace ftclab {

class Reference {
 public:
  explicit Reference(const ReferenceParams& r) : offset_(r.offset), wave_(r.amplitude, r.frequency, r.phase) {}

  const SinusoidBank& wave() const { return wave_; }
  double offset(int i) const { return offset_[i]; }

 private:
  std::vector<double> offset_;
  SinusoidBank wave_;
};

}  // namespace ftclab
