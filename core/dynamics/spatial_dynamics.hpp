// Free-floating spatial robot dynamics (Featherstone's spatial algebra), for
// N actuated joints (fixed N = 1, 2, 3, or Eigen::Dynamic up to kMaxLinks).
// Allocation-free: fixed-size or fixed-maximum Eigen types only.
//
// Everything is expressed in the base frame at the base origin: the dynamics
// of a free-floating robot do not depend on the base's pose. Spatial vectors
// are (angular; linear). Velocities nu = (nu_b, qdot): nu_b the base twist
// (omega; velocity of the base origin), base axes.
//   Body b: pose (R_b, p_b), motion axis S_b = (a_b; p_b x a_b), spatial
//   inertia I_b; composite inertia Ic_b = sum of I over b's subtree.
//   H = [A  B; B^T  H_mm]: A = Ic_0, B_b = Ic_b S_b = F_b, H_mm(i, a) = F_i^T S_a
//   (a an ancestor of i or i itself, zero for bodies on different branches).
//   H nudot + c(q, nu) = (0; tau), c by recursive Newton-Euler (nudot = 0).
// Reduced joint dynamics at zero momentum (nu_b = -A^-1 B qdot):
//   M = H_mm - B^T A^-1 B,  C = 1/2 (Mdot + P - P^T),  P(:, k) = dM/dq_k qdot,
// the Christoffel matrix of M, so that C qdot = the reduced bias and
// Mdot - 2 C is skew. docs/model.md derives Mdot and P.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <array>
#include <cstdint>
#include <limits>

#include "core/model/dims.hpp"
#include "core/model/spatial_robot.hpp"
#include "core/simd/fast_sincos.hpp"

namespace ftclab {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

template <int N>
struct SpatialDims {
  static constexpr bool kDynamic = (N == Eigen::Dynamic);
  static constexpr int MaxN = kDynamic ? kMaxLinks : N;
  static constexpr int MaxB = MaxN + 1;                     // bodies, base included
  static constexpr int V = kDynamic ? Eigen::Dynamic : N + 6;  // velocity coordinates
  static constexpr int P = kDynamic ? Eigen::Dynamic : N + 7;  // position coordinates (quaternion base)
  using VecV = Eigen::Matrix<double, V, 1, 0, MaxN + 6, 1>;
  using VecP = Eigen::Matrix<double, P, 1, 0, MaxN + 7, 1>;
  using MatV = Eigen::Matrix<double, V, V, 0, MaxN + 6, MaxN + 6>;
  using Mat6N = Eigen::Matrix<double, 6, N, 0, 6, MaxN>;
};

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// v x m for motion vectors (crm(v) m).
inline Vec6 motion_cross(const Vec6& v, const Vec6& m) {
  Vec6 r;
  r.head<3>() = v.head<3>().cross(m.head<3>());
  r.tail<3>() = v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return r;
}

// v x* f for a force vector f (crf(v) f = -crm(v)^T f).
inline Vec6 force_cross(const Vec6& v, const Vec6& f) {
  Vec6 r;
  r.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  r.tail<3>() = v.head<3>().cross(f.tail<3>());
  return r;
}

// Spatial inertia at the frame origin of a body of mass m, mass centre c and
// rotational inertia Ic about c (all in that frame's axes).
inline Mat6 spatial_inertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
  const Eigen::Matrix3d cx = skew(c);
  Mat6 I;
  I.topLeftCorner<3, 3>() = Ic + m * cx * cx.transpose();
  I.topRightCorner<3, 3>() = m * cx;
  I.bottomLeftCorner<3, 3>() = m * cx.transpose();
  I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return I;
}

// Kernel copy of a SpatialRobot for N joints.
template <int N>
struct SpatialModel {
  using SD = SpatialDims<N>;
  int n = 0;
  std::array<int, SD::MaxB> parent{}, joint{};
  std::array<Eigen::Matrix3d, SD::MaxB> tree_rotation;
  std::array<Eigen::Vector3d, SD::MaxB> tree_translation, axis, com;
  std::array<Eigen::Matrix3d, SD::MaxB> inertia;  // about the mass centre, body axes
  std::array<double, SD::MaxB> mass{};
  std::array<std::uint32_t, SD::MaxB> lineage{};  // bit a: body a is b or one of its ancestors

  SpatialModel() = default;
  explicit SpatialModel(const SpatialRobot& r) : n(r.n()) {
    for (int b = 0; b <= n; ++b) {
      const SpatialBody& s = r.bodies[b];
      parent[b] = s.parent;
      joint[b] = s.joint;
      tree_rotation[b] = s.rotation;
      tree_translation[b] = s.translation;
      axis[b] = s.axis;
      com[b] = s.com;
      inertia[b] = s.inertia;
      mass[b] = s.mass;
      lineage[b] = (std::uint32_t{1} << b) | (b > 0 ? lineage[s.parent] : 0u);
    }
  }
  int joints() const {
    if constexpr (SD::kDynamic) return n;
    else return N;
  }
  // a is b or an ancestor of b
  bool in_lineage(int a, int b) const { return (lineage[b] >> a) & 1u; }
};

// What one evaluation at joint angles q computes, reused by every term.
template <int N>
struct SpatialKinematics {
  using SD = SpatialDims<N>;
  std::array<Eigen::Matrix3d, SD::MaxB> R;  // body axes in base axes
  std::array<Eigen::Vector3d, SD::MaxB> p;  // body origin in the base frame
  std::array<Vec6, SD::MaxB> S, F;          // motion axis; F = Ic S
  std::array<Mat6, SD::MaxB> I, Ic;         // body and composite inertia
};

// Poses, axes and inertias of every body at joint angles q (joint order).
template <int N, class VecLike>
inline void spatial_kinematics(const SpatialModel<N>& m, const VecLike& q, SpatialKinematics<N>& k) {
  const int n = m.joints();
  k.R[0].setIdentity();
  k.p[0].setZero();
  k.I[0] = spatial_inertia(m.mass[0], m.com[0], m.inertia[0]);
  for (int b = 1; b <= n; ++b) {
    const int l = m.parent[b];
    double s, c;
    fast_sincos(q[m.joint[b]], s, c);
    const Eigen::Vector3d& a = m.axis[b];
    const Eigen::Matrix3d ax = skew(a);
    const Eigen::Matrix3d joint_rotation = Eigen::Matrix3d::Identity() + s * ax + (1.0 - c) * (ax * ax);
    const Eigen::Matrix3d to_joint = k.R[l] * m.tree_rotation[b];
    k.R[b] = to_joint * joint_rotation;
    k.p[b] = k.p[l] + k.R[l] * m.tree_translation[b];
    const Eigen::Vector3d axis = to_joint * a;
    k.S[b].template head<3>() = axis;
    k.S[b].template tail<3>() = k.p[b].cross(axis);
    k.I[b] = spatial_inertia(m.mass[b], k.p[b] + k.R[b] * m.com[b], k.R[b] * m.inertia[b] * k.R[b].transpose());
  }
  for (int b = 0; b <= n; ++b) k.Ic[b] = k.I[b];
  for (int b = n; b >= 1; --b) k.Ic[m.parent[b]] += k.Ic[b];
  for (int b = 1; b <= n; ++b) k.F[b].noalias() = k.Ic[b] * k.S[b];
}

// The full mass matrix H (6 + n) after spatial_kinematics.
template <int N>
inline void spatial_mass_matrix(const SpatialModel<N>& m, const SpatialKinematics<N>& k,
                                typename SpatialDims<N>::MatV& H) {
  const int n = m.joints();
  H.setZero(6 + n, 6 + n);
  H.template topLeftCorner<6, 6>() = k.Ic[0];
  for (int b = 1; b <= n; ++b) {
    const int i = 6 + m.joint[b];
    H.template block<6, 1>(0, i) = k.F[b];
    H.template block<1, 6>(i, 0) = k.F[b].transpose();
    for (int a = b; a > 0; a = m.parent[a]) {
      const double v = k.F[b].dot(k.S[a]);
      H(i, 6 + m.joint[a]) = v;
      H(6 + m.joint[a], i) = v;
    }
  }
}

// c(q, nu): the forces that hold nudot = 0, by recursive Newton-Euler in the
// base frame taken as inertial at this instant (v: body twists, scratch).
template <int N, class VecLike>
inline void spatial_bias(const SpatialModel<N>& m, const SpatialKinematics<N>& k, const Vec6& nu_b, const VecLike& qd,
                         typename SpatialDims<N>::VecV& c) {
  const int n = m.joints();
  std::array<Vec6, SpatialDims<N>::MaxB> v, a, f;
  v[0] = nu_b;
  a[0].setZero();
  f[0] = force_cross(v[0], k.I[0] * v[0]);
  for (int b = 1; b <= n; ++b) {
    const int l = m.parent[b];
    const Vec6 u = k.S[b] * qd[m.joint[b]];
    v[b] = v[l] + u;
    a[b] = a[l] + motion_cross(v[b], u);
    f[b].noalias() = k.I[b] * a[b];
    f[b] += force_cross(v[b], k.I[b] * v[b]);
  }
  c.resize(6 + n);
  for (int b = n; b >= 1; --b) {
    c[6 + m.joint[b]] = k.S[b].dot(f[b]);
    f[m.parent[b]] += f[b];
  }
  c.template head<6>() = f[0];
}

// The base twist that makes the total momentum zero for joint rates qd.
template <int N, class VecLike>
inline Vec6 zero_momentum_twist(const SpatialModel<N>& m, const SpatialKinematics<N>& k, const VecLike& qd) {
  Vec6 h = Vec6::Zero();
  for (int b = 1; b <= m.joints(); ++b) h += k.F[b] * qd[m.joint[b]];
  return -k.Ic[0].llt().solve(h);
}

// Scratch of the forward dynamics.
template <int N>
struct SpatialScratch {
  SpatialKinematics<N> kin;
  typename SpatialDims<N>::MatV H;
  typename SpatialDims<N>::VecV c, rhs;
  Eigen::LLT<typename SpatialDims<N>::MatV> llt;
};

// nudot = H^-1 ((0; tau) - c) at (q, nu_b, qd); kinematics at q must be in ws.kin.
template <int N, class VecLike, class TauLike>
inline void spatial_accelerations(const SpatialModel<N>& m, const Vec6& nu_b, const VecLike& qd, const TauLike& tau,
                                  SpatialScratch<N>& ws, typename SpatialDims<N>::VecV& nudot) {
  const int n = m.joints();
  spatial_mass_matrix<N>(m, ws.kin, ws.H);
  spatial_bias<N>(m, ws.kin, nu_b, qd, ws.c);
  ws.rhs.resize(6 + n);
  ws.rhs.template head<6>().setZero();
  ws.rhs.tail(n) = tau;
  ws.rhs -= ws.c;
  ws.llt.compute(ws.H);
  nudot = ws.llt.solve(ws.rhs);
  // H not positive definite (a degenerate plant): NaN accelerations end the run as diverged.
  if (ws.llt.info() != Eigen::Success) nudot.setConstant(6 + n, std::numeric_limits<double>::quiet_NaN());
}

// M(q) and its Christoffel matrix C(q, qd) of the reduced joint dynamics,
// after spatial_kinematics at q.
template <int N, class VecLike>
inline void spatial_reduced_model(const SpatialModel<N>& m, const SpatialKinematics<N>& k, const VecLike& qd,
                                  typename Dims<N>::MatN& M, typename Dims<N>::MatN& C) {
  using SD = SpatialDims<N>;
  const int n = m.joints();
  typename SD::Mat6N B, G, Bdot;
  B.resize(6, n);
  Bdot.resize(6, n);
  for (int b = 1; b <= n; ++b) B.col(m.joint[b]) = k.F[b];
  const Eigen::LLT<Mat6> A(k.Ic[0]);
  G = A.solve(B);

  typename Dims<N>::MatN Hmm, Hmm_dot, P;
  Hmm.setZero(n, n);  // bodies on different branches do not couple
  Hmm_dot.setZero(n, n);
  P.setZero(n, n);
  // Body twists at zero momentum (v) and those of the joints alone (w: the
  // base held still, which is how Mdot moves the bodies).
  std::array<Vec6, SD::MaxB> v, w, Sdot, g, hc;
  std::array<Mat6, SD::MaxB> Ic_dot;
  Vec6 nu_b = Vec6::Zero();
  for (int b = 1; b <= n; ++b) nu_b.noalias() -= G.col(m.joint[b]) * qd[m.joint[b]];
  v[0] = nu_b;
  w[0].setZero();
  Ic_dot[0].setZero();
  hc[0].noalias() = k.I[0] * v[0];
  for (int b = 1; b <= n; ++b) {
    const int l = m.parent[b];
    const Vec6 u = k.S[b] * qd[m.joint[b]];
    v[b] = v[l] + u;
    w[b] = w[l] + u;
    Sdot[b] = motion_cross(w[b], k.S[b]);
    hc[b].noalias() = k.I[b] * v[b];
    // d/dt I = crf(w) I - I crm(w) = X + X^T with X = crf(w) I (I symmetric).
    Mat6 X;
    for (int col = 0; col < 6; ++col) X.col(col) = force_cross(w[b], k.I[b].col(col));
    Ic_dot[b] = X + X.transpose();
  }
  for (int b = n; b >= 1; --b) {
    hc[m.parent[b]] += hc[b];
    Ic_dot[m.parent[b]] += Ic_dot[b];
  }
  for (int b = 1; b <= n; ++b) {
    // dp_b/dq_b (the base row of the momentum's derivative) and Bdot.
    g[b] = force_cross(k.S[b], hc[b]) - k.Ic[b] * motion_cross(k.S[b], v[b]);
    Bdot.col(m.joint[b]).noalias() = Ic_dot[b] * k.S[b] + k.Ic[b] * Sdot[b];
  }
  for (int i = 1; i <= n; ++i) {
    const int ji = m.joint[i];
    for (int a = i; a > 0; a = m.parent[a]) {
      const int ja = m.joint[a];
      const double h = k.F[i].dot(k.S[a]);
      const double hd = Bdot.col(ji).dot(k.S[a]) + k.F[i].dot(Sdot[a]);
      Hmm(ji, ja) = h;
      Hmm(ja, ji) = h;
      Hmm_dot(ji, ja) = hd;
      Hmm_dot(ja, ji) = hd;
    }
    // P(i, k) = dp_i/dq_k - (G^T g_k)_i; zero between bodies on different branches.
    for (int kb = 1; kb <= n; ++kb) {
      if (m.in_lineage(kb, i)) P(ji, m.joint[kb]) = -k.F[i].dot(motion_cross(k.S[kb], v[kb]));
      else if (m.in_lineage(i, kb)) P(ji, m.joint[kb]) = k.S[i].dot(g[kb]);
    }
  }
  for (int b = 1; b <= n; ++b) P.col(m.joint[b]).noalias() -= G.transpose() * g[b];

  // Coefficient by coefficient (lazyProduct), as Eigen does by itself for
  // these products below 7 joints: its blocked kernel, which it takes from 7
  // joints on, costs more than the products themselves at these sizes.
  M = Hmm;
  M.noalias() -= B.transpose().lazyProduct(G);
  typename Dims<N>::MatN Mdot = Hmm_dot;
  Mdot.noalias() -= Bdot.transpose().lazyProduct(G);
  Mdot.noalias() -= G.transpose().lazyProduct(Bdot);
  const typename SD::Mat6N AG = Ic_dot[0].lazyProduct(G);
  Mdot.noalias() += G.transpose().lazyProduct(AG);
  C = 0.5 * (Mdot + P - P.transpose());
}

// The total momentum (angular about the base origin; linear) in base axes,
// after spatial_kinematics.
template <int N, class VecLike>
inline Vec6 spatial_momentum(const SpatialModel<N>& m, const SpatialKinematics<N>& k, const Vec6& nu_b,
                             const VecLike& qd) {
  Vec6 h = k.Ic[0] * nu_b;
  for (int b = 1; b <= m.joints(); ++b) h += k.F[b] * qd[m.joint[b]];
  return h;
}

}  // namespace ftclab
