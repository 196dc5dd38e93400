// Nonsingular fast terminal sliding mode control:
//   s   = e + (1/alpha) sig(e)^a + (1/phi) sig(edot)^b
//   tau = M_hat [qdd_d - (phi/b) sig(edot)^(2-b) (1 + (a/alpha)|e|^(a-1))
//                - sigma1 sig(s)^c1 - sigma2 sig(s)^c2] + C_hat qdot_r
#pragma once

#include "core/controllers/controller.hpp"

namespace ftclab {

template <int N>
class NtsmcController final : public Controller<N> {
 public:
  using D = Dims<N>;
  explicit NtsmcController(const NtsmcGains& gains) : g_(gains) {}
  int state_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {}; }
  void initial_state(typename D::VecX& x) const override { x.resize(0); }
  void compute(const ControlInput<N>& in, const typename D::VecX& x, typename D::VecN& tau,
               typename D::VecX& xdot) const override;

 private:
  NtsmcGains g_;
};

}  // namespace ftclab
