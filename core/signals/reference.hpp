// Joint reference q_d,i(t) = offset_i + A_i sin(w_i t + p_i) with analytic derivatives.
#pragma once

#include "core/scenario/scenario.hpp"
#include "core/signals/sinusoids.hpp"

namespace ftclab {

class Reference {
 public:
  explicit Reference(const ReferenceParams& r) : offset_(r.offset), wave_(r.amplitude, r.frequency, r.phase) {}

  template <class Vec>
  void at(double t, Vec& qd, Vec& dqd, Vec& ddqd) const {
    const int n = wave_.size();
    qd.resize(n);
    dqd.resize(n);
    ddqd.resize(n);
    wave_.at(t, &qd, &dqd, &ddqd);
    for (int i = 0; i < n; ++i) qd[i] += offset_[i];
  }

  // at() from the bank's phases() at t (shared by references with the same waves).
  template <class Vec>
  void from_phases(const double* s, const double* c, Vec& qd, Vec& dqd, Vec& ddqd) const {
    const int n = wave_.size();
    qd.resize(n);
    dqd.resize(n);
    ddqd.resize(n);
    wave_.apply(s, c, &qd, &dqd, &ddqd);
    for (int i = 0; i < n; ++i) qd[i] += offset_[i];
  }
  const SinusoidBank& wave() const { return wave_; }

 private:
  std::vector<double> offset_;
  SinusoidBank wave_;
};

}  // namespace ftclab
