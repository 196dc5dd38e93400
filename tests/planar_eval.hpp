// The planar dynamics as the lane kernels compute them (core/loop/
// planar_lanes.hpp, on T = double), returned as Eigen matrices for tests that
// check them against invariants and independent computations.
#pragma once

#include <Eigen/Core>

#include "core/loop/planar_lanes.hpp"
#include "core/model/robot_model.hpp"

namespace ftclab::planar_eval {

// N: the kernels' link count, 1 to 3 or kRuntimeLinks.
template <int N>
lanes::Model<double, N> model_of(const RobotModel& r) {
  lanes::Model<double, N> m;
  m.n = r.n;
  for (int k = 0; k <= r.n; ++k) {
    m.J[k] = r.J[k];
    for (int l = 0; l <= r.n; ++l) m.G[k][l] = r.G(k, l);
  }
  return m;
}

struct Eval {
  Eigen::MatrixXd D;      // inertia matrix, (n+1) x (n+1)
  Eigen::VectorXd h;      // bias vector of the full equations
  Eigen::MatrixXd M, C;   // reduced inertia and its Christoffel matrix, n x n
  Eigen::VectorXd cstar;  // reduced bias h_r - D21 h_0 / D11
};

// At q = (theta0, q_1..q_n), dq = (theta0dot, qdot_1..qdot_n).
template <int N>
Eval evaluate(const lanes::Model<double, N>& m, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  const int n = m.n;
  lanes::Trig<double, N> trig;
  lanes::Dyn<double, N> dyn;
  lanes::body_trig(q.data(), trig, n);
  lanes::inertia(m, trig, dyn);
  double h[kMaxLinks + 1], C[kMaxLinks * kMaxLinks];
  lanes::bias(m, trig, dq.data(), h);
  const Eigen::VectorXd dqr = dq.tail(n);
  lanes::christoffel(m, trig, dyn, dqr.data(), C);
  Eval e;
  e.D.resize(n + 1, n + 1);
  for (int k = 0; k <= n; ++k)
    for (int l = 0; l <= n; ++l) e.D(k, l) = dyn.D[k][l];
  e.h = Eigen::Map<const Eigen::VectorXd>(h, n + 1);
  e.M = Eigen::Map<const Eigen::MatrixXd>(dyn.M, n, n);
  e.C = Eigen::Map<const Eigen::MatrixXd>(C, n, n);
  e.cstar = e.h.tail(n) - e.D.col(0).tail(n) * (e.h[0] / e.D(0, 0));
  return e;
}

// The accelerations (n+1) under joint torques tau (n).
template <int N>
Eigen::VectorXd accelerations(const lanes::Model<double, N>& m, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                              const Eigen::VectorXd& tau) {
  const int n = m.n;
  lanes::Trig<double, N> trig;
  lanes::Dyn<double, N> dyn;
  lanes::body_trig(q.data(), trig, n);
  lanes::inertia(m, trig, dyn);
  double h[kMaxLinks + 1], ddq[kMaxLinks + 1];
  lanes::bias(m, trig, dq.data(), h);
  lanes::solve(dyn, n, h, tau.data(), ddq);
  return Eigen::Map<const Eigen::VectorXd>(ddq, n + 1);
}

}  // namespace ftclab::planar_eval
