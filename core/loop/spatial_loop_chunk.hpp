// The closed loop of a spatial robot over one lane chunk of a
// SpatialLoopBlock, on the lane type T: the spatial counterpart of the planar
// Chunk (planar_lanes.hpp), with the same measurement, law, actuators and RK4
// step (core/loop/rk4.hpp), around SpatialLanePlant (spatial_lane_plant.hpp).
// The quaternion is normalised after every step (RK4 keeps |Q| = 1 only to its
// order), so after every interval of a step split by a fault event too.
#pragma once

#include "core/loop/lane_loop_parts.hpp"
#include "core/loop/spatial_lane_plant.hpp"

namespace ftclab::lanes {

template <class T, template <class, int> class LawT, int S>
class SpatialLoopChunk {
 public:
  static constexpr int N = kRuntimeLinks;
  static constexpr int MaxN = kMaxLinks;
  using Law = LawT<T, N>;
  using Block = SpatialLoopBlock<S>;
  using Scalar = T;
  using L = Lanes<T>;
  using Plant = SpatialLanePlant<T>;
  static constexpr int kJointAngles = SpatialRows::kJointAngles, kJointRates = SpatialRows::kJointRates;

  struct State {
    T q[kSpatialMaxPos], dq[kSpatialMaxVel], x[S];  // positions (r, Q, q), velocities (nu_b, qdot), controller
  };
  struct Rates {
    T dq[kSpatialMaxPos], ddq[kSpatialMaxVel], dx[S];  // position rates, accelerations, controller rates
  };

  // The chunk over one step, as the RK4 stepper sees it: held, the torque
  // held over the step (sampled-data), else the controller is part of the
  // state and its first stage's torque goes to tau1.
  struct Interval {
    using Scalar = T;
    using State = SpatialLoopChunk::State;
    using Rates = SpatialLoopChunk::Rates;
    const SpatialLoopChunk& chunk;
    const T* held;
    T* tau1;

    FTCLAB_LANE_INLINE void rates(Rk4Stage at, const State& x, Rates& k) const {
      chunk.rates(static_cast<int>(at), x, held, k, at == Rk4Stage::start ? tau1 : nullptr);
    }
    template <int... W, class... K>
    FTCLAB_LANE_INLINE void update(const State& x, const T& h, State& out, const K&... k) const {
      for (int i = 0; i < chunk.plant_.positions(); ++i) out.q[i] = rk4_sum<W...>(x.q[i], h, k.dq[i]...);
      for (int i = 0; i < chunk.plant_.velocities(); ++i) out.dq[i] = rk4_sum<W...>(x.dq[i], h, k.ddq[i]...);
      if (held == nullptr)
        for (int i = 0; i < chunk.states_; ++i) out.x[i] = rk4_sum<W...>(x.x[i], h, k.dx[i]...);
    }
  };

  // What the chunk's step and control keep: the plant's kinematics and solve
  // among them (about 220 KB for AVX-512), in the block's work area when too
  // large for the stack.
  struct Work {
    State x;
    Rk4Scratch<Interval> rk;
    T dx[S];
    typename Plant::Work plant;
  };

  SpatialLoopChunk(const Block& b, int lane, Work& w)
      : b_(b), lane_(lane), n_(b.n), states_(law_states(b)),
        plant_(*b.tree, b.inertial.plant, b.inertial.nominal, lane, b.shared), work_(w.plant) {
    for (int i = 0; i < n_; ++i) limit_[i] = ld(b.limit[i]);
    for (int k = 0; k < static_cast<int>(Law::kScalarGains.size()); ++k) gains_.scalar[k] = ld(b.gain[k]);
    for (int k = 0; k < static_cast<int>(Law::kJointGains.size()); ++k)
      for (int i = 0; i < n_; ++i) gains_.joint[k][i] = ld(b.joint_gain[k][i]);
    for (int i = 0; i < n_; ++i) {
      noise_d_[i] = ld(b.noise_disturbance[i]);
      noise_q_[i] = ld(b.noise_angle[i]);
      noise_dq_[i] = ld(b.noise_rate[i]);
    }
  }
  // The chunk of lanes lane .. lane + width - 1 for the kernels of lane_loop_parts.hpp.
  static SpatialLoopChunk at(const Block& b, int lane, Work& w) { return SpatialLoopChunk(b, lane, w); }

  void load(State& s) const {
    for (int k = 0; k < plant_.positions(); ++k) s.q[k] = ld(b_.q[k]);
    for (int k = 0; k < plant_.velocities(); ++k) s.dq[k] = ld(b_.dq[k]);
    for (int k = 0; k < states_; ++k) s.x[k] = ld(b_.x[k]);
  }
  void store(const State& s, Block& b) const {
    for (int k = 0; k < plant_.positions(); ++k) st(s.q[k], b.q[k]);
    for (int k = 0; k < plant_.velocities(); ++k) st(s.dq[k], b.dq[k]);
    for (int k = 0; k < states_; ++k) st(s.x[k], b.x[k]);
  }

  // Controller output at the true state x with the signals of stage time `at`:
  // the measurement, the nominal model's M and C there, the law.
  FTCLAB_LANE_INLINE void control(int at, const State& x, T* tau, T* dx) const {
    const typename Block::Signals& sig = b_.sig[b_.slot[at]];
    T qr[MaxN], dqr[MaxN], qd[MaxN], dqd[MaxN], ddqd[MaxN];
    for (int i = 0; i < n_; ++i) {
      qr[i] = x.q[kJointAngles + i] + noise_q_[i];
      dqr[i] = x.dq[kJointRates + i] + noise_dq_[i];
      qd[i] = ld(sig.qd[i]);
      dqd[i] = ld(sig.dqd[i]);
      ddqd[i] = ld(sig.ddqd[i]);
    }
    T M[MaxN * MaxN], C[MaxN * MaxN];
    plant_.controller_model(work_, qr, dqr, M, C);
    LawInput<T, N> in;
    in.n = n_;
    in.qr = qr;
    in.dqr = dqr;
    in.qd = qd;
    in.dqd = dqd;
    in.ddqd = ddqd;
    in.M = M;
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
    T tau[MaxN];
    if (held == nullptr) {
      control(at, x, tau, out.dx);
      if (tau_out)
        for (int i = 0; i < n_; ++i) tau_out[i] = tau[i];
    } else {
      for (int i = 0; i < n_; ++i) tau[i] = held[i];
      for (int k = 0; k < states_; ++k) out.dx[k] = T(0.0);
    }
    T f[MaxN];
    for (int i = 0; i < n_; ++i)
      f[i] = actuated_torque(tau[i], limit_[i], ld(sig.rho[i]), ld(sig.bias[i]), ld(sig.disturbance[i]), noise_d_[i]);
    // After the controller the plant's kinematics are in the work area when shared.
    plant_.accelerations(work_, x.q, x.dq, f, held == nullptr, out.ddq);
    plant_.position_rate(x.q, x.dq, out.dq);
  }

  // Sampled-data control: torque and state derivative at x with the signals of the step's start.
  void sampled_control(const State& x, T* tau, T* dx) const { control(0, x, tau, dx); }

  // One RK4 step of x over the block's step length, the quaternion normalised
  // after it; tau1 receives the first stage's torque (continuous control).
  void step(State& x, bool held_torque, T* tau1, Rk4Scratch<Interval>& scratch) const {
    T held[MaxN];
    if (held_torque)
      for (int i = 0; i < n_; ++i) held[i] = ld(b_.tau_held[i]);
    Interval interval{*this, held_torque ? held : nullptr, tau1};
    rk4_step(interval, x, ld(b_.h), scratch);
    Plant::normalize(x.q);
  }

  T ld(const double (&row)[kBatchLanes]) const { return L::load(row + lane_); }
  void st(const T& v, double (&row)[kBatchLanes]) const { L::store(v, row + lane_); }
  int n() const { return n_; }
  int states() const { return states_; }

 private:
  // The law's controller states: the law's own for a built-in law, the block's count for a called law.
  static int law_states(const Block& b) {
    if constexpr (kCalledPerLane<LawT>) return b.states;
    else return Law::state_size(b.n);
  }

  const Block& b_;
  int lane_;
  int n_;
  int states_;
  Plant plant_;
  typename Plant::Work& work_;
  T limit_[MaxN];
  typename Law::Gains gains_;
  T noise_d_[MaxN], noise_q_[MaxN], noise_dq_[MaxN];
};

// The closed-loop kernels of lane type T for spatial robots: every built-in
// law in kBuiltInLaws' order, then the called law.
template <class T>
void fill_spatial_loop_kernels(SpatialLaneKernelTable& t) {
  constexpr int S = kLaneStates<kRuntimeLinks>;
  using B = SpatialLoopBlock<S>;
  int k = 0;
#define FTCLAB_SPATIAL_LAW(name, Law)                                                                              \
  static_assert(Law<T, kRuntimeLinks>::kScalarGains.size() <= B::kGains, #name ": more scalar gains than a lane block holds"); \
  static_assert(Law<T, kRuntimeLinks>::kJointGains.size() <= B::kJointGains, #name ": more per-joint gains than a lane block holds"); \
  static_assert(Law<T, kRuntimeLinks>::state_size(kMaxLinks) <= S, #name ": more controller states than a lane block holds"); \
  t.step[k] = &step_chunks<SpatialLoopChunk<T, Law, S>>;                                                             \
  t.control[k] = &control_chunks<SpatialLoopChunk<T, Law, S>>;                                                       \
  t.work_bytes[k] = kBlockWorkBytes<SpatialLoopChunk<T, Law, S>>;                                                    \
  ++k;
  FTCLAB_BUILT_IN_LAWS(FTCLAB_SPATIAL_LAW)
#undef FTCLAB_SPATIAL_LAW
  using Called = SpatialLoopChunk<T, LaneCalledLaw, kMaxCalledLawStates>;
  t.step[kLaneCalledLaw] = &step_chunks<Called>;
  t.control[kLaneCalledLaw] = &control_chunks<Called>;
  t.work_bytes[kLaneCalledLaw] = kBlockWorkBytes<Called>;
}

}  // namespace ftclab::lanes
