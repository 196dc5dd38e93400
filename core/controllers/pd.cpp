// Proportional-derivative control, the model-free baseline:
//   tau = -Kp e - Kd edot,  e = q - q_d,  Kp = diag(kp), Kd = diag(kd).
#include "core/controllers/registry.hpp"

namespace ftclab {
namespace {

template <int N>
class Pd final : public Controller<N> {
 public:
  using D = Dims<N>;
  Pd(const ControllerParams& p, int n) {
    const std::vector<double>& kp = p.gain("kp");
    const std::vector<double>& kd = p.gain("kd");
    kp_.resize(n);
    kd_.resize(n);
    for (int i = 0; i < n; ++i) {
      kp_[i] = kp[i];
      kd_[i] = kd[i];
    }
  }
  int state_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {}; }
  void initial_state(ControllerState& x) const override { x.resize(0); }

  void compute(const ControlInput<N>& in, const ControllerState&, typename D::VecN& tau,
               ControllerState&) const override {
    tau = -(kp_.cwiseProduct(in.qr - in.qd) + kd_.cwiseProduct(in.dqr - in.dqd));
  }

 private:
  typename D::VecN kp_, kd_;
};

}  // namespace

ControllerDescription pd_controller() {
  const GainRange non_negative{0.0, INFINITY, false, false};
  ControllerDescription d;
  d.name = "pd";
  d.description = "proportional-derivative control per joint, no model (baseline)";
  d.gains = {
      {"kp", "angle gain per joint [N m/rad]", GainKind::per_joint, 1000.0, non_negative, true},
      {"kd", "rate gain per joint [N m s/rad]", GainKind::per_joint, 60.0, non_negative, true},
  };
  d.law = law_factories<Pd>();
  return d;
}

}  // namespace ftclab
