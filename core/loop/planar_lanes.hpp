// The planar closed loop of one RK4 step, written once on the lane type T:
// double for a lone run, a SIMD batch for lanes (core/simd/lane_ops.hpp), and once on
// the link count: N = 1, 2, 3 fixed (loops unroll, M inverted in closed form)
// or N = kRuntimeLinks, n <= kMaxLinks links at run time in arrays of the
// maximum size (M by Cholesky). The equations are those of docs/model.md
// ("Dynamics"); every sum runs in a fixed left-to-right order so that a lane
// and a lone run give the same bits.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "core/loop/lane_block.hpp"
#include "core/loop/lane_loop_parts.hpp"
#include "core/simd/lane_ops.hpp"
#include "core/loop/rk4.hpp"

namespace ftclab::lanes {

// Links of a kernel: N when fixed (a compile-time constant), else n.
template <int N>
FTCLAB_LANE_INLINE int links(int n) {
  if constexpr (N > 0) return N;
  else return n;
}

// Fixed-size copy of a RobotModel (core/model/robot_model.hpp): the body
// coupling masses G and inertias J of the base and every link.
template <class T, int N>
struct Model {
  static constexpr int MaxQ = kLawMaxN<N> + 1;
  int n = N > 0 ? N : 0;
  T G[MaxQ][MaxQ];
  T J[MaxQ];
};

template <class T, int N>
struct Trig {
  static constexpr int MaxQ = kLawMaxN<N> + 1;
  T c[MaxQ], s[MaxQ];  // of psi_k = phi_k - phi_0
};

template <class T, int N>
struct Dyn {
  static constexpr int MaxN = kLawMaxN<N>;
  T D[MaxN + 1][MaxN + 1];  // inertia matrix
  T inv_d11;                // 1 / D(0, 0)
  T M[MaxN * MaxN];         // reduced inertia, column-major: M(i, j) = M[i + j n]
};

// cos and sin of psi_k = phi_k - phi_0, the absolute angles relative to the
// base: only differences phi_k - phi_l enter the dynamics, so D and h are
// exactly independent of theta0, and psi_0 = 0 costs no trigonometry.
template <class T, int N>
FTCLAB_LANE_INLINE void body_trig(const T* q, Trig<T, N>& t, int n) {
  const int links_n = links<N>(n);
  t.c[0] = T(1.0);
  t.s[0] = T(0.0);
  T psi = T(0.0);
  for (int k = 1; k <= links_n; ++k) {
    psi = psi + q[k];
    sincos(psi, t.s[k], t.c[k]);
  }
}

template <class T, int N>
inline T sin_diff(const Trig<T, N>& t, int k, int l) {
  return t.s[k] * t.c[l] - t.c[k] * t.s[l];
}

// X <- S^T X S for S lower-triangular ones, on the leading q x q block:
// (S^T X S)_ab = sum_{k>=a, l>=b} X_kl.
template <class T, int MaxQ>
inline void congruence_by_s(T (&X)[MaxQ][MaxQ], int q) {
  for (int k = q - 2; k >= 0; --k)
    for (int j = 0; j < q; ++j) X[k][j] = X[k][j] + X[k + 1][j];
  for (int l = q - 2; l >= 0; --l)
    for (int i = 0; i < q; ++i) X[i][l] = X[i][l] + X[i][l + 1];
}

// D(q) = S^T A S, A_kl = G_kl cos(phi_k - phi_l) + delta_kl J_k, and the
// reduced inertia M = D22 - D21 D12 / D11 of the joints at zero angular momentum.
template <class T, int N>
FTCLAB_LANE_INLINE void inertia(const Model<T, N>& m, const Trig<T, N>& t, Dyn<T, N>& d) {
  const int n = links<N>(m.n);
  const int q = n + 1;
  for (int k = 0; k < q; ++k) {
    d.D[k][k] = m.G[k][k] + m.J[k];
    for (int l = k + 1; l < q; ++l) {
      const T a = m.G[k][l] * (t.c[k] * t.c[l] + t.s[k] * t.s[l]);
      d.D[k][l] = a;
      d.D[l][k] = a;
    }
  }
  congruence_by_s(d.D, q);
  // Divisions cost several multiplications each: every quotient by D(0, 0)
  // below is a product with its reciprocal.
  d.inv_d11 = T(1.0) / d.D[0][0];
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) d.M[i + j * n] = d.D[i + 1][j + 1] - d.D[i + 1][0] * d.D[0][j + 1] * d.inv_d11;
}

// h = S^T b, b_k = sum_l G_kl sin(phi_k - phi_l) phidot_l^2: the Coriolis and
// centrifugal vector of the full equations.
template <class T, int N>
FTCLAB_LANE_INLINE void bias(const Model<T, N>& m, const Trig<T, N>& t, const T* dq, T* h) {
  const int q = links<N>(m.n) + 1;
  T w2[Model<T, N>::MaxQ];
  T w = T(0.0);
  for (int k = 0; k < q; ++k) {
    w = w + dq[k];
    w2[k] = w * w;
  }
  for (int k = 0; k < q; ++k) {
    T b = T(0.0);
    for (int l = 0; l < q; ++l) {
      if (l == k) continue;
      b = b + m.G[k][l] * sin_diff(t, k, l) * w2[l];
    }
    h[k] = b;
  }
  for (int k = q - 2; k >= 0; --k) h[k] = h[k] + h[k + 1];
}

// Christoffel matrix of M with respect to the joints (column-major):
//   C = 1/2 (Mdot + P - P^T),  Mdot = sum_j dM/dq_j qdot_j,  P(:, j) = dM/dq_j qdot_r,
// so that Mdot - 2C = P^T - P is skew. dM/dq_j follows from dD/dq_j through
// the Schur complement (dM = dD22 - dD21 r^T - r dD12 + r r^T dD11, r = D21 / D11);
// only phi_m, m >= j, depend on q_j, so dA_kl/dq_j = G_kl sin(phi_k - phi_l)
// ([l >= j] - [k >= j]). One dM/dq_j at a time: the tensor would not fit a
// stack frame at kMaxLinks.
template <class T, int N>
FTCLAB_LANE_INLINE void christoffel(const Model<T, N>& m, const Trig<T, N>& t, const Dyn<T, N>& d, const T* dqr, T* C) {
  constexpr int MaxN = kLawMaxN<N>, MaxQ = MaxN + 1;
  const int n = links<N>(m.n);
  const int q = n + 1;
  T r[MaxN];
  for (int i = 0; i < n; ++i) r[i] = d.D[i + 1][0] * d.inv_d11;
  T acc[MaxN][MaxN], P[MaxN][MaxN];
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) acc[i][k] = T(0.0);
  for (int j = 0; j < n; ++j) {
    T dD[MaxQ][MaxQ];
    for (int k = 0; k < q; ++k) {
      dD[k][k] = T(0.0);
      for (int l = k + 1; l < q; ++l) {
        const double mask = static_cast<double>(l >= j + 1) - static_cast<double>(k >= j + 1);
        const T a = T(mask) * m.G[k][l] * sin_diff(t, k, l);
        dD[k][l] = a;
        dD[l][k] = a;
      }
    }
    congruence_by_s(dD, q);
    T dM[MaxN][MaxN];  // dM/dq_j (row, column)
    for (int i = 0; i < n; ++i)
      for (int k = i; k < n; ++k) {
        const T v = dD[i + 1][k + 1] - dD[i + 1][0] * r[k] - r[i] * dD[0][k + 1] + r[i] * r[k] * dD[0][0];
        dM[i][k] = v;
        dM[k][i] = v;
      }
    const T half_rate = T(0.5) * dqr[j];
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) acc[i][k] = acc[i][k] + half_rate * dM[i][k];
    for (int i = 0; i < n; ++i) {
      T p = dM[i][0] * dqr[0];
      for (int l = 1; l < n; ++l) p = p + dM[i][l] * dqr[l];
      P[i][j] = p;
    }
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i) C[i + k * n] = acc[i][k] + T(0.5) * (P[i][k] - P[k][i]);
}

// M a = rhs for the symmetric positive definite M (column-major, n x n) by
// Cholesky, M = L L^T, row by row, then forward and back substitution.
template <class T, int N>
FTCLAB_LANE_INLINE void cholesky_solve(const T* M, int n, const T* rhs, T* a) {
  using std::sqrt;
  constexpr int MaxN = kLawMaxN<N>;
  T L[MaxN][MaxN], inv_diag[MaxN], y[MaxN];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      T s = M[i + j * n];
      for (int k = 0; k < j; ++k) s = s - L[i][k] * L[j][k];
      if (j < i) {
        L[i][j] = s * inv_diag[j];
      } else {
        L[i][i] = sqrt(s);
        inv_diag[i] = T(1.0) / L[i][i];
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    T s = rhs[i];
    for (int k = 0; k < i; ++k) s = s - L[i][k] * y[k];
    y[i] = s * inv_diag[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    T s = y[i];
    for (int k = i + 1; k < n; ++k) s = s - L[k][i] * a[k];
    a[i] = s * inv_diag[i];
  }
}

// D qdd + h = (0, f) by block elimination on the unactuated base row:
// M qdd_r = f - c*, c* = h_r - D21 h_0 / D11, qdd_0 = -(D12 qdd_r + h_0) / D11,
// with M's inverse in closed form (cofactors over the determinant's
// reciprocal) for 1 to 3 links and by Cholesky beyond.
template <class T, int N>
FTCLAB_LANE_INLINE void solve(const Dyn<T, N>& d, int links_n, const T* h, const T* f, T* ddq) {
  const int n = links<N>(links_n);
  const T r0 = h[0] * d.inv_d11;
  T rhs[kLawMaxN<N>];
  for (int i = 0; i < n; ++i) rhs[i] = f[i] - (h[i + 1] - d.D[i + 1][0] * r0);
  const T* M = d.M;
  [[maybe_unused]] auto m = [M](int i, int j) { return M[i + j * N]; };
  T* a = ddq + 1;
  if constexpr (N == 1) {
    a[0] = rhs[0] / m(0, 0);
  } else if constexpr (N == 2) {
    const T inv_det = T(1.0) / (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0));
    a[0] = (m(1, 1) * rhs[0] - m(0, 1) * rhs[1]) * inv_det;
    a[1] = (m(0, 0) * rhs[1] - m(1, 0) * rhs[0]) * inv_det;
  } else if constexpr (N == 3) {
    const T c00 = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
    const T c01 = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
    const T c02 = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
    const T inv_det = T(1.0) / (m(0, 0) * c00 + m(0, 1) * c01 + m(0, 2) * c02);
    const T c10 = m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2);
    const T c11 = m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0);
    const T c12 = m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1);
    const T c20 = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
    const T c21 = m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2);
    const T c22 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
    // inverse = adjugate / det, adjugate(i, j) = cofactor(j, i)
    a[0] = (c00 * rhs[0] + c10 * rhs[1] + c20 * rhs[2]) * inv_det;
    a[1] = (c01 * rhs[0] + c11 * rhs[1] + c21 * rhs[2]) * inv_det;
    a[2] = (c02 * rhs[0] + c12 * rhs[1] + c22 * rhs[2]) * inv_det;
  } else {
    static_assert(N == kRuntimeLinks, "fixed kernels run 1 to 3 links");
    cholesky_solve<T, N>(M, n, rhs, a);
  }
  T s = d.D[0][1] * a[0];
  for (int l = 1; l < n; ++l) s = s + d.D[0][l + 1] * a[l];
  ddq[0] = -(s + h[0]) * d.inv_d11;
}

// One lane chunk of a LaneBlock: loads its constants, steps, stores.
template <class T, int N, template <class, int> class LawT, int S>
class Chunk {
 public:
  using Law = LawT<T, N>;
  using Block = LaneBlock<N, S>;
  using Scalar = T;
  using L = Lanes<T>;
  static constexpr int MaxN = kLawMaxN<N>;
  static constexpr int MaxQ = MaxN + 1;

  struct State {
    T q[MaxQ], dq[MaxQ], x[S];
  };
  struct Rates {
    T dq[MaxQ], ddq[MaxQ], dx[S];
  };

  Chunk(const Block& b, int lane) : b_(b), lane_(lane), n_(links<N>(b.n)), states_(law_states(b)) {
    const int q = n() + 1;
    plant_.n = nominal_.n = n();
    for (int k = 0; k < q; ++k) {
      plant_.J[k] = ld(b.inertial.J[k]);
      nominal_.J[k] = ld(b.inertial.nominal_J[k]);
      for (int l = 0; l < q; ++l) {
        plant_.G[k][l] = ld(b.inertial.G[k][l]);
        nominal_.G[k][l] = ld(b.inertial.nominal_G[k][l]);
      }
    }
    for (int i = 0; i < n(); ++i) limit_[i] = ld(b.limit[i]);
    for (int k = 0; k < static_cast<int>(Law::kScalarGains.size()); ++k) gains_.scalar[k] = ld(b.gain[k]);
    for (int k = 0; k < static_cast<int>(Law::kJointGains.size()); ++k)
      for (int i = 0; i < n(); ++i) gains_.joint[k][i] = ld(b.joint_gain[k][i]);
    for (int i = 0; i < n(); ++i) {
      noise_d_[i] = ld(b.noise_disturbance[i]);
      noise_q_[i] = ld(b.noise_angle[i]);
      noise_dq_[i] = ld(b.noise_rate[i]);
    }
  }

  void load(State& s) const {
    for (int k = 0; k <= n(); ++k) {
      s.q[k] = ld(b_.q[k]);
      s.dq[k] = ld(b_.dq[k]);
    }
    for (int k = 0; k < states_; ++k) s.x[k] = ld(b_.x[k]);
  }
  void store(const State& s, Block& b) const {
    for (int k = 0; k <= n(); ++k) {
      st(s.q[k], b.q[k]);
      st(s.dq[k], b.dq[k]);
    }
    for (int k = 0; k < states_; ++k) st(s.x[k], b.x[k]);
  }

  // Controller output at the true state x with the signals of stage time `at`.
  FTCLAB_LANE_INLINE void control(int at, const State& x, T* tau, T* dx, Trig<T, N>& trig, Dyn<T, N>& dyn) const {
    const typename Block::Signals& sig = b_.sig[b_.slot[at]];
    const int n = this->n();
    T qr[MaxN], dqr[MaxN], qd[MaxN], dqd[MaxN], ddqd[MaxN];
    for (int i = 0; i < n; ++i) {
      qr[i] = x.q[i + 1] + noise_q_[i];
      dqr[i] = x.dq[i + 1] + noise_dq_[i];
      qd[i] = ld(sig.qd[i]);
      dqd[i] = ld(sig.dqd[i]);
      ddqd[i] = ld(sig.ddqd[i]);
    }
    T C[MaxN * MaxN];
    Trig<T, N> measured;
    const Trig<T, N>* model_trig = &trig;
    body_trig(x.q, trig, n);
    if (!b_.exact) {
      T mq[MaxQ];
      mq[0] = x.q[0];
      for (int i = 0; i < n; ++i) mq[i + 1] = qr[i];
      body_trig(mq, measured, n);
      model_trig = &measured;
    }
    Dyn<T, N> nominal_dyn;
    const Dyn<T, N>* model = &dyn;
    if (b_.shared) {
      inertia(plant_, trig, dyn);  // plant and nominal model coincide: serves both
    } else {
      inertia(nominal_, *model_trig, nominal_dyn);
      model = &nominal_dyn;
    }
    christoffel(b_.shared ? plant_ : nominal_, *model_trig, *model, dqr, C);
    LawInput<T, N> in;
    in.n = n;
    in.qr = qr;
    in.dqr = dqr;
    in.qd = qd;
    in.dqd = dqd;
    in.ddqd = ddqd;
    in.M = model->M;
    in.C = C;
    if constexpr (kCalledPerLane<LawT>) {
      call_lanes(*b_.call, lane_, states_, at, in, x.x, tau, dx);
    } else {
      Law::compute(gains_, in, x.x, tau, dx);
    }
  }

  // Stage derivatives at x with the signals of stage time `at`; held: the
  // torque held over the step (sampled-data), else the controller runs here
  // and its torque goes to tau_out if given.
  FTCLAB_LANE_INLINE void rates(int at, const State& x, const T* held, Rates& out, T* tau_out) const {
    const typename Block::Signals& sig = b_.sig[b_.slot[at]];
    const int n = this->n();
    T tau[MaxN];
    Trig<T, N> trig;
    Dyn<T, N> dyn;
    if (held == nullptr) {
      control(at, x, tau, out.dx, trig, dyn);
      if (tau_out)
        for (int i = 0; i < n; ++i) tau_out[i] = tau[i];
    } else {
      for (int i = 0; i < n; ++i) tau[i] = held[i];
      for (int k = 0; k < states_; ++k) out.dx[k] = T(0.0);
      body_trig(x.q, trig, n);
    }
    T f[MaxN];
    for (int i = 0; i < n; ++i)
      f[i] = actuated_torque(tau[i], limit_[i], ld(sig.rho[i]), ld(sig.bias[i]), ld(sig.disturbance[i]), noise_d_[i]);
    // The plant's trigonometry is in trig; its inertia matrix is in dyn when shared.
    if (held != nullptr || !b_.shared) inertia(plant_, trig, dyn);
    T h[MaxQ];
    bias(plant_, trig, x.dq, h);
    solve(dyn, n, h, f, out.ddq);
    for (int k = 0; k <= n; ++k) out.dq[k] = x.dq[k];
  }

  // The chunk over one step, as the RK4 stepper sees it (core/loop/rk4.hpp):
  // held, the torque held over the step (sampled-data), else the controller
  // is part of the state and its first stage's torque goes to tau1.
  struct Interval {
    using Scalar = T;
    using State = Chunk::State;
    using Rates = Chunk::Rates;
    const Chunk& chunk;
    const T* held;
    T* tau1;

    FTCLAB_LANE_INLINE void rates(Rk4Stage at, const State& x, Rates& k) const {
      chunk.rates(static_cast<int>(at), x, held, k, at == Rk4Stage::start ? tau1 : nullptr);
    }
    template <int... W, class... K>
    FTCLAB_LANE_INLINE void update(const State& x, const T& h, State& out, const K&... k) const {
      for (int i = 0; i <= chunk.n(); ++i) {
        out.q[i] = rk4_sum<W...>(x.q[i], h, k.dq[i]...);
        out.dq[i] = rk4_sum<W...>(x.dq[i], h, k.ddq[i]...);
      }
      if (held == nullptr)
        for (int i = 0; i < chunk.states_; ++i) out.x[i] = rk4_sum<W...>(x.x[i], h, k.dx[i]...);
    }
  };

  // What a chunk's step and control keep besides the chunk: on the stack for
  // the built-in laws, in the block's work area (heap) for a called law,
  // whose room for states (kMaxCalledLawStates) would not fit a stack frame.
  struct Work {
    State x;
    Rk4Scratch<Interval> rk;
    T dx[S];
  };

  // The chunk of lanes lane .. lane + width - 1 for the kernels of lane_loop_parts.hpp.
  static Chunk at(const Block& b, int lane, Work&) { return Chunk(b, lane); }

  // Sampled-data control: torque and state derivative at x with the signals of the step's start.
  void sampled_control(const State& x, T* tau, T* dx) const {
    Trig<T, N> trig;
    Dyn<T, N> dyn;
    control(0, x, tau, dx, trig, dyn);
  }

  // One RK4 step of x over the block's step length; tau1 receives the first
  // stage's torque (continuous control).
  void step(State& x, bool held_torque, T* tau1, Rk4Scratch<Interval>& scratch) const {
    T held[MaxN];
    if (held_torque)
      for (int i = 0; i < n(); ++i) held[i] = ld(b_.tau_held[i]);
    Interval interval{*this, held_torque ? held : nullptr, tau1};
    rk4_step(interval, x, ld(b_.h), scratch);
  }

  T ld(const double (&row)[kBatchLanes]) const { return L::load(row + lane_); }
  void st(const T& v, double (&row)[kBatchLanes]) const { L::store(v, row + lane_); }
  // Links: N when fixed, so that loops unroll.
  FTCLAB_LANE_INLINE int n() const { return links<N>(n_); }
  int states() const { return states_; }

 private:
  // The law's controller states: a compile-time constant for a built-in law
  // on fixed N, the block's count for a called law.
  static int law_states(const Block& b) {
    if constexpr (kCalledPerLane<LawT>) return b.states;
    else return Law::state_size(links<N>(b.n));
  }

  const Block& b_;
  int lane_;
  int n_;
  int states_;
  Model<T, N> plant_, nominal_;
  T limit_[MaxN];
  typename Law::Gains gains_;
  T noise_d_[MaxN], noise_q_[MaxN], noise_dq_[MaxN];
};

// The kernels of one link count (N = 1, 2, 3 or kRuntimeLinks) on lane type T:
// every built-in law in kBuiltInLaws' order, then (kRuntimeLinks) the called law.
template <class T, int N>
void fill_lane_kernels(LaneKernelTable& t) {
  constexpr int slot = lane_link_slot(N);
  constexpr int S = kLaneStates<N>;
  int k = 0;
#define FTCLAB_LANE_LAW(name, Law)                                                                                       \
  static_assert(Law<T, N>::kScalarGains.size() <= LaneBlock<N>::kGains, #name ": more scalar gains than a lane block holds"); \
  static_assert(Law<T, N>::kJointGains.size() <= LaneBlock<N>::kJointGains, #name ": more per-joint gains than a lane block holds"); \
  static_assert(Law<T, N>::state_size(kLawMaxN<N>) <= S, #name ": more controller states than a lane block holds");   \
  t.step[slot][k] = &step_chunks<Chunk<T, N, Law, S>>;                                                                          \
  t.control[slot][k] = &control_chunks<Chunk<T, N, Law, S>>;                                                                    \
  t.work_bytes[slot][k] = kBlockWorkBytes<Chunk<T, N, Law, S>>;                                                                 \
  ++k;
  FTCLAB_BUILT_IN_LAWS(FTCLAB_LANE_LAW)
#undef FTCLAB_LANE_LAW
  // A called law runs on the run-time link count's kernels for any n: its own
  // per-lane call costs more than the fixed sizes' unrolling would save.
  if constexpr (N == kRuntimeLinks) {
    t.step[slot][kLaneCalledLaw] = &step_chunks<Chunk<T, N, LaneCalledLaw, kMaxCalledLawStates>>;
    t.control[slot][kLaneCalledLaw] = &control_chunks<Chunk<T, N, LaneCalledLaw, kMaxCalledLawStates>>;
    t.work_bytes[slot][kLaneCalledLaw] = kBlockWorkBytes<Chunk<T, N, LaneCalledLaw, kMaxCalledLawStates>>;
  }
}

// The kernel table of lane type T: every link count and law.
template <class T>
LaneKernelTable make_lane_kernels() {
  LaneKernelTable t{};
  t.width = Lanes<T>::width;
  fill_lane_kernels<T, 1>(t);
  fill_lane_kernels<T, 2>(t);
  fill_lane_kernels<T, 3>(t);
  fill_lane_kernels<T, kRuntimeLinks>(t);
  return t;
}

}  // namespace ftclab::lanes
