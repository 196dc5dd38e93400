// A bank of sinusoids a_i sin(w_i t + p_i), one per joint, evaluated at a time
// with its first two derivatives. Joints that share a frequency share one
// sincos(w t); the phase enters through precomputed cos p_i, sin p_i.
#pragma once

#include <cmath>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "core/simd/fast_sincos.hpp"

namespace ftclab {

class SinusoidBank {
 public:
  SinusoidBank(const std::vector<double>& amplitude, const std::vector<double>& frequency,
               const std::vector<double>& phase)
      : a_(amplitude), w_(frequency), phase_(phase), cos_p_(phase.size()), sin_p_(phase.size()) {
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
    double s[kMaxWaves], c[kMaxWaves];
    phases(t, s, c);
    apply(s, c, value, rate, accel);
  }

  // sin and cos of w_i t + p_i (size() values each): what banks with the same
  // frequencies and phases share.
  void phases(double t, double* s_out, double* c_out) const {
    const int n = size();
    double sw = 0.0, cw = 1.0;
    for (int i = 0; i < n; ++i) {
      if (i == 0 || w_[i] != w_[i - 1]) {
        fast_sincos(w_[i] * t, sw, cw);
      }
      s_out[i] = sw * cos_p_[i] + cw * sin_p_[i];  // sin(w t + p)
      c_out[i] = cw * cos_p_[i] - sw * sin_p_[i];  // cos(w t + p)
    }
  }

  // The values from phases().
  template <class Vec>
  void apply(const double* s, const double* c, Vec* value, Vec* rate, Vec* accel) const {
    const int n = size();
    for (int i = 0; i < n; ++i) {
      if (value) (*value)[i] = a_[i] * s[i];
      if (rate) (*rate)[i] = a_[i] * w_[i] * c[i];
      if (accel) (*accel)[i] = -a_[i] * w_[i] * w_[i] * s[i];
    }
  }

  // Whether `other` has the same frequencies and phases (its phases() are these).
  bool same_phases(const SinusoidBank& other) const { return w_ == other.w_ && phase_ == other.phase_; }

  static constexpr int kMaxWaves = kMaxLinks;

 private:
  std::vector<double> a_, w_, phase_, cos_p_, sin_p_;
};

}  // namespace ftclab
