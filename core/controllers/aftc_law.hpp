// Adaptive fault-tolerant control (states b_hat, K_hat, chi_1..chi_n):
//   S = edot + lambda e,  J = S + chi,  chidot = k1 sgn(S) + k2 S
//   Phi = M_hat (qdd_d - lambda edot - chidot) + C_hat (qdot_r - J)
//   u = Phi - mu J - K_hat sat_beta(J),  sat_beta(J)_i = J_i / (|J_i| + beta)
//   tau = u / (1 - b_hat)
//   K_hat' = epsilon ||J||_1
//   b_hat' = -epsilon (1 - b_hat)^2 J^T u, held at 0 where it would leave [0, b_max]
// 1 - b_hat estimates the lowest actuator effectiveness, K_hat the uncertainty bound.
#pragma once

#include <array>

#include "core/controllers/law_input.hpp"

namespace ftclab {

template <class T, int N>
struct AftcLaw {
  static constexpr std::array<const char*, 7> kScalarGains{"k1", "k2", "mu", "beta", "epsilon", "lambda", "b_max"};
  static constexpr std::array<const char*, 0> kJointGains{};
  enum { kK1, kK2, kMu, kBeta, kEpsilon, kLambda, kBMax };
  enum { kBHat = 0, kKHat = 1, kChi = 2 };  // state indices
  static constexpr int state_size(int n) { return n + 2; }
  static void initial_state(const ControllerParams& p, int n, double* x) {
    x[kBHat] = 0.0;
    x[kKHat] = 0.0;
    for (int i = 0; i < n; ++i) x[kChi + i] = p.gain("chi0")[i];
  }
  using Gains = LawGains<T, N, 7, 0>;

  static void compute(const Gains& g, const LawInput<T, N>& in, const T* x, T* tau, T* xdot) {
    using lanes::select;
    using std::abs;
    constexpr int kMax = kLawMaxN<N>;
    const int n = in.size();
    const T &k1 = g.scalar[kK1], &k2 = g.scalar[kK2], &mu = g.scalar[kMu], &beta = g.scalar[kBeta];
    const T &epsilon = g.scalar[kEpsilon], &lambda = g.scalar[kLambda], &b_max = g.scalar[kBMax];
    const T b_hat = x[kBHat];
    const T k_hat = x[kKHat];
    T de[kMax], J[kMax], chi_dot[kMax], v[kMax], u[kMax];
    for (int i = 0; i < n; ++i) {
      de[i] = in.dqr[i] - in.dqd[i];
      const T S = de[i] + lambda * (in.qr[i] - in.qd[i]);
      J[i] = S + x[kChi + i];
      chi_dot[i] = k1 * lanes::sgn(S) + k2 * S;
    }
    for (int i = 0; i < n; ++i) v[i] = in.ddqd[i] - lambda * de[i] - chi_dot[i];
    for (int i = 0; i < n; ++i) u[i] = row_dot(in.M, v, i, n);
    for (int i = 0; i < n; ++i) v[i] = in.dqr[i] - J[i];
    for (int i = 0; i < n; ++i) u[i] = u[i] + row_dot(in.C, v, i, n);
    for (int i = 0; i < n; ++i) u[i] = u[i] - (mu * J[i] + k_hat * J[i] / (abs(J[i]) + beta));

    const T effectiveness = T(1.0) - b_hat;
    const T gain = T(1.0) / effectiveness;  // one division for every joint
    for (int i = 0; i < n; ++i) tau[i] = u[i] * gain;

    T ju = J[0] * u[0], j1 = abs(J[0]);
    for (int i = 1; i < n; ++i) {
      ju = ju + J[i] * u[i];
      j1 = j1 + abs(J[i]);
    }
    const T b_dot = -epsilon * effectiveness * effectiveness * ju;
    const auto held = ((b_hat >= b_max) & (b_dot > T(0.0))) | ((b_hat <= T(0.0)) & (b_dot < T(0.0)));
    xdot[kBHat] = select(held, T(0.0), b_dot);
    xdot[kKHat] = epsilon * j1;
    for (int i = 0; i < n; ++i) xdot[kChi + i] = chi_dot[i];
  }
};

}  // namespace ftclab
