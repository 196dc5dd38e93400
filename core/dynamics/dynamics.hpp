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
#include <Eigen/LU>
#include <array>
#include <cmath>

#include "core/model/dims.hpp"
#include "core/model/robot_model.hpp"
#include "core/simd/fast_sincos.hpp"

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
  // The number of links as a compile-time constant when N is fixed, so that
  // the kernels' loops unroll.
  int links() const {
    if constexpr (D::kDynamic) return n;
    else return N;
  }
};

// cos and sin of psi_k = phi_k - phi_0, the absolute angles relative to the
// base. Only differences phi_k - phi_l enter the dynamics, so D and h come out
// exactly independent of theta0, and psi_0 = 0 costs no trigonometry.
template <int N>
struct BodyTrig {
  typename Dims<N>::VecQ c, s;
};

template <int N, class VecQLike>
inline void body_trig(const VecQLike& q, BodyTrig<N>& out) {
  const int nq = static_cast<int>(q.size());
  out.c.resize(nq);
  out.s.resize(nq);
  out.c[0] = 1.0;
  out.s[0] = 0.0;
  double psi = 0.0;
  for (int k = 1; k < nq; ++k) {
    psi += q[k];
    fast_sincos(psi, out.s[k], out.c[k]);
  }
}

// sin(phi_k - phi_l)
template <int N>
inline double sin_diff(const BodyTrig<N>& t, int k, int l) {
  return t.s[k] * t.c[l] - t.c[k] * t.s[l];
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
  const int nq = model.links() + 1;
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
  const int nq = model.links() + 1;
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
      b += model.G(k, l) * sin_diff(trig, k, l) * w2[l];
    }
    h[k] = b;
  }
  for (int k = nq - 2; k >= 0; --k) h[k] += h[k + 1];  // h = S^T b
}

// dD/dq_j for a joint j in 1..n. Only phi_m, m >= j, depend on q_j, so
// dA_kl/dq_j = G_kl sin(phi_k - phi_l) ([l >= j] - [k >= j]): non-zero only
// where exactly one of k, l lies beyond the joint. The loops run over all
// (k, l) with a mask so that their bounds stay compile-time constants.
template <int N>
inline void inertia_partial(const DynamicsModel<N>& model, const BodyTrig<N>& trig, int j,
                            typename Dims<N>::MatQ& dD) {
  const int nq = model.links() + 1;
  dD.resize(nq, nq);
  for (int k = 0; k < nq; ++k) {
    dD(k, k) = 0.0;
    for (int l = k + 1; l < nq; ++l) {
      const double mask = static_cast<double>(l >= j) - static_cast<double>(k >= j);
      const double a = mask * model.G(k, l) * sin_diff(trig, k, l);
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
  // With r = D21 / D11: dM = dD22 - dD21 r^T - r dD12 + r r^T dD11 (symmetric).
  dM.resize(n, n);
  for (int i = 0; i < n; ++i) {
    const double r_i = D(i + 1, 0) * inv_d11;
    for (int j = i; j < n; ++j) {
      const double r_j = D(j + 1, 0) * inv_d11;
      const double v = dD(i + 1, j + 1) - dD(i + 1, 0) * r_j - r_i * dD(0, j + 1) + r_i * r_j * dD(0, 0);
      dM(i, j) = v;
      dM(j, i) = v;
    }
  }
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

// Christoffel matrix of M with respect to the joint coordinates:
//   C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qdot_i = 1/2 (Mdot + P - P^T),
// Mdot = sum_j dM/dq_j qdot_j and P(:, j) = dM/dq_j qdot_r, so Mdot - 2C = P^T - P is skew.
// Locals are fixed-size (or fixed-maximum) Eigen types: nothing is allocated.
template <int N, class VecNLike>
inline void christoffel(const DynamicsModel<N>& model, const BodyTrig<N>& trig, const typename Dims<N>::MatQ& D,
                        const VecNLike& dqr, typename Dims<N>::MatN& C) {
  const int n = model.links();
  std::array<typename Dims<N>::MatN, Dims<N>::MaxN> dM;  // dM/dq_j
  typename Dims<N>::MatQ dD;
  for (int j = 0; j < n; ++j) {
    inertia_partial<N>(model, trig, j + 1, dD);
    reduced_inertia_derivative<N>(D, dD, dM[j]);
  }
  // Accumulate in a local: writes through C could alias the inputs and force reloads.
  typename Dims<N>::MatN acc, P;
  acc.setZero(n, n);
  P.resize(n, n);
  for (int j = 0; j < n; ++j) {
    acc.noalias() += (0.5 * dqr[j]) * dM[j];  // 1/2 Mdot
    P.col(j).noalias() = dM[j] * dqr;
  }
  acc += 0.5 * (P - P.transpose());
  C = acc;
}

// Accelerations of the full equations D qdd + h = (0, f) by block elimination
// on the unactuated base row (exact): M qdd_r = f - c*, qdd_0 = -(D12 qdd_r + h_0) / D11.
// M must be the Schur complement of this D.
template <int N, class VecNLike>
inline void solve_accelerations(const typename Dims<N>::MatQ& D, const typename Dims<N>::MatN& M,
                                const typename Dims<N>::VecQ& h, const VecNLike& f, typename Dims<N>::VecQ& ddq) {
  const int n = static_cast<int>(M.rows());
  typename Dims<N>::VecN rhs;
  reduced_bias<N>(D, h, rhs);
  rhs = f - rhs;
  ddq.resize(n + 1);
  if constexpr (N != Eigen::Dynamic && N <= 3) {
    ddq.tail(n).noalias() = M.inverse() * rhs;  // closed-form cofactor inverse for tiny fixed sizes
  } else {
    ddq.tail(n) = M.llt().solve(rhs);
  }
  ddq[0] = -(D.row(0).tail(n).dot(ddq.tail(n)) + h[0]) / D(0, 0);
}

}  // namespace ftclab

namespace ftclab {

// Scratch for forward_dynamics().
template <int N>
struct PlantScratch {
  BodyTrig<N> trig;
  typename Dims<N>::MatQ D;
  typename Dims<N>::MatN M;
  typename Dims<N>::VecQ h;
};

// forward_dynamics() after ws.trig already holds body_trig(q).
template <int N, class VecQLike, class VecNLike>
inline void forward_dynamics_from_trig(const DynamicsModel<N>& model, const VecQLike& dq, const VecNLike& joint_torque,
                                       typename Dims<N>::VecQ& ddq, PlantScratch<N>& ws) {
  inertia_matrix<N>(model, ws.trig, ws.D);
  reduced_inertia<N>(ws.D, ws.M);
  bias_vector<N>(model, ws.trig, dq, ws.h);
  solve_accelerations<N>(ws.D, ws.M, ws.h, joint_torque, ddq);
}

// Solves D(q) qdd = (0, joint_torque) - h(q, qdot) for qdd (n+1).
// joint_torque (n) is what reaches the joints: applied actuator torque plus disturbance.
template <int N, class VecQLike, class VecNLike>
inline void forward_dynamics(const DynamicsModel<N>& model, const VecQLike& q, const VecQLike& dq,
                             const VecNLike& joint_torque, typename Dims<N>::VecQ& ddq, PlantScratch<N>& ws) {
  body_trig<N>(q, ws.trig);
  forward_dynamics_from_trig<N>(model, dq, joint_torque, ddq, ws);
}

// Base rate that makes the angular momentum (D qdot)_0 zero for given joint rates.
template <int N, class VecNLike>
inline double zero_momentum_base_rate(const typename Dims<N>::MatQ& D, const VecNLike& dqr) {
  const int n = static_cast<int>(D.rows()) - 1;
  return -D.row(0).tail(n).dot(dqr) / D(0, 0);
}

}  // namespace ftclab
