// Computed torque control: tau = M_hat (qdd_d - kv edot - kp e) + C_hat qdot_r.
#pragma once

#include <array>

#include "core/controllers/law_input.hpp"

namespace ftclab {

template <class T, int N>
struct CtcLaw {
  static constexpr std::array<const char*, 2> kScalarGains{"kv", "kp"};
  static constexpr std::array<const char*, 0> kJointGains{};
  enum { kKv, kKp };
  static constexpr int state_size(int) { return 0; }
  static void initial_state(const ControllerParams&, int, double*) {}
  using Gains = LawGains<T, N, 2, 0>;

  static void compute(const Gains& g, const LawInput<T, N>& in, const T*, T* tau, T*) {
    const int n = in.size();
    T v[kLawMaxN<N>];
    for (int i = 0; i < n; ++i)
      v[i] = in.ddqd[i] - g.scalar[kKv] * (in.dqr[i] - in.dqd[i]) - g.scalar[kKp] * (in.qr[i] - in.qd[i]);
    for (int i = 0; i < n; ++i) tau[i] = row_dot(in.M, v, i, n) + row_dot(in.C, in.dqr, i, n);
  }
};

}  // namespace ftclab
