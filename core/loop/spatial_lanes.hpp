// The spatial free-floating robot written once on the lane type T: double for
// a lone run, a SIMD batch for lanes (lane_ops.hpp). Same equations as
// core/dynamics/spatial_dynamics.hpp (see there and docs/model.md, "Spatial
// robots in lanes"), on fixed-maximum arrays with the joint count n at run
// time, every sum in a fixed left-to-right order and no branch on a lane's
// values, so that a lane and a lone run give the same bits. Branches on the
// tree (parents, lineage) are shared by every lane of a batch: one URDF.
//
// No unary minus: xsimd negates an AVX-512 batch as 0 - x and an AVX2 one by
// flipping the sign bit, which differ on a zero; every negation here is a
// subtraction from 0, the same bits on every target.
//
// Spatial inertias are kept as their 10 parameters in base axes at the base
// origin, (m, h = m c, I_o) with I_o the rotational inertia about the origin:
//   I (omega; v) = (I_o omega + h x v; m v - h x omega),
// a sum of bodies is the sum of the parameters, and a body moving with twist
// (omega; u) changes them at the rates (Featherstone's crf(w) I - I crm(w))
//   hdot = m u + omega x h,
//   I_o dot = [omega]x I_o - I_o [omega]x + 2 (h.u) 1 - u h^T - h u^T.
#pragma once

#include <cmath>
#include <limits>

#include "core/simd/lane_ops.hpp"
#include "core/loop/spatial_lane_block.hpp"

namespace ftclab::lanes {

constexpr int kSpB = kSpatialMaxBodies;
constexpr int kSpV = kSpatialMaxVel;

// Symmetric 3 x 3 stored as xx yy zz xy xz yz.
constexpr int kSym[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};

// A spatial inertia (or its rate) by its 10 parameters, base axes, base origin.
template <class T>
struct Inertia {
  T m, h[3], I[6];
};

template <class T>
struct SpatialInertials {
  T mass[kSpB], com[kSpB][3], inertia[kSpB][6];  // as SpatialInertialRows, one lane type
};

// Everything one evaluation at joint angles q computes, reused by every term.
template <class T>
struct SpatialKin {
  T R[kSpB][9];  // body axes in base axes, row-major
  T p[kSpB][3];  // body origin in the base frame
  T S[kSpB][6];  // motion axis (a; p x a)
  T F[kSpB][6];  // Ic S
  Inertia<T> I[kSpB], Ic[kSpB];  // body and composite inertias
};

template <class T>
FTCLAB_LANE_INLINE void cross3(const T* a, const T* b, T* r) {
  const T r0 = a[1] * b[2] - a[2] * b[1];
  const T r1 = a[2] * b[0] - a[0] * b[2];
  const T r2 = a[0] * b[1] - a[1] * b[0];
  r[0] = r0;
  r[1] = r1;
  r[2] = r2;
}

template <class T>
FTCLAB_LANE_INLINE T dot3(const T* a, const T* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

template <class T>
FTCLAB_LANE_INLINE T dot6(const T* a, const T* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5];
}

// v x m for motion vectors.
template <class T>
FTCLAB_LANE_INLINE void motion_cross(const T* v, const T* m, T* r) {
  T a[3], b[3], c[3];
  cross3(v, m, a);
  cross3(v, m + 3, b);
  cross3(v + 3, m, c);
  for (int i = 0; i < 3; ++i) {
    r[i] = a[i];
    r[3 + i] = b[i] + c[i];
  }
}

// v x* f for a force vector f.
template <class T>
FTCLAB_LANE_INLINE void force_cross(const T* v, const T* f, T* r) {
  T a[3], b[3], c[3];
  cross3(v, f, a);
  cross3(v + 3, f + 3, b);
  cross3(v, f + 3, c);
  for (int i = 0; i < 3; ++i) {
    r[i] = a[i] + b[i];
    r[3 + i] = c[i];
  }
}

// f = I v. Rate: the mass term left out (a rate of inertia has mdot = 0).
template <class T, bool Rate = false>
FTCLAB_LANE_INLINE void apply(const Inertia<T>& J, const T* v, T* f) {
  T hv[3], hw[3];
  cross3(J.h, v + 3, hv);
  cross3(J.h, v, hw);
  for (int i = 0; i < 3; ++i) {
    f[i] = J.I[kSym[i][0]] * v[0] + J.I[kSym[i][1]] * v[1] + J.I[kSym[i][2]] * v[2] + hv[i];
    if constexpr (Rate) f[3 + i] = T(0.0) - hw[i];
    else f[3 + i] = J.m * v[3 + i] - hw[i];
  }
}

template <class T>
FTCLAB_LANE_INLINE void add_to(Inertia<T>& a, const Inertia<T>& b) {
  a.m = a.m + b.m;
  for (int i = 0; i < 3; ++i) a.h[i] = a.h[i] + b.h[i];
  for (int i = 0; i < 6; ++i) a.I[i] = a.I[i] + b.I[i];
}

// The rate of J's parameters as its body moves with twist w = (omega; u).
template <class T>
FTCLAB_LANE_INLINE void inertia_rate(const Inertia<T>& J, const T* w, Inertia<T>& r) {
  const T* om = w;
  const T* u = w + 3;
  T oh[3];
  cross3(om, J.h, oh);
  r.m = T(0.0);
  for (int i = 0; i < 3; ++i) r.h[i] = J.m * u[i] + oh[i];
  // K = [omega]x I_o column by column; [omega]x I_o - I_o [omega]x = K + K^T.
  T K[3][3];
  for (int j = 0; j < 3; ++j) {
    const T col[3] = {J.I[kSym[0][j]], J.I[kSym[1][j]], J.I[kSym[2][j]]};
    T k[3];
    cross3(om, col, k);
    for (int i = 0; i < 3; ++i) K[i][j] = k[i];
  }
  const T hu2 = T(2.0) * dot3(J.h, u);
  for (int i = 0; i < 3; ++i) r.I[i] = (K[i][i] + K[i][i] + hu2) - (u[i] * J.h[i] + J.h[i] * u[i]);
  constexpr int kOff[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int e = 0; e < 3; ++e) {
    const int i = kOff[e][0], j = kOff[e][1];
    r.I[3 + e] = (K[i][j] + K[j][i]) - (u[i] * J.h[j] + J.h[i] * u[j]);
  }
}

// A body of mass m, mass centre c and rotational inertia Ib about c (all in
// base axes) as its parameters at the base origin: I_o = Ib + m (|c|^2 1 - c c^T).
template <class T>
FTCLAB_LANE_INLINE void body_inertia(const T& m, const T* c, const T* Ib, Inertia<T>& J) {
  J.m = m;
  for (int i = 0; i < 3; ++i) J.h[i] = m * c[i];
  const T c2 = dot3(c, c);
  for (int i = 0; i < 3; ++i) J.I[i] = Ib[i] + m * (c2 - c[i] * c[i]);
  J.I[3] = Ib[3] - m * (c[0] * c[1]);
  J.I[4] = Ib[4] - m * (c[0] * c[2]);
  J.I[5] = Ib[5] - m * (c[1] * c[2]);
}

// 3 x 3 row-major products: A B (T by T, or T by the tree's doubles).
template <class T, class U>
FTCLAB_LANE_INLINE void mul33(const T* A, const U* B, T* out) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

template <class T, class U>
FTCLAB_LANE_INLINE void mul3(const T* A, const U* x, T* out) {
  for (int i = 0; i < 3; ++i) out[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}

// Poses, motion axes, body and composite inertias at joint angles q (joint order).
template <class T>
FTCLAB_LANE_INLINE void spatial_kinematics(const SpatialTree& tree, const SpatialInertials<T>& in, const T* q,
                                           SpatialKin<T>& k) {
  const int n = tree.n;
  for (int i = 0; i < 9; ++i) k.R[0][i] = T(i % 4 == 0 ? 1.0 : 0.0);
  for (int i = 0; i < 3; ++i) k.p[0][i] = T(0.0);
  body_inertia(in.mass[0], in.com[0], in.inertia[0], k.I[0]);
  for (int b = 1; b <= n; ++b) {
    const int l = tree.parent[b];
    T s, c;
    sincos(q[tree.joint[b]], s, c);
    const T one_minus_c = T(1.0) - c;
    T E[9];  // the joint's rotation
    for (int i = 0; i < 9; ++i)
      E[i] = T(i % 4 == 0 ? 1.0 : 0.0) + s * T(tree.axis_cross[b][i]) + one_minus_c * T(tree.axis_cross2[b][i]);
    T to_joint[9], t[3];
    mul33(k.R[l], tree.rotation[b], to_joint);
    mul33(to_joint, E, k.R[b]);
    mul3(k.R[l], tree.translation[b], t);
    for (int i = 0; i < 3; ++i) k.p[b][i] = k.p[l][i] + t[i];
    T* S = k.S[b];
    mul3(to_joint, tree.axis[b], S);
    cross3(k.p[b], S, S + 3);
    // The body's inertia in base axes, R Ib R^T, and its mass centre.
    const T* R = k.R[b];
    const T* Ib = in.inertia[b];
    T RI[9];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        RI[3 * i + j] = R[3 * i] * Ib[kSym[0][j]] + R[3 * i + 1] * Ib[kSym[1][j]] + R[3 * i + 2] * Ib[kSym[2][j]];
    T Iw[6];
    constexpr int kRow[6] = {0, 1, 2, 0, 0, 1}, kCol[6] = {0, 1, 2, 1, 2, 2};
    for (int e = 0; e < 6; ++e) {
      const int i = kRow[e], j = kCol[e];
      Iw[e] = RI[3 * i] * R[3 * j] + RI[3 * i + 1] * R[3 * j + 1] + RI[3 * i + 2] * R[3 * j + 2];
    }
    T rc[3], cw[3];
    mul3(R, in.com[b], rc);
    for (int i = 0; i < 3; ++i) cw[i] = k.p[b][i] + rc[i];
    body_inertia(in.mass[b], cw, Iw, k.I[b]);
  }
  for (int b = 0; b <= n; ++b) k.Ic[b] = k.I[b];
  for (int b = n; b >= 1; --b) add_to(k.Ic[tree.parent[b]], k.Ic[b]);
  for (int b = 1; b <= n; ++b) apply(k.Ic[b], k.S[b], k.F[b]);
}

// The 6 x 6 matrix of J, row-major: [I_o [h]x; [h]x^T m 1].
template <class T>
FTCLAB_LANE_INLINE void inertia_matrix(const Inertia<T>& J, T* A) {
  const T z = T(0.0);
  const T* h = J.h;
  const T top[3][3] = {{z, z - h[2], h[1]}, {h[2], z, z - h[0]}, {z - h[1], h[0], z}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      A[6 * i + j] = J.I[kSym[i][j]];
      A[6 * i + 3 + j] = top[i][j];
      A[6 * (3 + j) + i] = top[i][j];
      A[6 * (3 + i) + 3 + j] = i == j ? J.m : z;
    }
}

// In place: the lower triangle of the n x n row-major A (stride n) becomes L
// of A = L L^T, inv_diag the reciprocals of L's diagonal. A pivot that is not
// positive (a degenerate plant) is NaN: every solve with L is then NaN, as
// the Eigen path's accelerations are, and the run ends as diverged.
template <class T>
FTCLAB_LANE_INLINE void cholesky(T* A, int n, T* inv_diag) {
  for (int j = 0; j < n; ++j) {
    T* row_j = A + j * n;
    T d = row_j[j];
    for (int k = 0; k < j; ++k) d = d - row_j[k] * row_j[k];
    d = select(d > T(0.0), d, T(std::numeric_limits<double>::quiet_NaN()));
    using std::sqrt;
    const T ljj = sqrt(d);
    row_j[j] = ljj;
    inv_diag[j] = T(1.0) / ljj;
    for (int i = j + 1; i < n; ++i) {
      T* row_i = A + i * n;
      T s = row_i[j];
      for (int k = 0; k < j; ++k) s = s - row_i[k] * row_j[k];
      row_i[j] = s * inv_diag[j];
    }
  }
}

// x = (L L^T)^-1 b after cholesky(); x may be b.
template <class T>
FTCLAB_LANE_INLINE void cholesky_solve(const T* L, const T* inv_diag, int n, const T* b, T* x) {
  for (int i = 0; i < n; ++i) {
    T s = b[i];
    for (int k = 0; k < i; ++k) s = s - L[i * n + k] * x[k];
    x[i] = s * inv_diag[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    T s = x[i];
    for (int k = i + 1; k < n; ++k) s = s - L[k * n + i] * x[k];
    x[i] = s * inv_diag[i];
  }
}

// The base's composite inertia A = Ic_0, factored: what the base-row solves share.
template <class T>
struct BaseFactor {
  T L[36], inv_diag[6];
  FTCLAB_LANE_INLINE explicit BaseFactor(const Inertia<T>& Ic0) {
    inertia_matrix(Ic0, L);
    cholesky(L, 6, inv_diag);
  }
  FTCLAB_LANE_INLINE void solve(const T* b, T* x) const { cholesky_solve(L, inv_diag, 6, b, x); }
};

// The base twist that makes the total momentum zero for joint rates qd.
template <class T>
FTCLAB_LANE_INLINE void zero_momentum_twist(const SpatialTree& tree, const SpatialKin<T>& k, const T* qd, T* nu_b) {
  T minus_h[6];  // minus the joints' momentum
  for (int i = 0; i < 6; ++i) minus_h[i] = T(0.0);
  for (int b = 1; b <= tree.n; ++b)
    for (int i = 0; i < 6; ++i) minus_h[i] = minus_h[i] - k.F[b][i] * qd[tree.joint[b]];
  const BaseFactor<T> A(k.Ic[0]);
  A.solve(minus_h, nu_b);
}

// The total momentum (angular about the base origin; linear) in base axes.
template <class T>
FTCLAB_LANE_INLINE void spatial_momentum(const SpatialTree& tree, const SpatialKin<T>& k, const T* nu_b, const T* qd,
                                         T* h) {
  apply(k.Ic[0], nu_b, h);
  for (int b = 1; b <= tree.n; ++b)
    for (int i = 0; i < 6; ++i) h[i] = h[i] + k.F[b][i] * qd[tree.joint[b]];
}

// The lower triangle of the mass matrix H (6 + n, row-major, stride 6 + n):
// [A B; B^T H_mm], A = Ic_0, B's column of joint j(b) F_b, H_mm(i, a) = F_i . S_a
// for a the body of i or an ancestor, zero across branches.
template <class T>
FTCLAB_LANE_INLINE void spatial_mass_matrix(const SpatialTree& tree, const SpatialKin<T>& k, T* H) {
  const int n = tree.n, nv = 6 + n;
  T A[36];
  inertia_matrix(k.Ic[0], A);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j <= i; ++j) H[i * nv + j] = A[6 * i + j];
  for (int i = 6; i < nv; ++i)
    for (int j = 6; j <= i; ++j) H[i * nv + j] = T(0.0);
  for (int b = 1; b <= n; ++b) {
    const int i = 6 + tree.joint[b];
    for (int c = 0; c < 6; ++c) H[i * nv + c] = k.F[b][c];
    for (int a = b; a > 0; a = tree.parent[a]) {
      const int j = 6 + tree.joint[a];
      H[(i > j ? i : j) * nv + (i > j ? j : i)] = dot6(k.F[b], k.S[a]);
    }
  }
}

// c(q, nu): the generalised forces that hold nudot = 0, by recursive
// Newton-Euler in the base frame taken as inertial at this instant.
template <class T>
FTCLAB_LANE_INLINE void spatial_bias(const SpatialTree& tree, const SpatialKin<T>& k, const T* nu_b, const T* qd,
                                     T* c) {
  const int n = tree.n;
  T v[kSpB][6], a[kSpB][6], f[kSpB][6];
  T Iv[6];
  for (int i = 0; i < 6; ++i) {
    v[0][i] = nu_b[i];
    a[0][i] = T(0.0);
  }
  apply(k.I[0], v[0], Iv);
  force_cross(v[0], Iv, f[0]);
  for (int b = 1; b <= n; ++b) {
    const int l = tree.parent[b];
    const T rate = qd[tree.joint[b]];
    T u[6], vu[6], Ia[6], fv[6];
    for (int i = 0; i < 6; ++i) {
      u[i] = k.S[b][i] * rate;
      v[b][i] = v[l][i] + u[i];
    }
    motion_cross(v[b], u, vu);
    for (int i = 0; i < 6; ++i) a[b][i] = a[l][i] + vu[i];
    apply(k.I[b], a[b], Ia);
    apply(k.I[b], v[b], Iv);
    force_cross(v[b], Iv, fv);
    for (int i = 0; i < 6; ++i) f[b][i] = Ia[i] + fv[i];
  }
  for (int b = n; b >= 1; --b) {
    c[6 + tree.joint[b]] = dot6(k.S[b], f[b]);
    const int l = tree.parent[b];
    for (int i = 0; i < 6; ++i) f[l][i] = f[l][i] + f[b][i];
  }
  for (int i = 0; i < 6; ++i) c[i] = f[0][i];
}

// Scratch of the forward dynamics: H and its factor, the right-hand side.
template <class T>
struct SpatialSolveScratch {
  T H[kSpV * kSpV], inv_diag[kSpV], rhs[kSpV];
};

// nudot = H^-1 ((0; tau) - c) at (nu_b, qd) after spatial_kinematics.
template <class T>
FTCLAB_LANE_INLINE void spatial_accelerations(const SpatialTree& tree, const SpatialKin<T>& k, const T* nu_b,
                                              const T* qd, const T* tau, SpatialSolveScratch<T>& ws, T* nudot) {
  const int n = tree.n, nv = 6 + n;
  spatial_mass_matrix(tree, k, ws.H);
  spatial_bias(tree, k, nu_b, qd, ws.rhs);
  for (int i = 0; i < 6; ++i) ws.rhs[i] = T(0.0) - ws.rhs[i];
  for (int j = 0; j < n; ++j) ws.rhs[6 + j] = tau[j] - ws.rhs[6 + j];
  cholesky(ws.H, nv, ws.inv_diag);
  cholesky_solve(ws.H, ws.inv_diag, nv, ws.rhs, nudot);
}

// The reduced joint dynamics at zero momentum, after spatial_kinematics at q:
// M = H_mm - B^T A^-1 B (column-major, M[i + j n]) and its Christoffel matrix
// C = 1/2 (Mdot + P - P^T), exactly as spatial_reduced_model in
// spatial_dynamics.hpp (docs/model.md derives Mdot and P).
template <class T>
FTCLAB_LANE_INLINE void spatial_reduced_model(const SpatialTree& tree, const SpatialKin<T>& k, const T* qd, T* M,
                                              T* C) {
  const int n = tree.n;
  const BaseFactor<T> A(k.Ic[0]);
  T G[kSpB][6];  // A^-1 B by body
  for (int b = 1; b <= n; ++b) A.solve(k.F[b], G[b]);
  // Body twists at zero momentum (v) and those of the joints alone (w: the
  // base held still, which is how Mdot moves the bodies).
  T v[kSpB][6], w[kSpB][6], Sdot[kSpB][6], hc[kSpB][6], Sv[kSpB][6], g[kSpB][6], Bdot[kSpB][6];
  Inertia<T> Icd[kSpB];
  for (int i = 0; i < 6; ++i) v[0][i] = T(0.0);
  for (int b = 1; b <= n; ++b)
    for (int i = 0; i < 6; ++i) v[0][i] = v[0][i] - G[b][i] * qd[tree.joint[b]];
  for (int i = 0; i < 6; ++i) w[0][i] = T(0.0);
  Icd[0].m = T(0.0);
  for (int i = 0; i < 3; ++i) Icd[0].h[i] = T(0.0);
  for (int i = 0; i < 6; ++i) Icd[0].I[i] = T(0.0);
  apply(k.I[0], v[0], hc[0]);
  for (int b = 1; b <= n; ++b) {
    const int l = tree.parent[b];
    const T rate = qd[tree.joint[b]];
    for (int i = 0; i < 6; ++i) {
      const T u = k.S[b][i] * rate;
      v[b][i] = v[l][i] + u;
      w[b][i] = w[l][i] + u;
    }
    motion_cross(w[b], k.S[b], Sdot[b]);
    apply(k.I[b], v[b], hc[b]);
    inertia_rate(k.I[b], w[b], Icd[b]);
  }
  for (int b = n; b >= 1; --b) {
    const int l = tree.parent[b];
    for (int i = 0; i < 6; ++i) hc[l][i] = hc[l][i] + hc[b][i];
    add_to(Icd[l], Icd[b]);
  }
  for (int b = 1; b <= n; ++b) {
    // dp_b/dq_b (the base row of the momentum's derivative) and Bdot.
    T fc[6], ISv[6], IdS[6], ISd[6];
    motion_cross(k.S[b], v[b], Sv[b]);
    force_cross(k.S[b], hc[b], fc);
    apply(k.Ic[b], Sv[b], ISv);
    apply<T, true>(Icd[b], k.S[b], IdS);
    apply(k.Ic[b], Sdot[b], ISd);
    for (int i = 0; i < 6; ++i) {
      g[b][i] = fc[i] - ISv[i];
      Bdot[b][i] = IdS[i] + ISd[i];
    }
  }
  T AG[kSpB][6];  // Adot G
  for (int b = 1; b <= n; ++b) apply<T, true>(Icd[0], G[b], AG[b]);
  // Mdot + P - P^T, P(i, k) = dp_i/dq_k - G_i . g_k with dp_i/dq_k
  // -F_i . (S_k x v_k) for k = i or an ancestor of i, S_i . g_k for i an
  // ancestor of k, zero across branches.
  auto P = [&](int i, int kb) {
    T p = T(0.0);
    if (tree.in_lineage(kb, i)) p = T(0.0) - dot6(k.F[i], Sv[kb]);
    else if (tree.in_lineage(i, kb)) p = dot6(k.S[i], g[kb]);
    return p - dot6(G[i], g[kb]);
  };
  for (int i = 1; i <= n; ++i) {
    const int ji = tree.joint[i];
    for (int a = 1; a <= i; ++a) {
      const int ja = tree.joint[a];
      // H_mm and its rate: nonzero for a = i or an ancestor of i (a <= i: parents come first).
      T h = T(0.0), hd = T(0.0);
      if (tree.in_lineage(a, i)) {
        h = dot6(k.F[i], k.S[a]);
        hd = dot6(Bdot[i], k.S[a]) + dot6(k.F[i], Sdot[a]);
      }
      const T m = h - dot6(k.F[i], G[a]);
      const T md = ((hd - dot6(Bdot[i], G[a])) - dot6(G[i], Bdot[a])) + dot6(G[i], AG[a]);
      const T pia = P(i, a), pai = P(a, i);
      M[ji + ja * n] = m;
      M[ja + ji * n] = m;
      C[ji + ja * n] = T(0.5) * (md + (pia - pai));
      C[ja + ji * n] = T(0.5) * (md + (pai - pia));
    }
  }
}

// The position rate (rdot, Qdot, qdot): rdot = R(Q) v_b, Qdot = 1/2 Q (0, omega_b).
template <class T>
FTCLAB_LANE_INLINE void spatial_position_rate(int n, const T* x, const T* v, T* rate) {
  constexpr int kq = SpatialLaneBlock::kQuat;
  using std::sqrt;
  const T qw0 = x[kq], qx0 = x[kq + 1], qy0 = x[kq + 2], qz0 = x[kq + 3];
  // R of the normalised quaternion, as Eigen's toRotationMatrix writes it.
  const T inv = T(1.0) / sqrt(qw0 * qw0 + qx0 * qx0 + qy0 * qy0 + qz0 * qz0);
  const T qw = qw0 * inv, qx = qx0 * inv, qy = qy0 * inv, qz = qz0 * inv;
  const T tx = T(2.0) * qx, ty = T(2.0) * qy, tz = T(2.0) * qz;
  const T twx = tx * qw, twy = ty * qw, twz = tz * qw;
  const T txx = tx * qx, txy = ty * qx, txz = tz * qx;
  const T tyy = ty * qy, tyz = tz * qy, tzz = tz * qz;
  const T R[9] = {T(1.0) - (tyy + tzz), txy - twz, txz + twy,
                  txy + twz, T(1.0) - (txx + tzz), tyz - twx,
                  txz - twy, tyz + twx, T(1.0) - (txx + tyy)};
  mul3(R, v + 3, rate);
  const T* w = v;
  const T qv[3] = {qx0, qy0, qz0};
  T qxw[3];
  cross3(qv, w, qxw);
  rate[kq] = T(-0.5) * dot3(qv, w);
  for (int i = 0; i < 3; ++i) rate[kq + 1 + i] = T(0.5) * (qw0 * w[i] + qxw[i]);
  for (int j = 0; j < n; ++j) rate[SpatialLaneBlock::kJoints + j] = v[6 + j];
}

// RK4 keeps |Q| = 1 only to its order: renormalised after each step.
template <class T>
FTCLAB_LANE_INLINE void spatial_normalize(T* x) {
  constexpr int kq = SpatialLaneBlock::kQuat;
  using std::sqrt;
  const T z = x[kq] * x[kq] + x[kq + 1] * x[kq + 1] + x[kq + 2] * x[kq + 2] + x[kq + 3] * x[kq + 3];
  const T s = sqrt(z);
  for (int i = 0; i < 4; ++i) x[kq + i] = select(z > T(0.0), x[kq + i] / s, x[kq + i]);
}

}  // namespace ftclab::lanes
