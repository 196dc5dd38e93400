// A built-in law (aftc_law.hpp, ...) as a registry controller: the virtual
// Controller<N> the simulator calls for one run, computing with T = double.
#pragma once

#include "core/controllers/law_input.hpp"
#include "core/controllers/registry.hpp"

namespace ftclab {

template <int N, template <class, int> class LawT>
class LawController final : public Controller<N> {
 public:
  using Law = LawT<double, N>;
  using D = Dims<N>;
  LawController(const ControllerParams& p, int n) : type_(p.type), n_(n), params_(p) { law_gains_from<Law>(p, n, gains_); }
  int state_size() const override { return Law::state_size(n_); }
  std::vector<std::string> state_names() const override { return controller_description(type_).state_names(n_); }
  void initial_state(ControllerState& x) const override {
    x.setZero(state_size());
    Law::initial_state(params_, n_, x.data());
  }
  void compute(const ControlInput<N>& in, const ControllerState& x, typename D::VecN& tau,
               ControllerState& xdot) const override {
    LawInput<double, N> li;
    li.n = n_;
    li.qr = in.qr.data();
    li.dqr = in.dqr.data();
    li.qd = in.qd.data();
    li.dqd = in.dqd.data();
    li.ddqd = in.ddqd.data();
    li.M = in.M.data();
    li.C = in.C.data();
    tau.resize(n_);
    Law::compute(gains_, li, x.data(), tau.data(), xdot.data());
  }

 private:
  std::string type_;
  int n_;
  ControllerParams params_;
  typename Law::Gains gains_;
};

}  // namespace ftclab
