// A batch of up to kBatchLanes planar runs that step in lockstep: the plain
// arrays (structure of arrays, [quantity][lane]) the driver (lane_simulate.cpp)
// fills and reads, and the kernels (planar_lanes.hpp) step. This header has no
// SIMD types: the driver is compiled for the baseline instruction set, each
// kernel for its own (lane_kernels_*.cpp).
#pragma once

#include "core/controllers/built_in_laws.hpp"

namespace ftclab {

inline constexpr int kBatchLanes = 8;  // samples per batch, whatever the instruction set
inline constexpr int kLaneMaxLinks = 3;

template <int N>
struct LaneBlock {
  static constexpr int Q = N + 1;   // base + joints
  // Room for the most gains and controller states of any built-in law.
  static constexpr int S = built_in_law_room(N).states;
  static constexpr int kGains = built_in_law_room(N).scalar_gains;
  static constexpr int kJointGains = built_in_law_room(N).joint_gains;

  int chunks = 1;          // lanes in use, in the kernel's own lane width, rounded up
  bool exact = false;      // no sensor noise in any lane: the controller's model is evaluated at the plant's state
  bool shared = false;     // exact, and every lane's plant equals its nominal model: one inertia matrix serves both
  int slot[3] = {0, 1, 2};  // the driver swaps the first and last after a step instead of copying
  // Per lane, constant over the run (from here on: rows of kBatchLanes doubles).
  alignas(64) double G[Q][Q][kBatchLanes];
  alignas(64) double J[Q][kBatchLanes];
  alignas(64) double nominal_G[Q][Q][kBatchLanes];
  alignas(64) double nominal_J[Q][kBatchLanes];
  alignas(64) double limit[N][kBatchLanes];
  alignas(64) double gain[kGains][kBatchLanes];
  alignas(64) double joint_gain[kJointGains][N][kBatchLanes];
  // The state.
  alignas(64) double q[Q][kBatchLanes];
  alignas(64) double dq[Q][kBatchLanes];
  alignas(64) double x[S][kBatchLanes];
  // Each lane's step length: dt, or shorter where a fault event splits a step (lane_simulate.cpp).
  alignas(64) double h[kBatchLanes];
  // What depends on time only, at the start, middle and end of the step: in
  // sig[slot[0]], sig[slot[1]], sig[slot[2]].
  struct Signals {
    alignas(64) double qd[N][kBatchLanes];
    alignas(64) double dqd[N][kBatchLanes];
    alignas(64) double ddqd[N][kBatchLanes];
    alignas(64) double disturbance[N][kBatchLanes];
    alignas(64) double rho[N][kBatchLanes];
    alignas(64) double bias[N][kBatchLanes];
  } sig[3];
  // Noise held over the step.
  alignas(64) double noise_disturbance[N][kBatchLanes];
  alignas(64) double noise_angle[N][kBatchLanes];
  alignas(64) double noise_rate[N][kBatchLanes];
  // Sampled-data control: the torque held over the step.
  alignas(64) double tau_held[N][kBatchLanes];
  // Out: the commanded torque of the step's first stage (continuous control),
  // or control()'s torque and state derivative.
  alignas(64) double tau[N][kBatchLanes];
  alignas(64) double dx[S][kBatchLanes];
};

// The kernels of one instruction set: step and control for N = 1..3 and each
// built-in law, in kBuiltInLaws' order (every built-in law runs in lanes).
struct LaneKernelTable {
  using Step = void (*)(void* block, bool held);
  using Control = void (*)(void* block);
  // No default member initialisers: a trivial type has no constructor that a
  // kernel file, compiled for a wider instruction set, could emit for everyone.
  int width;  // lanes of one SIMD register
  Step step[kLaneMaxLinks][kBuiltInLaws.size()];
  Control control[kLaneMaxLinks][kBuiltInLaws.size()];
};

}  // namespace ftclab
