// Computed torque control: tau = M_hat (qdd_d - kv edot - kp e) + C_hat qdot_r.
#pragma once

#include "core/controllers/controller.hpp"

namespace ftclab {

template <int N>
class CtcController final : public Controller<N> {
 public:
  using D = Dims<N>;
  explicit CtcController(const CtcGains& gains) : g_(gains) {}
  int state_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {}; }
  void initial_state(typename D::VecX& x) const override { x.resize(0); }
  void compute(const ControlInput<N>& in, const typename D::VecX& x, typename D::VecN& tau,
               typename D::VecX& xdot) const override;

 private:
  CtcGains g_;
};

}  // namespace ftclab
