// A bank of sinusoids a_i sin(w_i t + p_i), one per joint, evaluated at a time
// with its first two derivatives. Joints that share a frequency share one
// sincos(w t); the phase enters through precomputed cos p_i, sin p_i.
#pragma once

#include <cmath>
#include <vector>

#include "core/util/fast_sincos.hpp"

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

  // value_i = a_i sin(w_i t + p_i), rate_i its time derivative, accel_i the second.
  // Any output pointer may be null.
  template <class Vec>
  void at(double t, Vec* value, Vec* rate, Vec* accel) const {
    const int n = size();
    double sw = 0.0, cw = 1.0;
    for (int i = 0; i < n; ++i) {
      if (i == 0 || w_[i] != w_[i - 1]) {
        fast_sincos(w_[i] * t, sw, cw);
      }
      const double s = sw * cos_p_[i] + cw * sin_p_[i];  // sin(w t + p)
      const double c = cw * cos_p_[i] - sw * sin_p_[i];  // cos(w t + p)
      if (value) (*value)[i] = a_[i] * s;
      if (rate) (*rate)[i] = a_[i] * w_[i] * c;
      if (accel) (*accel)[i] = -a_[i] * w_[i] * w_[i] * s;
    }
  }

 private:
  std::vector<double> a_, w_, cos_p_, sin_p_;
};

}  // namespace ftclab
