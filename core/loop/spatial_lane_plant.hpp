// The spatial free-floating plant of one lane chunk, on the lane type T: the
// lane counterpart of core/loop/spatial_plant.hpp (same state, same
// equations), built on the kernels of spatial_lanes.hpp. Positions x = (r, Q,
// q) (positions() = 7 + n, joint angles from kJointAngles), velocities v =
// (nu_b, qdot) (velocities() = 6 + n, joint rates from kJointRates); the
// controller sees the nominal reduced model. The driver owns the loop
// (signals, measurement noise, law, actuator faults and saturation, metrics)
// and calls, per chunk and RK4 stage, with one Work per chunk:
//   controller_model(work, qr, dqr, M, C)              the nominal M and C at the measurement;
//   accelerations(work, x, v, f, after_control, a)     the plant's (nudot_b, qddot) under joint torques f;
//   position_rate(x, v, rate)                          (rdot, Qdot, qdot);
// the RK4 update on positions and velocities separately (they differ in
// size), normalize(x) after every step, and zero_momentum(work, x, v) once
// for the initial base twist. Held torques (sampled-data control) need no
// law: SpatialHeldInterval is the whole RK4 system then.
#pragma once

#include "core/loop/spatial_lanes.hpp"
#include "core/loop/rk4.hpp"

namespace ftclab::lanes {

// Lanes lane .. lane + width - 1 of the rows, bodies 0 .. n.
template <class T>
void load_inertials(const SpatialInertialRows& r, int lane, int n, SpatialInertials<T>& in) {
  using L = Lanes<T>;
  for (int k = 0; k <= n; ++k) {
    in.mass[k] = L::load(r.mass[k] + lane);
    for (int i = 0; i < 3; ++i) in.com[k][i] = L::load(r.com[k][i] + lane);
    for (int i = 0; i < 6; ++i) in.inertia[k][i] = L::load(r.inertia[k][i] + lane);
  }
}

template <class T>
class SpatialLanePlant {
 public:
  using L = Lanes<T>;
  static constexpr int kQuat = SpatialLaneBlock::kQuat, kJoints = SpatialLaneBlock::kJoints;
  static constexpr int kJointAngles = kJoints, kJointRates = 6;  // where q and qdot start in x and v

  // What a stage computes besides the plant (about 200 KB for 8 lanes of
  // AVX-512: the driver keeps it in its chunk work area, not in the plant).
  struct Work {
    SpatialKin<T> kin;      // the plant's kinematics (also the model's when shared)
    SpatialKin<T> nominal;  // the model's kinematics at the measurement
    SpatialSolveScratch<T> solve;
  };

  // Lanes lane .. lane + width - 1 of the rows. shared: every lane measures
  // exactly and its plant equals its nominal model, so the controller's
  // kinematics are the plant's (computed once per stage).
  SpatialLanePlant(const SpatialTree& tree, const SpatialInertialRows& plant, const SpatialInertialRows& nominal,
                   int lane, bool shared)
      : tree_(tree), shared_(shared) {
    load_inertials(plant, lane, tree.n, plant_);
    if (!shared) load_inertials(nominal, lane, tree.n, nominal_);
  }

  int joints() const { return tree_.n; }
  int positions() const { return 7 + tree_.n; }
  int velocities() const { return 6 + tree_.n; }

  // The nominal reduced model at measured joint angles qr and rates dqr: M and
  // C column-major, n x n. Shared: qr must be the plant's joint angles.
  FTCLAB_LANE_INLINE void controller_model(Work& w, const T* qr, const T* dqr, T* M, T* C) const {
    SpatialKin<T>& k = shared_ ? w.kin : w.nominal;
    spatial_kinematics(tree_, shared_ ? plant_ : nominal_, qr, k);
    spatial_reduced_model(tree_, k, dqr, M, C);
  }

  // nudot at (x, v) under joint torques tau; after_control: controller_model
  // ran at this state just before (its kinematics are the plant's when shared).
  FTCLAB_LANE_INLINE void accelerations(Work& w, const T* x, const T* v, const T* tau, bool after_control,
                                        T* a) const {
    if (!(after_control && shared_)) spatial_kinematics(tree_, plant_, x + kJoints, w.kin);
    spatial_accelerations(tree_, w.kin, v, v + 6, tau, w.solve, a);
  }

  FTCLAB_LANE_INLINE void position_rate(const T* x, const T* v, T* rate) const {
    spatial_position_rate(tree_.n, x, v, rate);
  }
  FTCLAB_LANE_INLINE static void normalize(T* x) { spatial_normalize(x); }

  // The base twist that makes the total momentum zero at x for v's joint rates
  // (the initial state; the Eigen plant's initial() also places the mass centre).
  FTCLAB_LANE_INLINE void zero_momentum(Work& w, const T* x, T* v) const {
    spatial_kinematics(tree_, plant_, x + kJoints, w.kin);
    zero_momentum_twist(tree_, w.kin, v + 6, v);
  }

 private:
  const SpatialTree& tree_;
  bool shared_;
  SpatialInertials<T> plant_, nominal_;
};

// The plant under joint torques held over the step, as the RK4 stepper sees
// it (core/loop/rk4.hpp): sampled-data control's step, and the plant alone.
template <class T>
struct SpatialHeldInterval {
  using Scalar = T;
  struct State {
    T x[kSpatialMaxPos], v[kSpatialMaxVel];
  };
  struct Rates {
    T dx[kSpatialMaxPos], dv[kSpatialMaxVel];
  };
  const SpatialLanePlant<T>& plant;
  typename SpatialLanePlant<T>::Work& work;
  const T* tau;

  FTCLAB_LANE_INLINE void rates(Rk4Stage, const State& s, Rates& k) const {
    plant.accelerations(work, s.x, s.v, tau, false, k.dv);
    plant.position_rate(s.x, s.v, k.dx);
  }
  template <int... W, class... K>
  FTCLAB_LANE_INLINE void update(const State& s, const T& h, State& out, const K&... k) const {
    for (int i = 0; i < plant.positions(); ++i) out.x[i] = rk4_sum<W...>(s.x[i], h, k.dx[i]...);
    for (int i = 0; i < plant.velocities(); ++i) out.v[i] = rk4_sum<W...>(s.v[i], h, k.dv[i]...);
  }
};

}  // namespace ftclab::lanes
