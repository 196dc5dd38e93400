// Adaptive fault-tolerant control (states b_hat, K_hat, chi_1..chi_n):
//   S = edot + lambda e,  J = S + chi,  chidot = k1 sgn(S) + k2 S
//   Phi = M_hat (qdd_d - lambda edot - chidot) + C_hat (qdot_r - J)
//   u = Phi - mu J - K_hat sat_beta(J),  sat_beta(J)_i = J_i / (|J_i| + beta)
//   tau = u / (1 - b_hat)
//   K_hat' = epsilon ||J||_1
//   b_hat' = -epsilon (1 - b_hat)^2 J^T u, held at 0 where it would leave [0, b_max]
// 1 - b_hat estimates the lowest actuator effectiveness, K_hat the uncertainty bound.
#pragma once

#include "core/controllers/controller.hpp"

namespace ftclab {

template <int N>
class AftcController final : public Controller<N> {
 public:
  using D = Dims<N>;
  AftcController(const AftcGains& gains, int n) : g_(gains), n_(n) {}
  int state_size() const override { return n_ + 2; }
  std::vector<std::string> state_names() const override;
  void initial_state(typename D::VecX& x) const override;
  void compute(const ControlInput<N>& in, const typename D::VecX& x, typename D::VecN& tau,
               typename D::VecX& xdot) const override;

  static constexpr int kBHat = 0;  // state indices
  static constexpr int kKHat = 1;
  static constexpr int kChi = 2;

 private:
  AftcGains g_;
  int n_;
};

}  // namespace ftclab
