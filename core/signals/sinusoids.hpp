// A bank of sinusoids a_i sin(w_i t + p_i), one per joint: its constants.
// Joints that share a frequency share one sincos(w t); the phase enters
// through precomputed cos p_i, sin p_i. The values and their first two
// derivatives are evaluated on lanes (core/loop/lane_signals.hpp), for a lone run too.
#pragma once

#include <cmath>
#include <vector>

namespace ftclab {

class SinusoidBank {
 public:
  SinusoidBank(const std::vector<double>& amplitude, const std::vector<double>& frequency,
               const std::vector<double>& phase)
      : a_(amplitude), w_(frequency), cos_p_(phase.size()), sin_p_(phase.size()) {
    for (std::size_t i = 0; i < phase.size(); ++i) {
      cos_p_[i] = std::cos(phase[i]);
      sin_p_[i] = std::sin(phase[i]);
    }
  }

  int size() const { return static_cast<int>(a_.size()); }

  // The frequency whose w t wave i takes the sine and cosine of: the first of
  // its run of equal frequencies (one sincos per run).
  double sincos_frequency(int i) const {
    while (i > 0 && w_[i] == w_[i - 1]) --i;
    return w_[i];
  }
  double amplitude(int i) const { return a_[i]; }
  double frequency(int i) const { return w_[i]; }
  double cos_phase(int i) const { return cos_p_[i]; }
  double sin_phase(int i) const { return sin_p_[i]; }

 private:
  std::vector<double> a_, w_, cos_p_, sin_p_;
};

}  // namespace ftclab
