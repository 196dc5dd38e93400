// A batch of up to kBatchLanes spatial free-floating robots of one URDF: the
// tree every lane shares (SpatialTree) and the plain arrays (structure of
// arrays, [quantity][lane]) the kernels of core/loop/spatial_lanes.hpp read
// and write. No SIMD types here: the callers are compiled for the baseline
// instruction set, each kernel file for its own (spatial_lane_kernels_*.cpp).
#pragma once

#include <cstdint>

#include "core/loop/lane_block.hpp"  // kBatchLanes
#include "core/model/spatial_robot.hpp"

namespace ftclab {

inline constexpr int kSpatialMaxBodies = kMaxLinks + 1;  // the base and one body per joint
inline constexpr int kSpatialMaxVel = kMaxLinks + 6;     // (nu_b, qdot)
inline constexpr int kSpatialMaxPos = kMaxLinks + 7;     // (r, Q, q)

// The kinematic tree of a spatial robot (what one URDF fixes; the masses and
// inertias are per lane). Body 0 is the base; a parent comes before its children.
struct SpatialTree {
  int n = 0;                            // actuated joints = bodies after the base
  int parent[kSpatialMaxBodies] = {};   // body index; -1 for the base
  int joint[kSpatialMaxBodies] = {};    // the body's joint in the robot's joint order; -1 for the base
  double rotation[kSpatialMaxBodies][9] = {};     // joint frame in the parent's frame at q = 0, row-major
  double translation[kSpatialMaxBodies][3] = {};  // joint frame origin in the parent's frame [m]
  double axis[kSpatialMaxBodies][3] = {};         // unit joint axis in the joint frame
  // [a]x and [a]x [a]x of the axis: the joint rotation is 1 + sin q [a]x + (1 - cos q) [a]x^2.
  double axis_cross[kSpatialMaxBodies][9] = {}, axis_cross2[kSpatialMaxBodies][9] = {};
  std::uint32_t lineage[kSpatialMaxBodies] = {};  // bit a: body a is b or one of b's ancestors

  SpatialTree() = default;
  explicit SpatialTree(const SpatialRobot& r) : n(r.n()) {
    for (int b = 0; b <= n; ++b) {
      const SpatialBody& s = r.bodies[b];
      parent[b] = s.parent;
      joint[b] = s.joint;
      for (int i = 0; i < 3; ++i) {
        translation[b][i] = s.translation[i];
        axis[b][i] = s.axis[i];
        for (int j = 0; j < 3; ++j) rotation[b][3 * i + j] = s.rotation(i, j);
      }
      const double* a = axis[b];
      const double ax[9] = {0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0};
      for (int i = 0; i < 9; ++i) axis_cross[b][i] = ax[i];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          axis_cross2[b][3 * i + j] = ax[3 * i] * ax[j] + ax[3 * i + 1] * ax[3 + j] + ax[3 * i + 2] * ax[6 + j];
      lineage[b] = (std::uint32_t{1} << b) | (b > 0 ? lineage[s.parent] : 0u);
    }
  }
  // a is b or an ancestor of b
  bool in_lineage(int a, int b) const { return (lineage[b] >> a) & 1u; }
};

// Masses and inertias of every body, per lane (plant scales are dispersed).
struct SpatialInertialRows {
  alignas(64) double mass[kSpatialMaxBodies][kBatchLanes];
  alignas(64) double com[kSpatialMaxBodies][3][kBatchLanes];      // mass centre in the body frame [m]
  alignas(64) double inertia[kSpatialMaxBodies][6][kBatchLanes];  // about the mass centre, body axes: xx yy zz xy xz yz

  // Lane `lane` from a robot of this tree (the scaled plant or the nominal model).
  void set(int lane, const SpatialRobot& r) {
    for (int b = 0; b <= r.n(); ++b) {
      const SpatialBody& s = r.bodies[b];
      mass[b][lane] = s.mass;
      for (int i = 0; i < 3; ++i) com[b][i][lane] = s.com[i];
      const Eigen::Matrix3d& J = s.inertia;
      const double sym[6] = {J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(0, 2), J(1, 2)};
      for (int i = 0; i < 6; ++i) inertia[b][i][lane] = sym[i];
    }
  }
};

// A spatial plant's rows in a closed-loop LaneBlock: the masses and inertias
// of the lane's (scaled) plant and of its nominal model. Positions and
// velocities as in SpatialLaneBlock below: x = (r, Q, q), v = (nu_b, qdot).
struct SpatialRows {
  static constexpr int kPositions = kSpatialMaxPos, kVelocities = kSpatialMaxVel;
  static constexpr int kJointAngles = 7, kJointRates = 6;  // where q and qdot start
  SpatialInertialRows plant, nominal;
};
// The closed loop of spatial robots: any number of joints up to kMaxLinks,
// room for S controller states.
template <int S>
using SpatialLoopBlock = LaneBlock<kRuntimeLinks, S, SpatialRows>;

// What the spatial kernels read and write for a batch. Positions x = (r, Q, q):
// base origin in the world [m], base attitude as a unit quaternion (w, x, y,
// z), joint angles; velocities v = (nu_b, qdot): the base twist in base axes
// (omega; velocity of the base origin), joint rates.
struct SpatialLaneBlock {
  static constexpr int kQuat = 3, kJoints = 7;
  const SpatialTree* tree = nullptr;
  int chunks = 1;  // lanes in use, in the kernel's lane width, rounded up
  // Every lane measures exactly (qr = the joint angles) and its plant is its
  // nominal model: the controller's kinematics are the plant's.
  bool shared = false;
  SpatialInertialRows plant, nominal;
  alignas(64) double x[kSpatialMaxPos][kBatchLanes];
  alignas(64) double v[kSpatialMaxVel][kBatchLanes];
  alignas(64) double tau[kMaxLinks][kBatchLanes];  // joint torques [N m]
  alignas(64) double qr[kMaxLinks][kBatchLanes];   // the controller's measured angles and rates
  alignas(64) double dqr[kMaxLinks][kBatchLanes];
  alignas(64) double h[kBatchLanes];               // step length [s]
  // Out.
  alignas(64) double a[kSpatialMaxVel][kBatchLanes];                 // accelerations (nudot_b, qddot)
  alignas(64) double rate[kSpatialMaxPos][kBatchLanes];              // position rate
  alignas(64) double M[kMaxLinks * kMaxLinks][kBatchLanes];          // nominal reduced inertia, column-major
  alignas(64) double C[kMaxLinks * kMaxLinks][kBatchLanes];          // its Christoffel matrix, column-major
  alignas(64) double momentum[6][kBatchLanes];                       // (angular about the base origin; linear), base axes
};

// The spatial kernels of one instruction set, each over every chunk of a block.
struct SpatialLaneKernelTable {
  using Kernel = void (*)(SpatialLaneBlock& block);
  // No default member initialisers: a trivial type has no constructor that a
  // kernel file, compiled for a wider instruction set, could emit for everyone.
  int width;               // lanes of one SIMD register
  Kernel accelerations;    // plant at (x, v, tau) -> a
  Kernel reduced_model;    // nominal model at (qr, dqr) -> M, C
  Kernel stage;            // reduced_model, then accelerations: one stage's dynamics (kinematics once when shared)
  Kernel zero_momentum;    // plant at x and v's joint rates -> v's base twist
  Kernel momentum;         // plant at (x, v) -> momentum
  Kernel position_rate;    // (x, v) -> rate
  Kernel normalize;        // x's quaternion to unit length
  Kernel held_step;        // one RK4 step of length h of the plant under the torques tau, x and v in place
  // The closed loop over a SpatialLoopBlock, as LaneKernelTable's step and
  // control for planar robots: each built-in law in kBuiltInLaws' order, then
  // the called law (kLaneCalledLaw), and the block work area each needs.
  LaneKernelTable::Step step[kBuiltInLaws.size() + 1];
  LaneKernelTable::Control control[kBuiltInLaws.size() + 1];
  std::size_t work_bytes[kBuiltInLaws.size() + 1];
};

enum class SimdTarget;
// The spatial kernels of a target (core/loop/lane_kernels.cpp); throws
// std::runtime_error when it is not available.
const SpatialLaneKernelTable& spatial_lane_kernels(SimdTarget t);

}  // namespace ftclab
