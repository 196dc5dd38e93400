#include "core/controllers/ntsmc.hpp"

#include <cmath>

namespace ftclab {

template <int N>
void NtsmcController<N>::compute(const ControlInput<N>& in, const typename D::VecX&, typename D::VecN& tau,
                                 typename D::VecX& xdot) const {
  const int n = static_cast<int>(in.qr.size());
  typename D::VecN v;
  v.resize(n);
  for (int i = 0; i < n; ++i) {
    const double e = in.qr[i] - in.qd[i];
    const double de = in.dqr[i] - in.dqd[i];
    const double s = e + sig(e, g_.a) / g_.alpha + sig(de, g_.b) / g_.phi;
    const double equivalent = (g_.phi / g_.b) * sig(de, 2.0 - g_.b) * (1.0 + (g_.a / g_.alpha) * std::pow(std::abs(e), g_.a - 1.0));
    v[i] = in.ddqd[i] - equivalent - g_.sigma1 * sig(s, g_.c1) - g_.sigma2 * sig(s, g_.c2);
  }
  tau.noalias() = in.M * v;
  tau.noalias() += in.C * in.dqr;
  xdot.resize(0);
}

FTCLAB_INSTANTIATE_FOR_LINKS(NtsmcController)

}  // namespace ftclab
