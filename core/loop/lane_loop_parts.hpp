// What every plant's lane chunk does alike (planar_lanes.hpp,
// spatial_loop_chunk.hpp): the actuators between the law's command and the
// plant, and the hand-over of a law called lane by lane.
#pragma once

#include <array>

#include "core/controllers/law_input.hpp"
#include "core/loop/lane_block.hpp"
#include "core/simd/lane_ops.hpp"

namespace ftclab::lanes {

// The torque joint i receives: the command saturated at +-limit, times the
// effectiveness rho, plus the fault's bias, the disturbance and its noise
// (docs/model.md, "Actuators"), summed in this order.
template <class T>
FTCLAB_LANE_INLINE T actuated_torque(const T& command, const T& limit, const T& rho, const T& bias,
                                     const T& disturbance, const T& noise) {
  const T lo = -limit;
  const T saturated = select(command < lo, lo, select(limit < command, limit, command));
  return rho * saturated + bias + disturbance + noise;
}

// A law called lane by lane through the block's callback (a registered
// controller outside the built-in list, a plugin: its C ABI is per sample).
// It has no gains in the block (the controller holds its own).
template <class T, int N>
struct LaneCalledLaw {
  static constexpr std::array<const char*, 0> kScalarGains{};
  static constexpr std::array<const char*, 0> kJointGains{};
  using Gains = LawGains<T, N, 0, 0>;
};

template <template <class, int> class LawT>
inline constexpr bool kCalledPerLane = false;
template <>
inline constexpr bool kCalledPerLane<LaneCalledLaw> = true;

// A called law at stage `at` for the chunk of lanes lane .. lane + width - 1:
// its input and states to the call rows, the callback, the torque and state
// rates back.
template <class T, int N, int S>
void call_lanes(LaneCall<N, S>& c, int lane, int states, int at, const LawInput<T, N>& in, const T* x, T* tau,
                T* dx) {
  using L = Lanes<T>;
  const int n = in.size();
  for (int i = 0; i < n; ++i) {
    L::store(in.qr[i], c.qr[i] + lane);
    L::store(in.dqr[i], c.dqr[i] + lane);
    L::store(in.qd[i], c.qd[i] + lane);
    L::store(in.dqd[i], c.dqd[i] + lane);
    L::store(in.ddqd[i], c.ddqd[i] + lane);
  }
  for (int k = 0; k < n * n; ++k) {
    L::store(in.M[k], c.M[k] + lane);
    L::store(in.C[k], c.C[k] + lane);
  }
  for (int k = 0; k < states; ++k) L::store(x[k], c.x[k] + lane);
  c.compute(c.context, lane, L::width, at);
  for (int i = 0; i < n; ++i) tau[i] = L::load(c.tau[i] + lane);
  for (int k = 0; k < states; ++k) dx[k] = L::load(c.dx[k] + lane);
}

// A chunk's work area: on the stack, or the block's when too large for it.
template <class C, class Block, class F>
FTCLAB_LANE_INLINE void with_work(Block& b, F&& f) {
  if constexpr (sizeof(typename C::Work) > kStackWorkBytes) {
    f(*static_cast<typename C::Work*>(b.work));
  } else {
    typename C::Work w;
    f(w);
  }
}

// The block's work bytes chunk type C needs (0: its work is on the stack).
template <class C>
inline constexpr std::size_t kBlockWorkBytes = sizeof(typename C::Work) > kStackWorkBytes ? sizeof(typename C::Work) : 0;

// One RK4 step of every chunk of the block: chunk type C's step (its block
// type C::Block, its State, Work and lane type C::L).
template <class C>
void step_chunks(void* block, bool held) {
  auto& b = *static_cast<typename C::Block*>(block);
  with_work<C>(b, [&](typename C::Work& w) {
    for (int c = 0; c < b.chunks; ++c) {
      const C chunk = C::at(b, c * C::L::width, w);
      chunk.load(w.x);
      typename C::Scalar tau1[C::MaxN];
      chunk.step(w.x, held, tau1, w.rk);
      chunk.store(w.x, b);
      if (!held)
        for (int i = 0; i < chunk.n(); ++i) chunk.st(tau1[i], b.tau[i]);
    }
  });
}

// Sampled-data control: every chunk's torque and state derivative at the
// block's state with the signals of the step's start.
template <class C>
void control_chunks(void* block) {
  auto& b = *static_cast<typename C::Block*>(block);
  with_work<C>(b, [&](typename C::Work& w) {
    for (int c = 0; c < b.chunks; ++c) {
      const C chunk = C::at(b, c * C::L::width, w);
      chunk.load(w.x);
      typename C::Scalar tau[C::MaxN];
      chunk.sampled_control(w.x, tau, w.dx);
      for (int i = 0; i < chunk.n(); ++i) chunk.st(tau[i], b.tau[i]);
      for (int k = 0; k < chunk.states(); ++k) chunk.st(w.dx[k], b.dx[k]);
    }
  });
}

}  // namespace ftclab::lanes
