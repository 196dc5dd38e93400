// Computed torque control: tau = M_hat (qdd_d - kv edot - kp e) + C_hat qdot_r.
#include "core/controllers/registry.hpp"

namespace ftclab {
namespace {

template <int N>
class Ctc final : public Controller<N> {
 public:
  using D = Dims<N>;
  Ctc(const ControllerParams& p, int) : kv_(p.gain("kv")[0]), kp_(p.gain("kp")[0]) {}
  int state_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {}; }
  void initial_state(ControllerState& x) const override { x.resize(0); }

  void compute(const ControlInput<N>& in, const ControllerState&, typename D::VecN& tau,
               ControllerState&) const override {
    typename D::VecN v;
    v = in.ddqd - kv_ * (in.dqr - in.dqd) - kp_ * (in.qr - in.qd);
    tau.noalias() = in.M * v;
    tau.noalias() += in.C * in.dqr;
  }

 private:
  double kv_, kp_;
};

}  // namespace

ControllerDescription ctc_controller() {
  const GainRange non_negative{0.0, INFINITY, false, false};
  ControllerDescription d;
  d.name = "ctc";
  d.description = "computed torque control on the nominal model";
  d.gains = {
      {"kv", "rate gain [1/s]", GainKind::scalar, 0.28, non_negative, true},
      {"kp", "angle gain [1/s^2]", GainKind::scalar, 0.4, non_negative, true},
  };
  d.law = law_factories<Ctc>();
  return d;
}

}  // namespace ftclab
