// Nonsingular fast terminal sliding mode control:
//   s   = e + (1/alpha) sig(e)^a + (1/phi) sig(edot)^b
//   tau = M_hat [qdd_d - (phi/b) sig(edot)^(2-b) (1 + (a/alpha)|e|^(a-1))
//                - sigma1 sig(s)^c1 - sigma2 sig(s)^c2] + C_hat qdot_r
// The powers are lanes::pow_nonnegative, lanes::exp and lanes::log: the same
// functions for a lone run and for SIMD lanes.
#pragma once

#include <array>

#include "core/controllers/law_input.hpp"

namespace ftclab {

template <class T, int N>
struct NtsmcLaw {
  static constexpr std::array<const char*, 8> kScalarGains{"alpha", "phi", "sigma1", "sigma2", "a", "b", "c1", "c2"};
  static constexpr std::array<const char*, 0> kJointGains{};
  enum { kAlpha, kPhi, kSigma1, kSigma2, kA, kB, kC1, kC2 };
  static constexpr int state_size(int) { return 0; }
  static void initial_state(const ControllerParams&, int, double*) {}
  using Gains = LawGains<T, N, 8, 0>;

  static void compute(const Gains& g, const LawInput<T, N>& in, const T*, T* tau, T*) {
    using lanes::all;
    using lanes::any;
    using lanes::select;
    using lanes::sgn;
    using std::abs;
    constexpr int kMax = kLawMaxN<N>;
    const int n = in.size();
    const T &alpha = g.scalar[kAlpha], &phi = g.scalar[kPhi], &sigma1 = g.scalar[kSigma1];
    const T &sigma2 = g.scalar[kSigma2], &a = g.scalar[kA], &b = g.scalar[kB], &c1 = g.scalar[kC1], &c2 = g.scalar[kC2];
    T v[kMax], e[kMax], de[kMax], abs_e[kMax], abs_de[kMax], e_pow_a1[kMax], de_pow_b[kMax], s[kMax];
    // Powers shared between terms (|e|^a = |e| |e|^(a-1), |de|^(2-b) = |de| / |de|^(b-1),
    // |s|^c = exp(c log|s|)): 2 powers, 1 log and 2 exp per joint instead of 6 powers.
    // Each stage of the law runs for every joint before the next: the joints'
    // transcendental functions are independent and overlap.
    for (int i = 0; i < n; ++i) {
      e[i] = in.qr[i] - in.qd[i];
      de[i] = in.dqr[i] - in.dqd[i];
      abs_e[i] = abs(e[i]);
      abs_de[i] = abs(de[i]);
    }
    for (int i = 0; i < n; ++i) e_pow_a1[i] = lanes::pow_nonnegative(abs_e[i], a - T(1.0));  // a > 1: 0 at e = 0
    for (int i = 0; i < n; ++i) de_pow_b[i] = lanes::pow_nonnegative(abs_de[i], b);
    // Reciprocals once per evaluation: a division costs several multiplications.
    const T inv_alpha = T(1.0) / alpha, inv_phi = T(1.0) / phi;
    for (int i = 0; i < n; ++i) {
      s[i] = e[i] + e[i] * e_pow_a1[i] * inv_alpha + sgn(de[i]) * de_pow_b[i] * inv_phi;  // sig(e)^a = e |e|^(a-1)
      const auto positive = de_pow_b[i] > T(0.0);
      T de_pow_2b = (abs_de[i] / de_pow_b[i]) * abs_de[i];
      if (!all(positive)) de_pow_2b = select(positive, de_pow_2b, lanes::pow_nonnegative(abs_de[i], T(2.0) - b));
      v[i] = in.ddqd[i] - (phi / b) * sgn(de[i]) * de_pow_2b * (T(1.0) + (a / alpha) * e_pow_a1[i]);
    }
    for (int i = 0; i < n; ++i) {
      const auto moving = s[i] != T(0.0);
      if (any(moving)) {
        const T log_s = lanes::log(abs(s[i]));
        v[i] = v[i] - select(moving, sgn(s[i]) * (sigma1 * lanes::exp(c1 * log_s) + sigma2 * lanes::exp(c2 * log_s)), T(0.0));
      }
    }
    for (int i = 0; i < n; ++i) tau[i] = row_dot(in.M, v, i, n) + row_dot(in.C, in.dqr, i, n);
  }
};

}  // namespace ftclab
