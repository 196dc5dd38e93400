// The classical fourth-order Runge-Kutta step, written once for every closed
// loop, apart from the system it steps (odeint's design): a chunk of planar
// lanes (core/loop/planar_lanes.hpp) and one of spatial lanes
// (core/loop/spatial_loop_chunk.hpp), arrays of SIMD batches or of double,
// each bring a System,
//
//   using Scalar, State, Rates;
//   void rates(Rk4Stage at, const State& x, Rates& k);
//       the derivative at x, with the signals of the stage's time
//       (the interval's start, middle or end);
//   template <int... W, class... K>
//   void update(const State& x, const Scalar& h, State& out, const K&... k);
//       out = x + h (W_0 k_0 + W_1 k_1 + ...) component by component, the
//       weighted sum left to right (rk4_sum below); out may be x.
//
// and this file holds the tableau. Continuous and sampled-data control are
// the same step: under a held torque the System's rates() leaves the
// controller out and its update() leaves the controller state alone.
#pragma once

#include "core/simd/lane_inline.hpp"

namespace ftclab {

enum class Rk4Stage { start = 0, middle = 1, end = 2 };

// The stages' derivatives and the intermediate state, reused by every step.
template <class System>
struct Rk4Scratch {
  typename System::Rates k1, k2, k3, k4;
  typename System::State stage;
};

// w k, with the weight 1 exact and free.
template <int W, class T>
FTCLAB_LANE_INLINE T rk4_weighted(const T& k) {
  if constexpr (W == 1) return k;
  else return T(static_cast<double>(W)) * k;
}

// x + h (W_0 k_0 + W_1 k_1 + ...), summed left to right: one component of update().
template <int W0, int... W, class T, class... K>
FTCLAB_LANE_INLINE T rk4_sum(const T& x, const T& h, const T& k0, const K&... k) {
  static_assert(sizeof...(W) == sizeof...(K), "one weight per rate");
  T acc = rk4_weighted<W0>(k0);
  ((acc = acc + rk4_weighted<W>(k)), ...);
  return x + h * acc;
}

// One step of length h from x: x(t + h) to fourth order.
template <class System>
FTCLAB_LANE_INLINE void rk4_step(System& sys, typename System::State& x, const typename System::Scalar& h, Rk4Scratch<System>& s) {
  using Scalar = typename System::Scalar;
  const Scalar half = Scalar(0.5) * h;
  sys.rates(Rk4Stage::start, x, s.k1);
  sys.template update<1>(x, half, s.stage, s.k1);
  sys.rates(Rk4Stage::middle, s.stage, s.k2);
  sys.template update<1>(x, half, s.stage, s.k2);
  sys.rates(Rk4Stage::middle, s.stage, s.k3);
  sys.template update<1>(x, h, s.stage, s.k3);
  sys.rates(Rk4Stage::end, s.stage, s.k4);
  sys.template update<1, 2, 2, 1>(x, h / Scalar(6.0), x, s.k1, s.k2, s.k3, s.k4);
}

}  // namespace ftclab
