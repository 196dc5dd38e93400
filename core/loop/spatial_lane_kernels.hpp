// The spatial kernels over a SpatialLaneBlock (spatial_lane_block.hpp), one
// chunk of Lanes<T>::width lanes at a time, and the kernel table of a lane
// type: what spatial_lane_kernels_*.cpp compile once per instruction set.
#pragma once

#include "core/loop/spatial_lane_plant.hpp"
#include "core/loop/spatial_lanes.hpp"

namespace ftclab::lanes {

// The kernels over a SpatialLaneBlock, one chunk of Lanes<T>::width lanes at a time.
template <class T>
struct SpatialChunk {
  using L = Lanes<T>;
  const SpatialLaneBlock& b;
  int lane;

  T ld(const double (&row)[kBatchLanes]) const { return L::load(row + lane); }
  void st(const T& v, double (&row)[kBatchLanes]) const { L::store(v, row + lane); }

  void load(const SpatialInertialRows& r, SpatialInertials<T>& in) const {
    for (int k = 0; k <= b.tree->n; ++k) {
      in.mass[k] = ld(r.mass[k]);
      for (int i = 0; i < 3; ++i) in.com[k][i] = ld(r.com[k][i]);
      for (int i = 0; i < 6; ++i) in.inertia[k][i] = ld(r.inertia[k][i]);
    }
  }
  template <int Rows>
  void load(const double (&rows)[Rows][kBatchLanes], int from, int count, T* out) const {
    for (int i = 0; i < count; ++i) out[i] = ld(rows[from + i]);
  }
  template <int Rows>
  void store(const T* in, int count, double (&rows)[Rows][kBatchLanes], int from) const {
    for (int i = 0; i < count; ++i) st(in[i], rows[from + i]);
  }
};

template <class T>
void spatial_accelerations_block(SpatialLaneBlock& b) {
  const SpatialTree& tree = *b.tree;
  const int n = tree.n;
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    SpatialInertials<T> in;
    ch.load(b.plant, in);
    T q[kMaxLinks], v[kSpV], tau[kMaxLinks], a[kSpV];
    ch.load(b.x, SpatialLaneBlock::kJoints, n, q);
    ch.load(b.v, 0, 6 + n, v);
    ch.load(b.tau, 0, n, tau);
    SpatialKin<T> k;
    SpatialSolveScratch<T> ws;
    spatial_kinematics(tree, in, q, k);
    spatial_accelerations(tree, k, v, v + 6, tau, ws, a);
    ch.store(a, 6 + n, b.a, 0);
  }
}

template <class T>
void spatial_reduced_model_block(SpatialLaneBlock& b) {
  const SpatialTree& tree = *b.tree;
  const int n = tree.n;
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    SpatialInertials<T> in;
    ch.load(b.nominal, in);
    T qr[kMaxLinks], dqr[kMaxLinks], M[kMaxLinks * kMaxLinks], C[kMaxLinks * kMaxLinks];
    ch.load(b.qr, 0, n, qr);
    ch.load(b.dqr, 0, n, dqr);
    SpatialKin<T> k;
    spatial_kinematics(tree, in, qr, k);
    spatial_reduced_model(tree, k, dqr, M, C);
    ch.store(M, n * n, b.M, 0);
    ch.store(C, n * n, b.C, 0);
  }
}

template <class T>
void spatial_stage_block(SpatialLaneBlock& b) {
  spatial_reduced_model_block<T>(b);
  spatial_accelerations_block<T>(b);
}

template <class T>
void spatial_zero_momentum_block(SpatialLaneBlock& b) {
  const SpatialTree& tree = *b.tree;
  const int n = tree.n;
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    SpatialInertials<T> in;
    ch.load(b.plant, in);
    T q[kMaxLinks], qd[kMaxLinks], nu[6];
    ch.load(b.x, SpatialLaneBlock::kJoints, n, q);
    ch.load(b.v, 6, n, qd);
    SpatialKin<T> k;
    spatial_kinematics(tree, in, q, k);
    zero_momentum_twist(tree, k, qd, nu);
    ch.store(nu, 6, b.v, 0);
  }
}

template <class T>
void spatial_momentum_block(SpatialLaneBlock& b) {
  const SpatialTree& tree = *b.tree;
  const int n = tree.n;
  for (int c = 0; c < b.chunks; ++c) {
    const SpatialChunk<T> ch{b, c * Lanes<T>::width};
    SpatialInertials<T> in;
    ch.load(b.plant, in);
    T q[kMaxLinks], v[kSpV], h[6];
    ch.load(b.x, SpatialLaneBlock::kJoints, n, q);
    ch.load(b.v, 0, 6 + n, v);
    SpatialKin<T> k;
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
    const SpatialLanePlant<T> plant(tree, b.plant, b.nominal, lane, false);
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
  t.accelerations = &spatial_accelerations_block<T>;
  t.reduced_model = &spatial_reduced_model_block<T>;
  t.stage = &spatial_stage_block<T>;
  t.zero_momentum = &spatial_zero_momentum_block<T>;
  t.momentum = &spatial_momentum_block<T>;
  t.position_rate = &spatial_position_rate_block<T>;
  t.normalize = &spatial_normalize_block<T>;
  t.held_step = &spatial_held_step_block<T>;
  return t;
}

}  // namespace ftclab::lanes
