// The spatial kernels over a SpatialLaneBlock (spatial_lane_block.hpp), one
// chunk of Lanes<T>::width lanes at a time, and the kernel table of a lane
// type: what spatial_lane_kernels_*.cpp compile once per instruction set.
#pragma once

#include "core/loop/spatial_lane_plant.hpp"
#include "core/loop/spatial_loop_chunk.hpp"
#include "core/loop/spatial_lanes.hpp"

namespace ftclab::lanes {

// Rows from and to a block, one chunk of Lanes<T>::width lanes at a time.
template <class T>
struct SpatialChunk {
  using L = Lanes<T>;
  const SpatialLaneBlock& b;
  int lane;

  SpatialLanePlant<T> plant() const { return SpatialLanePlant<T>(*b.tree, b.plant, b.nominal, lane, b.shared); }
  template <int Rows>
  void load(const double (&rows)[Rows][kBatchLanes], int from, int count, T* out) const {
    for (int i = 0; i < count; ++i) out[i] = L::load(rows[from + i] + lane);
  }
  template <int Rows>
  void store(const T* in, int count, double (&rows)[Rows][kBatchLanes], int from) const {
    for (int i = 0; i < count; ++i) L::store(in[i], rows[from + i] + lane);
  }
};

// The plant's accelerations at (x, v, tau); model: the controller's model at
// (qr, dqr) first, as a stage computes them (with b.shared, at the plant's kinematics).
template <class T, bool Model, bool Plant>
void spatial_dynamics_block(SpatialLaneBlock& b) {
  const int n = b.tree->n;
  typename SpatialLanePlant<T>::Work work;
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    const SpatialLanePlant<T> plant = ch.plant();
    if constexpr (Model) {
      T qr[kMaxLinks], dqr[kMaxLinks], M[kMaxLinks * kMaxLinks], C[kMaxLinks * kMaxLinks];
      ch.load(b.qr, 0, n, qr);
      ch.load(b.dqr, 0, n, dqr);
      plant.controller_model(work, qr, dqr, M, C);
      ch.store(M, n * n, b.M, 0);
      ch.store(C, n * n, b.C, 0);
    }
    if constexpr (Plant) {
      T x[kSpatialMaxPos], v[kSpV], tau[kMaxLinks], a[kSpV];
      ch.load(b.x, 0, 7 + n, x);
      ch.load(b.v, 0, 6 + n, v);
      ch.load(b.tau, 0, n, tau);
      plant.accelerations(work, x, v, tau, Model, a);
      ch.store(a, 6 + n, b.a, 0);
    }
  }
}

template <class T>
void spatial_zero_momentum_block(SpatialLaneBlock& b) {
  const int n = b.tree->n;
  typename SpatialLanePlant<T>::Work work;
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    T x[kSpatialMaxPos], v[kSpV];
    ch.load(b.x, 0, 7 + n, x);
    ch.load(b.v, 0, 6 + n, v);
    ch.plant().zero_momentum(work, x, v);
    ch.store(v, 6, b.v, 0);
  }
}

template <class T>
void spatial_momentum_block(SpatialLaneBlock& b) {
  const SpatialTree& tree = *b.tree;
  const int n = tree.n;
  SpatialKin<T> k;
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    SpatialInertials<T> in;
    load_inertials(b.plant, ch.lane, n, in);
    T q[kMaxLinks], v[kSpV], h[6];
    ch.load(b.x, SpatialLaneBlock::kJoints, n, q);
    ch.load(b.v, 0, 6 + n, v);
    spatial_kinematics(tree, in, q, k);
    spatial_momentum(tree, k, v, v + 6, h);
    ch.store(h, 6, b.momentum, 0);
  }
}

template <class T>
void spatial_position_rate_block(SpatialLaneBlock& b) {
  const int n = b.tree->n;
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    T x[kSpatialMaxPos], v[kSpV], r[kSpatialMaxPos];
    ch.load(b.x, 0, 7 + n, x);
    ch.load(b.v, 0, 6 + n, v);
    spatial_position_rate(n, x, v, r);
    ch.store(r, 7 + n, b.rate, 0);
  }
}

template <class T>
void spatial_normalize_block(SpatialLaneBlock& b) {
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    T x[7];
    ch.load(b.x, 0, 7, x);
    spatial_normalize(x);
    ch.store(x, 7, b.x, 0);
  }
}

// One RK4 step of length h of every chunk's plant under the block's torques
// tau (held), the quaternion normalised after it; x and v in place.
template <class T>
void spatial_held_step_block(SpatialLaneBlock& b) {
  using Interval = SpatialHeldInterval<T>;
  using L = Lanes<T>;
  const SpatialTree& tree = *b.tree;
  const int n = tree.n;
  // On the stack (about 230 KB for AVX-512): the step allocates nothing.
  typename SpatialLanePlant<T>::Work work;
  Rk4Scratch<Interval> scratch;
  for (int c = 0; c < b.chunks; ++c) {
    const int lane = c * L::width;
    const SpatialLanePlant<T> plant(tree, b.plant, b.nominal, lane, b.shared);
    T tau[kMaxLinks];
    for (int i = 0; i < n; ++i) tau[i] = L::load(b.tau[i] + lane);
    typename Interval::State s;
    for (int i = 0; i < 7 + n; ++i) s.x[i] = L::load(b.x[i] + lane);
    for (int i = 0; i < 6 + n; ++i) s.v[i] = L::load(b.v[i] + lane);
    Interval interval{plant, work, tau};
    rk4_step(interval, s, L::load(b.h + lane), scratch);
    SpatialLanePlant<T>::normalize(s.x);
    for (int i = 0; i < 7 + n; ++i) L::store(s.x[i], b.x[i] + lane);
    for (int i = 0; i < 6 + n; ++i) L::store(s.v[i], b.v[i] + lane);
  }
}

template <class T>
SpatialLaneKernelTable make_spatial_lane_kernels() {
  SpatialLaneKernelTable t{};
  t.width = Lanes<T>::width;
  t.accelerations = &spatial_dynamics_block<T, false, true>;
  t.reduced_model = &spatial_dynamics_block<T, true, false>;
  t.stage = &spatial_dynamics_block<T, true, true>;
  t.zero_momentum = &spatial_zero_momentum_block<T>;
  t.momentum = &spatial_momentum_block<T>;
  t.position_rate = &spatial_position_rate_block<T>;
  t.normalize = &spatial_normalize_block<T>;
  t.held_step = &spatial_held_step_block<T>;
  fill_spatial_loop_kernels<T>(t);
  return t;
}

}  // namespace ftclab::lanes
