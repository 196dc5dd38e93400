// Proportional-derivative control, the model-free baseline:
//   tau = -Kp e - Kd edot,  e = q - q_d,  Kp = diag(kp), Kd = diag(kd).
#pragma once

#include <array>

#include "core/controllers/law_input.hpp"

namespace ftclab {

template <class T, int N>
struct PdLaw {
  static constexpr std::array<const char*, 0> kScalarGains{};
  static constexpr std::array<const char*, 2> kJointGains{"kp", "kd"};
  enum { kKp, kKd };
  static constexpr int state_size(int) { return 0; }
  static void initial_state(const ControllerParams&, int, double*) {}
  using Gains = LawGains<T, N, 0, 2>;

  static void compute(const Gains& g, const LawInput<T, N>& in, const T*, T* tau, T*) {
    const int n = in.size();
    for (int i = 0; i < n; ++i)
      tau[i] = -(g.joint[kKp][i] * (in.qr[i] - in.qd[i]) + g.joint[kKd][i] * (in.dqr[i] - in.dqd[i]));
  }
};

}  // namespace ftclab
