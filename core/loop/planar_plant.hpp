// The planar free-floating plant for the simulator (simulate.cpp): positions
// (theta0, q) and velocities (theta0dot, qdot), the true plant's forward
// dynamics and the nominal model the controller sees (dynamics.hpp).
#pragma once

#include <algorithm>
#include <cmath>

#include "core/dynamics/dynamics.hpp"
#include "core/model/robot_model.hpp"
#include "core/scenario/scenario.hpp"

namespace ftclab {

template <int N>
class PlanarPlant {
 public:
  using D = Dims<N>;
  using Pos = typename D::VecQ;
  using Vel = typename D::VecQ;

  PlanarPlant(const Scenario& s, bool exact_measurement)
      : n_(s.n()), plant_(make_robot_model(s.robot, s.plant)), nominal_(make_robot_model(s.robot)) {
    auto all_one = [](const std::vector<double>& v) { return std::all_of(v.begin(), v.end(), [](double x) { return x == 1.0; }); };
    const bool nominal_plant = s.plant.base_mass_scale == 1.0 && s.plant.base_inertia_scale == 1.0 &&
                               all_one(s.plant.link_mass_scale) && all_one(s.plant.link_inertia_scale);
    // Without sensor noise the controller evaluates its model where the plant
    // is: the trigonometry is computed once per stage; with a nominal plant
    // too, so are the inertia matrix and M.
    exact_measurement_ = exact_measurement;
    share_model_ = nominal_plant && exact_measurement;
  }

  // The base rate follows from zero angular momentum.
  void initial(const Scenario& s, Pos& x, Vel& v) {
    x.resize(n() + 1);
    v.resize(n() + 1);
    x[0] = s.initial.base_angle;
    v[0] = 0.0;
    for (int i = 0; i < n(); ++i) {
      x[i + 1] = s.initial.joint_angles[i];
      v[i + 1] = s.initial.joint_rates[i];
    }
    body_trig<N>(x, ws_.trig);
    inertia_matrix<N>(plant_, ws_.trig, ws_.D);
    v[0] = zero_momentum_base_rate<N>(ws_.D, v.tail(n()));
  }

  // M_hat and C_hat of the nominal model at the measured joints (qr, dqr),
  // the plant being at x.
  void controller_model(const Pos& x, const typename D::VecN& qr, const typename D::VecN& dqr,
                        typename D::MatN& M, typename D::MatN& C) {
    // Exact measurement: the controller's trig is the plant's at this state.
    BodyTrig<N>* trig = &ws_.trig;
    if (exact_measurement_) {
      body_trig<N>(x, ws_.trig);
    } else {
      meas_q_.resize(n() + 1);
      meas_q_[0] = x[0];
      meas_q_.tail(n()) = qr;
      body_trig<N>(meas_q_, nominal_trig_);
      trig = &nominal_trig_;
    }
    if (share_model_) {
      // Plant and nominal model coincide too: D and M at this state serve both.
      inertia_matrix<N>(plant_, *trig, ws_.D);
      reduced_inertia<N>(ws_.D, ws_.M);
      M = ws_.M;
      christoffel<N>(plant_, *trig, ws_.D, dqr, C);
    } else {
      inertia_matrix<N>(nominal_, *trig, nominal_D_);
      reduced_inertia<N>(nominal_D_, M);
      christoffel<N>(nominal_, *trig, nominal_D_, dqr, C);
    }
  }

  // Accelerations under the joint torques; `after_control`: controller_model
  // ran at this state just before (its work is reused).
  void accelerations(const Pos& x, const Vel& v, const typename D::VecN& joint_torque, bool after_control, Vel& a) {
    if (!after_control || !exact_measurement_) {
      forward_dynamics<N>(plant_, x, v, joint_torque, a, ws_);
    } else if (share_model_) {
      // trig, D and M at x are already in ws_ from controller_model().
      bias_vector<N>(plant_, ws_.trig, v, ws_.h);
      solve_accelerations<N>(ws_.D, ws_.M, ws_.h, joint_torque, a);
    } else {
      forward_dynamics_from_trig<N>(plant_, v, joint_torque, a, ws_);  // trig from controller_model()
    }
  }

  static void position_rate(const Pos&, const Vel& v, Pos& rate) { rate = v; }
  static void normalize(Pos&) {}
  static double base_angle(const Pos& x) { return x[0]; }
  bool diverged(const Pos& x, const Vel& v, double bound) const {
    for (int i = 0; i <= n(); ++i)
      if (!(std::abs(x[i]) <= bound) || !(std::abs(v[i]) <= bound)) return true;
    return false;
  }
  // Columns of the trace beyond the shared ones (none: base_angle says it all).
  static std::vector<std::string> pose_columns() { return {}; }
  static void pose_values(const Pos&, std::vector<double>&) {}

 private:
  int n() const {
    if constexpr (D::kDynamic) return n_;
    else return N;
  }

  int n_;
  DynamicsModel<N> plant_, nominal_;
  bool exact_measurement_ = false;
  bool share_model_ = false;
  PlantScratch<N> ws_;
  BodyTrig<N> nominal_trig_;
  typename D::MatQ nominal_D_;
  typename D::VecQ meas_q_;
};

}  // namespace ftclab
