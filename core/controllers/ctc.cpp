#include "core/controllers/ctc.hpp"

namespace ftclab {

template <int N>
void CtcController<N>::compute(const ControlInput<N>& in, const typename D::VecX&, typename D::VecN& tau,
                               typename D::VecX& xdot) const {
  typename D::VecN v;
  v = in.ddqd - g_.kv * (in.dqr - in.dqd) - g_.kp * (in.qr - in.qd);
  tau.noalias() = in.M * v;
  tau.noalias() += in.C * in.dqr;
  xdot.resize(0);
}

FTCLAB_INSTANTIATE_FOR_LINKS(CtcController)

}  // namespace ftclab
