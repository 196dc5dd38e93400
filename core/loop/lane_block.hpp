// A batch of up to kBatchLanes closed-loop runs that step in lockstep: the
// plain arrays (structure of arrays, [quantity][lane]) the driver
// (lane_simulate.cpp) fills and reads, and the kernels step (planar_lanes.hpp
// for planar robots; spatial_loop_chunk.hpp for spatial ones, whose plant rows
// are in spatial_lane_block.hpp). This header has no SIMD types: the driver is
// compiled for the baseline instruction set, each kernel for its own
// (lane_kernels_*.cpp, spatial_lane_kernels_*.cpp).
#pragma once

#include <cstddef>

#include "core/controllers/built_in_laws.hpp"
#include "core/controllers/law_states.hpp"

namespace ftclab {

inline constexpr int kBatchLanes = 8;  // samples per batch, whatever the instruction set
// The kernels' link counts: 1 to kLaneFixedLinks fixed at compile time (loops
// unroll), and kRuntimeLinks: up to kMaxLinks links, the count at run time,
// in arrays of the maximum size (one instantiation per law and instruction
// set instead of one per link count).
inline constexpr int kLaneFixedLinks = 3;
inline constexpr int kRuntimeLinks = -1;  // the value of Eigen::Dynamic, as kLawMaxN reads it
inline constexpr int kLaneLinkSlots = kLaneFixedLinks + 1;
// A kernel's place in LaneKernelTable for link count N.
constexpr int lane_link_slot(int n) { return n > 0 ? n - 1 : kLaneFixedLinks; }
// The link count N of the kernel that runs n links.
constexpr int lane_kernel_links(int n) { return n <= kLaneFixedLinks ? n : kRuntimeLinks; }

// Room for the most controller states of any built-in law on N links.
template <int N>
inline constexpr int kLaneStates = built_in_law_room(kLawMaxN<N>).states;
// Room for the states of a law called lane by lane (a plugin's).
inline constexpr int kMaxCalledLawStates = kMaxLawStates;
// The called law's place in LaneKernelTable, after the built-in laws.
inline constexpr int kLaneCalledLaw = static_cast<int>(kBuiltInLaws.size());
// A chunk's work area up to this size is on the stack, beyond in the block's `work`.
inline constexpr std::size_t kStackWorkBytes = 256 * 1024;

// The rows a called law's lanes are handed over in ([quantity][lane], each
// lane's values at the chunk's lane offset): filled by the kernel, read and
// answered by `compute`, which the driver provides.
template <int N, int S>
struct LaneCall {
  static constexpr int MaxN = kLawMaxN<N>;
  // compute(context, first, count, at): lanes first .. first + count - 1 at stage `at` (the signal slot).
  void (*compute)(void* context, int first, int count, int at);
  void* context;
  alignas(64) double qr[MaxN][kBatchLanes];
  alignas(64) double dqr[MaxN][kBatchLanes];
  alignas(64) double qd[MaxN][kBatchLanes];
  alignas(64) double dqd[MaxN][kBatchLanes];
  alignas(64) double ddqd[MaxN][kBatchLanes];
  alignas(64) double M[MaxN * MaxN][kBatchLanes];  // column-major, n x n
  alignas(64) double C[MaxN * MaxN][kBatchLanes];
  alignas(64) double x[S][kBatchLanes];
  alignas(64) double tau[MaxN][kBatchLanes];
  alignas(64) double dx[S][kBatchLanes];
};

struct SpatialTree;  // spatial_lane_block.hpp

// A planar plant's rows: the body coupling masses G and inertias J of the
// base and every link, of the lane's (scaled) plant and of its nominal model.
// Positions and velocities: the base angle and the joint angles, and their rates.
template <int N>
struct PlanarRows {
  static constexpr int Q = kLawMaxN<N> + 1;  // base + joints, at most
  static constexpr int kPositions = Q, kVelocities = Q;
  alignas(64) double G[Q][Q][kBatchLanes];
  alignas(64) double J[Q][kBatchLanes];
  alignas(64) double nominal_G[Q][Q][kBatchLanes];
  alignas(64) double nominal_J[Q][kBatchLanes];
};

// Rows: the plant's constant rows per lane, with its kPositions and
// kVelocities (PlanarRows, SpatialRows).
template <int N, int S = kLaneStates<N>, class Rows = PlanarRows<N>>
struct LaneBlock {
  static constexpr int MaxN = kLawMaxN<N>;
  static constexpr int P = Rows::kPositions, V = Rows::kVelocities;
  // Room for the most gains of any built-in law.
  static constexpr int kGains = built_in_law_room(MaxN).scalar_gains;
  static constexpr int kJointGains = built_in_law_room(MaxN).joint_gains;

  int n = MaxN;            // links
  int states = 0;          // the law's controller states
  int chunks = 1;          // lanes in use, in the kernel's own lane width, rounded up
  bool exact = false;      // no sensor noise in any lane: the controller's model is evaluated at the plant's state
  bool shared = false;     // exact, and every lane's plant equals its nominal model: one inertia matrix serves both
  int slot[3] = {0, 1, 2};  // the driver swaps the first and last after a step instead of copying
  LaneCall<N, S>* call = nullptr;  // a called law's hand-over rows
  void* work = nullptr;            // a chunk work area too large for the stack (the kernel table's work bytes)
  const SpatialTree* tree = nullptr;  // a spatial robot's kinematic tree, every lane's
  // Per lane, constant over the run (from here on: rows of kBatchLanes doubles).
  Rows inertial;
  alignas(64) double limit[MaxN][kBatchLanes];
  alignas(64) double gain[kGains][kBatchLanes];
  alignas(64) double joint_gain[kJointGains][MaxN][kBatchLanes];
  // The state: positions, velocities, controller states.
  alignas(64) double q[P][kBatchLanes];
  alignas(64) double dq[V][kBatchLanes];
  alignas(64) double x[S][kBatchLanes];
  // Each lane's step length: dt, or shorter where a fault event splits a step (lane_simulate.cpp).
  alignas(64) double h[kBatchLanes];
  // What depends on time only, at the start, middle and end of the step: in
  // sig[slot[0]], sig[slot[1]], sig[slot[2]].
  struct Signals {
    alignas(64) double t[kBatchLanes];  // each lane's time of the signals
    alignas(64) double qd[MaxN][kBatchLanes];
    alignas(64) double dqd[MaxN][kBatchLanes];
    alignas(64) double ddqd[MaxN][kBatchLanes];
    alignas(64) double disturbance[MaxN][kBatchLanes];
    alignas(64) double rho[MaxN][kBatchLanes];
    alignas(64) double bias[MaxN][kBatchLanes];
  } sig[3];
  // Noise held over the step.
  alignas(64) double noise_disturbance[MaxN][kBatchLanes];
  alignas(64) double noise_angle[MaxN][kBatchLanes];
  alignas(64) double noise_rate[MaxN][kBatchLanes];
  // Sampled-data control: the torque held over the step.
  alignas(64) double tau_held[MaxN][kBatchLanes];
  // Out: the commanded torque of the step's first stage (continuous control),
  // or control()'s torque and state derivative.
  alignas(64) double tau[MaxN][kBatchLanes];
  alignas(64) double dx[S][kBatchLanes];
};

// The kernels of one instruction set: step and control for each link count
// (lane_link_slot) and each law, the built-in ones in kBuiltInLaws' order
// (every built-in law runs in lanes), then the called law (kLaneCalledLaw,
// on the run-time link count's kernels only: null for N = 1, 2, 3).
struct LaneKernelTable {
  using Step = void (*)(void* block, bool held);
  using Control = void (*)(void* block);
  // No default member initialisers: a trivial type has no constructor that a
  // kernel file, compiled for a wider instruction set, could emit for everyone.
  int width;  // lanes of one SIMD register
  Step step[kLaneLinkSlots][kBuiltInLaws.size() + 1];
  Control control[kLaneLinkSlots][kBuiltInLaws.size() + 1];
  // The chunk work area each kernel needs in the block (0: on the stack): the called law's.
  std::size_t work_bytes[kLaneLinkSlots][kBuiltInLaws.size() + 1];
};

}  // namespace ftclab
