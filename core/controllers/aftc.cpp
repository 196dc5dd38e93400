// Adaptive fault-tolerant control (states b_hat, K_hat, chi_1..chi_n):
//   S = edot + lambda e,  J = S + chi,  chidot = k1 sgn(S) + k2 S
//   Phi = M_hat (qdd_d - lambda edot - chidot) + C_hat (qdot_r - J)
//   u = Phi - mu J - K_hat sat_beta(J),  sat_beta(J)_i = J_i / (|J_i| + beta)
//   tau = u / (1 - b_hat)
//   K_hat' = epsilon ||J||_1
//   b_hat' = -epsilon (1 - b_hat)^2 J^T u, held at 0 where it would leave [0, b_max]
// 1 - b_hat estimates the lowest actuator effectiveness, K_hat the uncertainty bound.
#include <cmath>

#include "core/controllers/registry.hpp"

namespace ftclab {
namespace {

constexpr int kBHat = 0;  // state indices
constexpr int kKHat = 1;
constexpr int kChi = 2;

template <int N>
class Aftc final : public Controller<N> {
 public:
  using D = Dims<N>;
  Aftc(const ControllerParams& p, int n)
      : k1_(p.gain("k1")[0]), k2_(p.gain("k2")[0]), mu_(p.gain("mu")[0]), beta_(p.gain("beta")[0]),
        epsilon_(p.gain("epsilon")[0]), lambda_(p.gain("lambda")[0]), b_max_(p.gain("b_max")[0]),
        chi0_(p.gain("chi0")), n_(n) {}
  int state_size() const override { return n_ + 2; }
  std::vector<std::string> state_names() const override { return controller_description("aftc").state_names(n_); }
  void initial_state(ControllerState& x) const override {
    x.setZero(n_ + 2);
    for (int i = 0; i < n_; ++i) x[kChi + i] = chi0_[i];
  }

  void compute(const ControlInput<N>& in, const ControllerState& x, typename D::VecN& tau,
               ControllerState& xdot) const override {
    const int n = static_cast<int>(in.qr.size());  // compile-time for fixed N
    const double b_hat = x[kBHat];
    const double k_hat = x[kKHat];
    typename D::VecN de, J, chi_dot, v, u;
    de = in.dqr - in.dqd;
    J.resize(n);
    chi_dot.resize(n);
    for (int i = 0; i < n; ++i) {
      const double S = de[i] + lambda_ * (in.qr[i] - in.qd[i]);
      J[i] = S + x[kChi + i];
      chi_dot[i] = k1_ * sgn(S) + k2_ * S;
    }
    v = in.ddqd - lambda_ * de - chi_dot;
    u.noalias() = in.M * v;
    v = in.dqr - J;
    u.noalias() += in.C * v;
    for (int i = 0; i < n; ++i) u[i] -= mu_ * J[i] + k_hat * J[i] / (std::abs(J[i]) + beta_);

    tau = u / (1.0 - b_hat);

    double b_dot = -epsilon_ * (1.0 - b_hat) * (1.0 - b_hat) * J.dot(u);
    if ((b_hat >= b_max_ && b_dot > 0.0) || (b_hat <= 0.0 && b_dot < 0.0)) b_dot = 0.0;
    xdot[kBHat] = b_dot;
    xdot[kKHat] = epsilon_ * J.template lpNorm<1>();
    xdot.segment(kChi, n) = chi_dot;
  }

 private:
  double k1_, k2_, mu_, beta_, epsilon_, lambda_, b_max_;
  std::vector<double> chi0_;
  int n_;
};

}  // namespace

ControllerDescription aftc_controller() {
  const GainRange positive{0.0, INFINITY, true, false};
  ControllerDescription d;
  d.name = "aftc";
  d.description = "adaptive fault-tolerant control: adaptive actuator-effectiveness and uncertainty-bound estimates";
  d.gains = {
      {"k1", "sign gain of the integral sliding variable chi", GainKind::scalar, 0.15, positive, true},
      {"k2", "linear gain of chi", GainKind::scalar, 0.2, positive, true},
      {"mu", "damping on J", GainKind::scalar, 0.5, positive, true},
      {"beta", "boundary layer of sat_beta [rad/s]", GainKind::scalar, 0.001, positive, true},
      {"epsilon", "adaptation rate of b_hat and K_hat", GainKind::scalar, 1.0, {0.0, INFINITY, false, false}, false},
      {"lambda", "sliding-surface slope [1/s]", GainKind::scalar, 3.0, positive, false},
      {"chi0", "initial chi, per joint", GainKind::per_joint, 0.1, {}, false},
      {"b_max", "upper bound of b_hat's projection", GainKind::scalar, 0.95, {0.0, 1.0, true, true}, false},
  };
  d.states = {{"b_hat", GainKind::scalar}, {"k_hat", GainKind::scalar}, {"chi", GainKind::per_joint}};
  d.estimates = {
      {"b_hat_final", "b_hat at the end of the run", [](const double* x) { return x[kBHat]; }},
      {"k_hat_final", "K_hat at the end of the run", [](const double* x) { return x[kKHat]; }},
      {"effectiveness_estimate_final", "1 - b_hat: the estimated lowest actuator effectiveness",
       [](const double* x) { return 1.0 - x[kBHat]; }},
  };
  d.law = law_factories<Aftc>();
  return d;
}

}  // namespace ftclab
