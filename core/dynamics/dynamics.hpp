// Free-floating planar robot dynamics, written once for fixed (N = 1, 2, 3)
// and bounded-dynamic (N = Eigen::Dynamic) sizes. All functions are
// allocation-free; they read an immutable DynamicsModel and write into
// caller-owned outputs.
//
// Coordinates q = (theta0, theta1..thetan): base attitude, then relative joint
// angles [rad]. Absolute angles phi = S q with S lower-triangular ones.
//   A_kl = G_kl cos(phi_k - phi_l) + delta_kl J_k,   D(q) = S^T A S
//   b_k  = sum_l G_kl sin(phi_k - phi_l) phidot_l^2,  h = S^T b
//   D qdd + h = (0, tau_applied + d)
// Reduced joint dynamics at zero angular momentum (the base row is unactuated):
//   M = D22 - D21 D12 / D11,  c* = h_r - D21 h_0 / D11,  M qdd_r + c* = tau + d
// and the Christoffel matrix of M, C(q, qdot_r), with C qdot_r = c*.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

#include "core/model/dims.hpp"
#include "core/model/robot_model.hpp"

namespace ftclab {

// Fixed-size copy of a RobotModel for the kernels of size N.
template <int N>
struct DynamicsModel {
  using D = Dims<N>;
  int n = 0;
  typename D::MatQ G;
  typename D::VecQ J;

  DynamicsModel() = default;
  explicit DynamicsModel(const RobotModel& m) : n(m.n), G(m.G), J(m.J) {}
};

// cos and sin of the absolute angles phi = S q.
template <int N>
struct BodyTrig {
  typename Dims<N>::VecQ c, s;
};

template <int N, class VecQLike>
inline void body_trig(const VecQLike& q, BodyTrig<N>& out) {
  const int nq = static_cast<int>(q.size());
  out.c.resize(nq);
  out.s.resize(nq);
  double phi = 0.0;
  for (int k = 0; k < nq; ++k) {
    phi += q[k];
    out.s[k] = std::sin(phi);
    out.c[k] = std::cos(phi);
  }
}

// X <- S^T X S for S lower-triangular ones: (S^T X S)_ab = sum_{k>=a, l>=b} X_kl.
template <class Mat>
inline void congruence_by_s(Mat& X) {
  const int nq = static_cast<int>(X.rows());
  for (int k = nq - 2; k >= 0; --k) X.row(k) += X.row(k + 1);
  for (int l = nq - 2; l >= 0; --l) X.col(l) += X.col(l + 1);
}

// D(q), (n+1) x (n+1), symmetric positive definite, independent of theta0.
template <int N>
inline void inertia_matrix(const DynamicsModel<N>& model, const BodyTrig<N>& trig,
                           typename Dims<N>::MatQ& D) {
  const int nq = model.n + 1;
  D.resize(nq, nq);
  for (int k = 0; k < nq; ++k) {
    D(k, k) = model.G(k, k) + model.J[k];
    for (int l = k + 1; l < nq; ++l) {
      const double a = model.G(k, l) * (trig.c[k] * trig.c[l] + trig.s[k] * trig.s[l]);
      D(k, l) = a;
      D(l, k) = a;
    }
  }
  congruence_by_s(D);
}

// h(q, qdot), the Coriolis and centrifugal vector of the full equations.
template <int N, class VecQLike>
inline void bias_vector(const DynamicsModel<N>& model, const BodyTrig<N>& trig, const VecQLike& dq,
                        typename Dims<N>::VecQ& h) {
  const int nq = model.n + 1;
  typename Dims<N>::VecQ w2;  // phidot^2 (no size constructor: a 1-vector would be value-initialised)
  w2.resize(nq);
  double w = 0.0;
  for (int k = 0; k < nq; ++k) {
    w += dq[k];
    w2[k] = w * w;
  }
  h.resize(nq);
  for (int k = 0; k < nq; ++k) {
    double b = 0.0;
    for (int l = 0; l < nq; ++l) {
      if (l == k) continue;
      const double sin_kl = trig.s[k] * trig.c[l] - trig.c[k] * trig.s[l];
      b += model.G(k, l) * sin_kl * w2[l];
    }
    h[k] = b;
  }
  for (int k = nq - 2; k >= 0; --k) h[k] += h[k + 1];  // h = S^T b
}

// Directional derivative of D along a coordinate velocity v (v_0 is irrelevant):
// dD = sum_i dD/dq_i v_i = S^T Adot S with Adot_kl = -G_kl sin(phi_k - phi_l)(w_k - w_l), w = S v.
template <int N, class VecQLike>
inline void inertia_derivative(const DynamicsModel<N>& model, const BodyTrig<N>& trig, const VecQLike& v,
                               typename Dims<N>::MatQ& dD) {
  const int nq = model.n + 1;
  typename Dims<N>::VecQ w;
  w.resize(nq);
  double acc = 0.0;
  for (int k = 0; k < nq; ++k) {
    acc += v[k];
    w[k] = acc;
  }
  dD.resize(nq, nq);
  for (int k = 0; k < nq; ++k) {
    dD(k, k) = 0.0;
    for (int l = k + 1; l < nq; ++l) {
      const double sin_kl = trig.s[k] * trig.c[l] - trig.c[k] * trig.s[l];
      const double a = -model.G(k, l) * sin_kl * (w[k] - w[l]);
      dD(k, l) = a;
      dD(l, k) = a;
    }
  }
  congruence_by_s(dD);
}

// M = D22 - D21 D12 / D11, n x n.
template <int N>
inline void reduced_inertia(const typename Dims<N>::MatQ& D, typename Dims<N>::MatN& M) {
  const int n = static_cast<int>(D.rows()) - 1;
  const double inv_d11 = 1.0 / D(0, 0);
  M.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = D(i + 1, j + 1) - D(i + 1, 0) * D(0, j + 1) * inv_d11;
}

// dM along the direction whose dD is given (chain rule through the Schur complement).
template <int N>
inline void reduced_inertia_derivative(const typename Dims<N>::MatQ& D, const typename Dims<N>::MatQ& dD,
                                       typename Dims<N>::MatN& dM) {
  const int n = static_cast<int>(D.rows()) - 1;
  const double inv_d11 = 1.0 / D(0, 0);
  const double dd11 = dD(0, 0) * inv_d11 * inv_d11;
  dM.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      dM(i, j) = dD(i + 1, j + 1) - (dD(i + 1, 0) * D(0, j + 1) + D(i + 1, 0) * dD(0, j + 1)) * inv_d11 +
                 D(i + 1, 0) * D(0, j + 1) * dd11;
}

// c* = h_r - D21 h_0 / D11, n.
template <int N>
inline void reduced_bias(const typename Dims<N>::MatQ& D, const typename Dims<N>::VecQ& h,
                         typename Dims<N>::VecN& cstar) {
  const int n = static_cast<int>(D.rows()) - 1;
  cstar.resize(n);
  const double r = h[0] / D(0, 0);
  for (int i = 0; i < n; ++i) cstar[i] = h[i + 1] - D(i + 1, 0) * r;
}

// Scratch for christoffel(): kept by the caller so the kernel never allocates.
template <int N>
struct ChristoffelScratch {
  typename Dims<N>::MatQ dD;
  typename Dims<N>::MatN dM, Mdot, P;
  typename Dims<N>::VecQ dir;
};

// Christoffel matrix of M with respect to the joint coordinates:
//   C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qdot_i = 1/2 (Mdot + P - P^T),
// Mdot = sum_i dM/dq_i qdot_i, P(:, j) = dM/dq_j qdot_r. Mdot - 2C = P^T - P is skew.
template <int N, class VecNLike>
inline void christoffel(const DynamicsModel<N>& model, const BodyTrig<N>& trig, const typename Dims<N>::MatQ& D,
                        const VecNLike& dqr, typename Dims<N>::MatN& C, ChristoffelScratch<N>& ws) {
  const int n = model.n;
  ws.dir.setZero(n + 1);
  ws.dir.tail(n) = dqr;
  inertia_derivative<N>(model, trig, ws.dir, ws.dD);
  reduced_inertia_derivative<N>(D, ws.dD, ws.Mdot);
  ws.P.resize(n, n);
  for (int j = 0; j < n; ++j) {
    ws.dir.setZero(n + 1);
    ws.dir[j + 1] = 1.0;
    inertia_derivative<N>(model, trig, ws.dir, ws.dD);
    reduced_inertia_derivative<N>(D, ws.dD, ws.dM);
    ws.P.col(j).noalias() = ws.dM * dqr;
  }
  C.resize(n, n);
  C = 0.5 * (ws.Mdot + ws.P - ws.P.transpose());
}

}  // namespace ftclab

namespace ftclab {

// Scratch for forward_dynamics().
template <int N>
struct PlantScratch {
  BodyTrig<N> trig;
  typename Dims<N>::MatQ D;
  typename Dims<N>::VecQ h, rhs;
  Eigen::LLT<typename Dims<N>::MatQ> llt;
};

// Solves D(q) qdd = (0, joint_torque) - h(q, qdot) for qdd (n+1).
// joint_torque (n) is what reaches the joints: applied actuator torque plus disturbance.
template <int N, class VecQLike, class VecNLike>
inline void forward_dynamics(const DynamicsModel<N>& model, const VecQLike& q, const VecQLike& dq,
                             const VecNLike& joint_torque, typename Dims<N>::VecQ& ddq, PlantScratch<N>& ws) {
  body_trig<N>(q, ws.trig);
  inertia_matrix<N>(model, ws.trig, ws.D);
  bias_vector<N>(model, ws.trig, dq, ws.h);
  ws.rhs.resize(model.n + 1);
  ws.rhs[0] = -ws.h[0];
  ws.rhs.tail(model.n) = joint_torque - ws.h.tail(model.n);
  ws.llt.compute(ws.D);
  ddq = ws.llt.solve(ws.rhs);
}

// Base rate that makes the angular momentum (D qdot)_0 zero for given joint rates.
template <int N, class VecNLike>
inline double zero_momentum_base_rate(const typename Dims<N>::MatQ& D, const VecNLike& dqr) {
  const int n = static_cast<int>(D.rows()) - 1;
  return -D.row(0).tail(n).dot(dqr) / D(0, 0);
}

}  // namespace ftclab
