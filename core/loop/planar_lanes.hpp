// The planar closed loop of one RK4 step, written once on the lane type T:
// double for a lone run, a SIMD batch for lanes (core/simd/lane_ops.hpp). Same
// equations as core/dynamics/dynamics.hpp (see there and docs/model.md), on
// fixed-size arrays, with every sum in a fixed left-to-right order so that a
// lane and a lone run give the same bits.
#pragma once

#include <cmath>

#include "core/loop/lane_block.hpp"
#include "core/simd/lane_ops.hpp"
#include "core/loop/rk4.hpp"

namespace ftclab::lanes {

template <class T, int N>
struct Model {
  T G[N + 1][N + 1];
  T J[N + 1];
};

template <class T, int N>
struct Trig {
  T c[N + 1], s[N + 1];  // of psi_k = phi_k - phi_0
};

template <class T, int N>
struct Dyn {
  T D[N + 1][N + 1];  // inertia matrix
  T inv_d11;          // 1 / D(0, 0)
  T M[N * N];         // reduced inertia, column-major
};

template <class T, int N>
FTCLAB_LANE_INLINE void body_trig(const T* q, Trig<T, N>& t) {
  t.c[0] = T(1.0);
  t.s[0] = T(0.0);
  T psi = T(0.0);
  for (int k = 1; k <= N; ++k) {
    psi = psi + q[k];
    sincos(psi, t.s[k], t.c[k]);
  }
}

template <class T, int N>
inline T sin_diff(const Trig<T, N>& t, int k, int l) {
  return t.s[k] * t.c[l] - t.c[k] * t.s[l];
}

// X <- S^T X S for S lower-triangular ones.
template <class T, int Q>
inline void congruence_by_s(T (&X)[Q][Q]) {
  for (int k = Q - 2; k >= 0; --k)
    for (int j = 0; j < Q; ++j) X[k][j] = X[k][j] + X[k + 1][j];
  for (int l = Q - 2; l >= 0; --l)
    for (int i = 0; i < Q; ++i) X[i][l] = X[i][l] + X[i][l + 1];
}

template <class T, int N>
FTCLAB_LANE_INLINE void inertia(const Model<T, N>& m, const Trig<T, N>& t, Dyn<T, N>& d) {
  constexpr int Q = N + 1;
  for (int k = 0; k < Q; ++k) {
    d.D[k][k] = m.G[k][k] + m.J[k];
    for (int l = k + 1; l < Q; ++l) {
      const T a = m.G[k][l] * (t.c[k] * t.c[l] + t.s[k] * t.s[l]);
      d.D[k][l] = a;
      d.D[l][k] = a;
    }
  }
  congruence_by_s(d.D);
  // Divisions cost several multiplications each: every quotient by D(0, 0)
  // below is a product with its reciprocal.
  d.inv_d11 = T(1.0) / d.D[0][0];
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) d.M[i + j * N] = d.D[i + 1][j + 1] - d.D[i + 1][0] * d.D[0][j + 1] * d.inv_d11;
}

template <class T, int N>
FTCLAB_LANE_INLINE void bias(const Model<T, N>& m, const Trig<T, N>& t, const T* dq, T* h) {
  constexpr int Q = N + 1;
  T w2[Q];
  T w = T(0.0);
  for (int k = 0; k < Q; ++k) {
    w = w + dq[k];
    w2[k] = w * w;
  }
  for (int k = 0; k < Q; ++k) {
    T b = T(0.0);
    for (int l = 0; l < Q; ++l) {
      if (l == k) continue;
      b = b + m.G[k][l] * sin_diff(t, k, l) * w2[l];
    }
    h[k] = b;
  }
  for (int k = Q - 2; k >= 0; --k) h[k] = h[k] + h[k + 1];
}

// Christoffel matrix of M (column-major), as christoffel() in dynamics.hpp.
template <class T, int N>
FTCLAB_LANE_INLINE void christoffel(const Model<T, N>& m, const Trig<T, N>& t, const Dyn<T, N>& d, const T* dqr, T* C) {
  constexpr int Q = N + 1;
  T r[N];
  for (int i = 0; i < N; ++i) r[i] = d.D[i + 1][0] * d.inv_d11;
  T dM[N][N][N];  // dM/dq_j (j, row, column)
  for (int j = 0; j < N; ++j) {
    T dD[Q][Q];
    for (int k = 0; k < Q; ++k) {
      dD[k][k] = T(0.0);
      for (int l = k + 1; l < Q; ++l) {
        const double mask = static_cast<double>(l >= j + 1) - static_cast<double>(k >= j + 1);
        const T a = T(mask) * m.G[k][l] * sin_diff(t, k, l);
        dD[k][l] = a;
        dD[l][k] = a;
      }
    }
    congruence_by_s(dD);
    for (int i = 0; i < N; ++i)
      for (int k = i; k < N; ++k) {
        const T v = dD[i + 1][k + 1] - dD[i + 1][0] * r[k] - r[i] * dD[0][k + 1] + r[i] * r[k] * dD[0][0];
        dM[j][i][k] = v;
        dM[j][k][i] = v;
      }
  }
  T acc[N][N], P[N][N];
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < N; ++k) acc[i][k] = T(0.0);
  for (int j = 0; j < N; ++j) {
    const T half_rate = T(0.5) * dqr[j];
    for (int i = 0; i < N; ++i)
      for (int k = 0; k < N; ++k) acc[i][k] = acc[i][k] + half_rate * dM[j][i][k];
    for (int i = 0; i < N; ++i) {
      T p = dM[j][i][0] * dqr[0];
      for (int l = 1; l < N; ++l) p = p + dM[j][i][l] * dqr[l];
      P[i][j] = p;
    }
  }
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < N; ++i) C[i + k * N] = acc[i][k] + T(0.5) * (P[i][k] - P[k][i]);
}

// D qdd + h = (0, f): M qdd_r = f - c*, qdd_0 = -(D12 qdd_r + h_0) / D11, with
// M's inverse in closed form (cofactors over the determinant's reciprocal).
template <class T, int N>
FTCLAB_LANE_INLINE void solve(const Dyn<T, N>& d, const T* h, const T* f, T* ddq) {
  const T r0 = h[0] * d.inv_d11;
  T rhs[N];
  for (int i = 0; i < N; ++i) rhs[i] = f[i] - (h[i + 1] - d.D[i + 1][0] * r0);
  const T* M = d.M;
  auto m = [M](int i, int j) { return M[i + j * N]; };
  T* a = ddq + 1;
  if constexpr (N == 1) {
    a[0] = rhs[0] / m(0, 0);
  } else if constexpr (N == 2) {
    const T inv_det = T(1.0) / (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0));
    a[0] = (m(1, 1) * rhs[0] - m(0, 1) * rhs[1]) * inv_det;
    a[1] = (m(0, 0) * rhs[1] - m(1, 0) * rhs[0]) * inv_det;
  } else {
    static_assert(N == 3, "lanes run 1 to 3 links");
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
  }
  T s = d.D[0][1] * a[0];
  for (int l = 1; l < N; ++l) s = s + d.D[0][l + 1] * a[l];
  ddq[0] = -(s + h[0]) * d.inv_d11;
}

// One lane chunk of a LaneBlock: loads its constants, steps, stores.
template <class T, int N, template <class, int> class LawT>
class Chunk {
 public:
  using Law = LawT<T, N>;
  using L = Lanes<T>;
  static constexpr int Q = N + 1;
  static constexpr int S = LaneBlock<N>::S;

  struct State {
    T q[Q], dq[Q], x[S];
  };
  struct Rates {
    T dq[Q], ddq[Q], dx[S];
  };

  Chunk(const LaneBlock<N>& b, int lane) : b_(b), lane_(lane), states_(Law::state_size(N)) {
    for (int k = 0; k < Q; ++k) {
      plant_.J[k] = ld(b.J[k]);
      nominal_.J[k] = ld(b.nominal_J[k]);
      for (int l = 0; l < Q; ++l) {
        plant_.G[k][l] = ld(b.G[k][l]);
        nominal_.G[k][l] = ld(b.nominal_G[k][l]);
      }
    }
    for (int i = 0; i < N; ++i) limit_[i] = ld(b.limit[i]);
    for (int k = 0; k < static_cast<int>(Law::kScalarGains.size()); ++k) gains_.scalar[k] = ld(b.gain[k]);
    for (int k = 0; k < static_cast<int>(Law::kJointGains.size()); ++k)
      for (int i = 0; i < N; ++i) gains_.joint[k][i] = ld(b.joint_gain[k][i]);
    for (int i = 0; i < N; ++i) {
      noise_d_[i] = ld(b.noise_disturbance[i]);
      noise_q_[i] = ld(b.noise_angle[i]);
      noise_dq_[i] = ld(b.noise_rate[i]);
    }
  }

  void load(State& s) const {
    for (int k = 0; k < Q; ++k) {
      s.q[k] = ld(b_.q[k]);
      s.dq[k] = ld(b_.dq[k]);
    }
    for (int k = 0; k < states_; ++k) s.x[k] = ld(b_.x[k]);
  }
  void store(const State& s, LaneBlock<N>& b) const {
    for (int k = 0; k < Q; ++k) {
      st(s.q[k], b.q[k]);
      st(s.dq[k], b.dq[k]);
    }
    for (int k = 0; k < states_; ++k) st(s.x[k], b.x[k]);
  }

  // Controller output at the true state x with the signals of stage time `at`.
  FTCLAB_LANE_INLINE void control(int at, const State& x, T* tau, T* dx, Trig<T, N>& trig, Dyn<T, N>& dyn) const {
    const typename LaneBlock<N>::Signals& sig = b_.sig[b_.slot[at]];
    T qr[N], dqr[N], qd[N], dqd[N], ddqd[N];
    for (int i = 0; i < N; ++i) {
      qr[i] = x.q[i + 1] + noise_q_[i];
      dqr[i] = x.dq[i + 1] + noise_dq_[i];
      qd[i] = ld(sig.qd[i]);
      dqd[i] = ld(sig.dqd[i]);
      ddqd[i] = ld(sig.ddqd[i]);
    }
    T C[N * N];
    Trig<T, N> measured;
    const Trig<T, N>* model_trig = &trig;
    body_trig(x.q, trig);
    if (!b_.exact) {
      T mq[Q];
      mq[0] = x.q[0];
      for (int i = 0; i < N; ++i) mq[i + 1] = qr[i];
      body_trig(mq, measured);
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
    in.qr = qr;
    in.dqr = dqr;
    in.qd = qd;
    in.dqd = dqd;
    in.ddqd = ddqd;
    in.M = model->M;
    in.C = C;
    Law::compute(gains_, in, x.x, tau, dx);
  }

  // Stage derivatives at x with the signals of stage time `at`; held: the
  // torque held over the step (sampled-data), else the controller runs here
  // and its torque goes to tau_out if given.
  FTCLAB_LANE_INLINE void rates(int at, const State& x, const T* held, Rates& out, T* tau_out) const {
    const typename LaneBlock<N>::Signals& sig = b_.sig[b_.slot[at]];
    T tau[N];
    Trig<T, N> trig;
    Dyn<T, N> dyn;
    if (held == nullptr) {
      control(at, x, tau, out.dx, trig, dyn);
      if (tau_out)
        for (int i = 0; i < N; ++i) tau_out[i] = tau[i];
    } else {
      for (int i = 0; i < N; ++i) tau[i] = held[i];
      for (int k = 0; k < states_; ++k) out.dx[k] = T(0.0);
      body_trig(x.q, trig);
    }
    T f[N];
    for (int i = 0; i < N; ++i) {
      const T lo = -limit_[i];
      const T saturated = select(tau[i] < lo, lo, select(limit_[i] < tau[i], limit_[i], tau[i]));
      f[i] = ld(sig.rho[i]) * saturated + ld(sig.bias[i]) + ld(sig.disturbance[i]) + noise_d_[i];
    }
    // The plant's trigonometry is in trig; its inertia matrix is in dyn when shared.
    if (held != nullptr || !b_.shared) inertia(plant_, trig, dyn);
    T h[Q];
    bias(plant_, trig, x.dq, h);
    solve(dyn, h, f, out.ddq);
    for (int k = 0; k < Q; ++k) out.dq[k] = x.dq[k];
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
      for (int i = 0; i < Q; ++i) {
        out.q[i] = rk4_sum<W...>(x.q[i], h, k.dq[i]...);
        out.dq[i] = rk4_sum<W...>(x.dq[i], h, k.ddq[i]...);
      }
      if (held == nullptr)
        for (int i = 0; i < chunk.states_; ++i) out.x[i] = rk4_sum<W...>(x.x[i], h, k.dx[i]...);
    }
  };

  // One RK4 step of x over the block's step length; tau1 receives the first
  // stage's torque (continuous control).
  void step(State& x, bool held_torque, T* tau1) const {
    T held[N];
    if (held_torque)
      for (int i = 0; i < N; ++i) held[i] = ld(b_.tau_held[i]);
    Interval interval{*this, held_torque ? held : nullptr, tau1};
    Rk4Scratch<Interval> scratch;
    rk4_step(interval, x, ld(b_.h), scratch);
  }

  T ld(const double (&row)[kBatchLanes]) const { return L::load(row + lane_); }
  void st(const T& v, double (&row)[kBatchLanes]) const { L::store(v, row + lane_); }

 private:
  const LaneBlock<N>& b_;
  int lane_;
  int states_;
  Model<T, N> plant_, nominal_;
  T limit_[N];
  typename Law::Gains gains_;
  T noise_d_[N], noise_q_[N], noise_dq_[N];
};

// One RK4 step of every lane chunk of the block.
template <class T, int N, template <class, int> class LawT>
void step_block(void* block, bool held) {
  auto& b = *static_cast<LaneBlock<N>*>(block);
  for (int c = 0; c < b.chunks; ++c) {
    const Chunk<T, N, LawT> chunk(b, c * Lanes<T>::width);
    typename Chunk<T, N, LawT>::State x;
    chunk.load(x);
    T tau1[N];
    chunk.step(x, held, tau1);
    chunk.store(x, b);
    if (!held)
      for (int i = 0; i < N; ++i) chunk.st(tau1[i], b.tau[i]);
  }
}

// Sampled-data control: torque and state derivative at the block's state with
// the signals of the step's start.
template <class T, int N, template <class, int> class LawT>
void control_block(void* block) {
  auto& b = *static_cast<LaneBlock<N>*>(block);
  for (int c = 0; c < b.chunks; ++c) {
    const Chunk<T, N, LawT> chunk(b, c * Lanes<T>::width);
    typename Chunk<T, N, LawT>::State x;
    chunk.load(x);
    T tau[N], dx[LaneBlock<N>::S];
    Trig<T, N> trig;
    Dyn<T, N> dyn;
    chunk.control(0, x, tau, dx, trig, dyn);
    for (int i = 0; i < N; ++i) chunk.st(tau[i], b.tau[i]);
    for (int k = 0; k < LawT<T, N>::state_size(N); ++k) chunk.st(dx[k], b.dx[k]);
  }
}

// The kernel table of lane type T: every built-in law, in kBuiltInLaws' order.
template <class T>
LaneKernelTable make_lane_kernels() {
  LaneKernelTable t{};
  t.width = Lanes<T>::width;
  auto fill = [&]<int N>() {
    int k = 0;
#define FTCLAB_LANE_LAW(name, Law)                                                                         \
  static_assert(Law<T, N>::kScalarGains.size() <= LaneBlock<N>::kGains, #name ": more scalar gains than a lane block holds"); \
  static_assert(Law<T, N>::kJointGains.size() <= LaneBlock<N>::kJointGains, #name ": more per-joint gains than a lane block holds"); \
  static_assert(Law<T, N>::state_size(N) <= LaneBlock<N>::S, #name ": more controller states than a lane block holds"); \
  t.step[N - 1][k] = &step_block<T, N, Law>;                                                                \
  t.control[N - 1][k] = &control_block<T, N, Law>;                                                          \
  ++k;
    FTCLAB_BUILT_IN_LAWS(FTCLAB_LANE_LAW)
#undef FTCLAB_LANE_LAW
  };
  fill.template operator()<1>();
  fill.template operator()<2>();
  fill.template operator()<3>();
  return t;
}

}  // namespace ftclab::lanes
