#include "core/controllers/aftc.hpp"

#include <cmath>

namespace ftclab {

template <int N>
std::vector<std::string> AftcController<N>::state_names() const {
  std::vector<std::string> names{"b_hat", "k_hat"};
  for (int i = 1; i <= n_; ++i) names.push_back("chi" + std::to_string(i));
  return names;
}

template <int N>
void AftcController<N>::initial_state(typename D::VecX& x) const {
  x.setZero(n_ + 2);
  for (int i = 0; i < n_; ++i) x[kChi + i] = g_.chi0[i];
}

template <int N>
void AftcController<N>::compute(const ControlInput<N>& in, const typename D::VecX& x, typename D::VecN& tau,
                                typename D::VecX& xdot) const {
  const int n = static_cast<int>(in.qr.size());  // compile-time for fixed N
  const double b_hat = x[kBHat];
  const double k_hat = x[kKHat];
  typename D::VecN de, J, chi_dot, v, u;
  de = in.dqr - in.dqd;
  J.resize(n);
  chi_dot.resize(n);
  for (int i = 0; i < n; ++i) {
    const double S = de[i] + g_.lambda * (in.qr[i] - in.qd[i]);
    J[i] = S + x[kChi + i];
    chi_dot[i] = g_.k1 * sgn(S) + g_.k2 * S;
  }
  v = in.ddqd - g_.lambda * de - chi_dot;
  u.noalias() = in.M * v;
  v = in.dqr - J;
  u.noalias() += in.C * v;
  for (int i = 0; i < n; ++i) u[i] -= g_.mu * J[i] + k_hat * J[i] / (std::abs(J[i]) + g_.beta);

  tau = u / (1.0 - b_hat);

  double b_dot = -g_.epsilon * (1.0 - b_hat) * (1.0 - b_hat) * J.dot(u);
  if ((b_hat >= g_.b_max && b_dot > 0.0) || (b_hat <= 0.0 && b_dot < 0.0)) b_dot = 0.0;
  xdot.resize(n + 2);
  xdot[kBHat] = b_dot;
  xdot[kKHat] = g_.epsilon * J.template lpNorm<1>();
  xdot.segment(kChi, n) = chi_dot;
}

FTCLAB_INSTANTIATE_FOR_LINKS(AftcController)

}  // namespace ftclab
