// The spatial robot on the lane type (core/loop/spatial_lanes.hpp): with T =
// double against the Eigen implementation (core/dynamics/spatial_dynamics.hpp)
// on chains, branching trees, the longest robot and the example URDFs;
// Mdot - 2 C skew; and each lane of a batch the same bits as the T = double
// run of its sample, with other parameters in every lane, on every
// instruction set this CPU has.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <memory>
#include <random>

#include "core/dynamics/spatial_dynamics.hpp"
#include "core/simd/simd_target.hpp"
#include "core/loop/spatial_lane_kernels.hpp"
#include "core/loop/spatial_plant.hpp"
#include "core/util/json_file.hpp"
#include "tests/spatial_robots.hpp"

namespace ftclab {
namespace {

constexpr int Dyn = Eigen::Dynamic;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

SpatialRobot example(const std::string& name) {
  return *read_urdf(read_file_text(std::string(FTCLAB_EXAMPLES_DIR) + "/robots/" + name + ".urdf", "", "URDF"));
}

struct Case {
  std::string name;
  SpatialRobot robot;
};

std::vector<Case> robots() {
  return {{"chain7", random_chain(7, 11)},   {"tree9", random_tree(9, 5)},         {"tree20", random_tree(kMaxLinks, 8)},
          {"chain20", random_chain(kMaxLinks, 3)}, {"chain1", random_chain(1, 2)}, {"arm7", example("arm7_spacecraft")},
          {"dual_arm", example("dual_arm")},  {"paper_planar", example("paper_planar")}};
}

// Largest difference over the largest magnitude of the reference.
double rel(const MatX& a, const MatX& b) { return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff()); }

lanes::SpatialInertials<double> inertials(const SpatialRobot& r) {
  lanes::SpatialInertials<double> in{};
  for (int b = 0; b <= r.n(); ++b) {
    const SpatialBody& s = r.bodies[b];
    in.mass[b] = s.mass;
    const Eigen::Matrix3d& J = s.inertia;
    const double sym[6] = {J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(0, 2), J(1, 2)};
    for (int i = 0; i < 3; ++i) in.com[b][i] = s.com[i];
    for (int i = 0; i < 6; ++i) in.inertia[b][i] = sym[i];
  }
  return in;
}

// A state: joint angles and rates of a few radians (per second), a base twist.
struct Sample {
  VecX q, qd, tau;
  Vec6 nu_b;
};
Sample sample(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Sample s{VecX(n), VecX(n), VecX(n), Vec6()};
  for (int i = 0; i < n; ++i) s.q[i] = 3.0 * u(rng), s.qd[i] = u(rng), s.tau[i] = 5.0 * u(rng);
  for (int i = 0; i < 6; ++i) s.nu_b[i] = 0.3 * u(rng);
  return s;
}

// The lane version at T = double: M, C, accelerations, momentum, zero-momentum twist.
struct LaneResult {
  MatX M, C;
  VecX nudot;
  Vec6 momentum, zero_twist;
};
LaneResult lane_double(const SpatialRobot& r, const Sample& s) {
  const int n = r.n();
  const SpatialTree tree(r);
  const auto in = inertials(r);
  auto k = std::make_unique<lanes::SpatialKin<double>>();
  auto ws = std::make_unique<lanes::SpatialSolveScratch<double>>();
  lanes::spatial_kinematics(tree, in, s.q.data(), *k);
  LaneResult out{MatX(n, n), MatX(n, n), VecX(6 + n), Vec6(), Vec6()};
  std::vector<double> M(n * n), C(n * n);
  lanes::spatial_reduced_model(tree, *k, s.qd.data(), M.data(), C.data());
  out.M = Eigen::Map<MatX>(M.data(), n, n);
  out.C = Eigen::Map<MatX>(C.data(), n, n);
  lanes::spatial_accelerations(tree, *k, s.nu_b.data(), s.qd.data(), s.tau.data(), *ws, out.nudot.data());
  lanes::spatial_momentum(tree, *k, s.nu_b.data(), s.qd.data(), out.momentum.data());
  lanes::zero_momentum_twist(tree, *k, s.qd.data(), out.zero_twist.data());
  return out;
}

TEST(SpatialLanes, DoubleEqualsTheEigenDynamics) {
  for (const Case& c : robots()) {
    const int n = c.robot.n();
    const SpatialModel<Dyn> model(c.robot);
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const Sample s = sample(n, seed);
      const LaneResult lane = lane_double(c.robot, s);
      SpatialScratch<Dyn> ws;
      spatial_kinematics<Dyn>(model, s.q, ws.kin);
      Dims<Dyn>::MatN M, C;
      spatial_reduced_model<Dyn>(model, ws.kin, s.qd, M, C);
      SpatialDims<Dyn>::VecV nudot;
      spatial_accelerations<Dyn>(model, s.nu_b, s.qd, s.tau, ws, nudot);
      const Vec6 h = spatial_momentum<Dyn>(model, ws.kin, s.nu_b, s.qd);
      const Vec6 zero = zero_momentum_twist<Dyn>(model, ws.kin, s.qd);
      const std::string what = c.name + " seed " + std::to_string(seed);
      EXPECT_LE(rel(lane.M, M), 1e-12) << what;
      // C = 1/2 (Mdot + P - P^T) sums terms of the size of |M| |qd| that can
      // cancel (a one-joint chain's C is 1/2 dM/dq qd, near zero at some q):
      // its rounding is relative to that size, not to |C| (1.9e-12 of |C|
      // under clang at -O1).
      const double c_scale = std::max(C.cwiseAbs().maxCoeff(), M.cwiseAbs().maxCoeff() * s.qd.cwiseAbs().maxCoeff());
      EXPECT_LE((lane.C - C).cwiseAbs().maxCoeff() / c_scale, 1e-12) << what;
      EXPECT_LE(rel(lane.nudot, nudot), 1e-12) << what;
      EXPECT_LE(rel(lane.momentum, h), 1e-12) << what;
      EXPECT_LE(rel(lane.zero_twist, zero), 1e-12) << what;
      // The zero-momentum twist gives zero momentum.
      Sample still = s;
      still.nu_b = lane.zero_twist;
      EXPECT_LE(lane_double(c.robot, still).momentum.cwiseAbs().maxCoeff(), 1e-12 * lane.momentum.cwiseAbs().maxCoeff() + 1e-13)
          << what;
    }
  }
}

// Mdot (central differences along qd) - 2 C is skew: C is M's Christoffel matrix.
TEST(SpatialLanes, MdotMinusTwoCIsSkew) {
  for (const Case& c : robots()) {
    const int n = c.robot.n();
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Sample s = sample(n, seed);
      const double eps = 1e-6;
      Sample ahead = s, behind = s;
      ahead.q += eps * s.qd;
      behind.q -= eps * s.qd;
      const MatX Mdot = (lane_double(c.robot, ahead).M - lane_double(c.robot, behind).M) / (2 * eps);
      const MatX C = lane_double(c.robot, s).C;
      const MatX N = Mdot - 2 * C;
      EXPECT_LE((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, Mdot.cwiseAbs().maxCoeff()))
          << c.name << " seed " << seed;
    }
  }
}

TEST(SpatialLanes, PositionRateAndNormalizationEqualThePlant) {
  const int n = 7;
  using Plant = SpatialPlant<Dyn>;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Plant::Pos x(7 + n);
    Plant::Vel v(6 + n);
    for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
    for (int i = 0; i < v.size(); ++i) v[i] = u(rng);
    Plant::Pos rate;
    Plant::position_rate(x, v, rate);
    VecX lane_rate(7 + n);
    lanes::spatial_position_rate(n, x.data(), v.data(), lane_rate.data());
    EXPECT_LE(rel(lane_rate, rate), 1e-15);
    Plant::Pos y = x;
    Plant::normalize(y);
    VecX z = x;
    lanes::spatial_normalize(z.data());
    EXPECT_LE(rel(z, y), 1e-15);
  }
}

// A degenerate plant (a massless body) gives NaN accelerations, as the Eigen path does.
TEST(SpatialLanes, ASingularMassMatrixGivesNaN) {
  SpatialRobot r = random_chain(3, 6);
  r.bodies[2].mass = 0.0;
  r.bodies[2].inertia.setZero();
  r.bodies[3].mass = 0.0;
  r.bodies[3].inertia.setZero();
  const LaneResult lane = lane_double(r, sample(3, 1));
  for (int i = 0; i < lane.nudot.size(); ++i) EXPECT_TRUE(std::isnan(lane.nudot[i])) << i;
}

// Per lane: plant and nominal scales, state, torques and measurements all differ.
void fill(SpatialLaneBlock& b, const SpatialRobot& r, int lane, unsigned seed) {
  const int n = r.n();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> scale(0.7, 1.3), u(-1.0, 1.0);
  PlantScales p;
  p.base_mass_scale = scale(rng);
  p.base_inertia_scale = scale(rng);
  p.link_mass_scale.resize(n);
  p.link_inertia_scale.resize(n);
  for (int i = 0; i < n; ++i) p.link_mass_scale[i] = scale(rng), p.link_inertia_scale[i] = scale(rng);
  b.plant.set(lane, scaled(r, p));
  b.nominal.set(lane, r);
  for (int i = 0; i < 7 + n; ++i) b.x[i][lane] = 2.0 * u(rng);
  for (int i = 0; i < 6 + n; ++i) b.v[i][lane] = u(rng);
  for (int i = 0; i < n; ++i) {
    b.tau[i][lane] = 5.0 * u(rng);
    b.qr[i][lane] = b.x[SpatialLaneBlock::kJoints + i][lane] + 1e-3 * u(rng);
    b.dqr[i][lane] = b.v[6 + i][lane] + 1e-3 * u(rng);
  }
}

template <int Rows>
void expect_same_bits(const double (&a)[Rows][kBatchLanes], const double (&b)[Rows][kBatchLanes], int rows,
                      const std::string& what) {
  for (int i = 0; i < rows; ++i)
    for (int l = 0; l < kBatchLanes; ++l)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a[i][l]), std::bit_cast<std::uint64_t>(b[i][l]))
          << what << " row " << i << " lane " << l << ": " << a[i][l] << " vs " << b[i][l];
}

// Every kernel of every target against T = double, sample by sample.
void run_all(const SpatialLaneKernelTable& t, SpatialLaneBlock& b) {
  t.reduced_model(b);
  t.accelerations(b);
  t.momentum(b);
  t.position_rate(b);
  t.zero_momentum(b);  // writes v's base twist: last
  t.normalize(b);      // writes x's quaternion
}

TEST(SpatialLanes, EveryLaneIsItsLoneRunOnEveryTarget) {
  for (const Case& c : robots()) {
    const int n = c.robot.n();
    const SpatialTree tree(c.robot);
    auto start = std::make_unique<SpatialLaneBlock>();
    start->tree = &tree;
    for (int l = 0; l < kBatchLanes; ++l) fill(*start, c.robot, l, 100 + l);
    // The lone runs: T = double, one lane at a time.
    auto alone = std::make_unique<SpatialLaneBlock>(*start);
    alone->chunks = kBatchLanes;
    run_all(lanes::make_spatial_lane_kernels<double>(), *alone);
    for (SimdTarget target : available_simd_targets()) {
      const SpatialLaneKernelTable& t = spatial_lane_kernels(target);
      auto batch = std::make_unique<SpatialLaneBlock>(*start);
      batch->chunks = kBatchLanes / t.width;
      run_all(t, *batch);
      const std::string what = c.name + " on " + to_string(target);
      expect_same_bits(batch->M, alone->M, n * n, what + " M");
      expect_same_bits(batch->C, alone->C, n * n, what + " C");
      expect_same_bits(batch->a, alone->a, 6 + n, what + " accelerations");
      expect_same_bits(batch->momentum, alone->momentum, 6, what + " momentum");
      expect_same_bits(batch->rate, alone->rate, 7 + n, what + " position rate");
      expect_same_bits(batch->v, alone->v, 6 + n, what + " zero-momentum twist");
      expect_same_bits(batch->x, alone->x, 7 + n, what + " normalised");
      // The stage kernel is the two it chains.
      auto staged = std::make_unique<SpatialLaneBlock>(*start);
      staged->chunks = batch->chunks;
      t.stage(*staged);
      expect_same_bits(staged->C, alone->C, n * n, what + " stage C");
      expect_same_bits(staged->a, alone->a, 6 + n, what + " stage accelerations");
      // Exact sensors on the nominal plant: one kinematics pass serves both, same bits.
      auto exact = std::make_unique<SpatialLaneBlock>(*start);
      exact->plant = exact->nominal;
      for (int i = 0; i < n; ++i)
        for (int l = 0; l < kBatchLanes; ++l) {
          exact->qr[i][l] = exact->x[SpatialLaneBlock::kJoints + i][l];
          exact->dqr[i][l] = exact->v[6 + i][l];
        }
      auto shared = std::make_unique<SpatialLaneBlock>(*exact);
      shared->shared = true;
      exact->chunks = kBatchLanes;
      lanes::make_spatial_lane_kernels<double>().stage(*exact);
      shared->chunks = batch->chunks;
      t.stage(*shared);
      expect_same_bits(shared->M, exact->M, n * n, what + " shared M");
      expect_same_bits(shared->C, exact->C, n * n, what + " shared C");
      expect_same_bits(shared->a, exact->a, 6 + n, what + " shared accelerations");
    }
    // And the lone runs are the lane functions on double, which the Eigen test checks.
    for (int l = 0; l < kBatchLanes; ++l) {
      SpatialRobot plant = c.robot;
      Sample s{VecX(n), VecX(n), VecX(n), Vec6()};
      for (int i = 0; i < n; ++i) {
        s.q[i] = start->x[SpatialLaneBlock::kJoints + i][l];
        s.qd[i] = start->v[6 + i][l];
        s.tau[i] = start->tau[i][l];
      }
      for (int i = 0; i < 6; ++i) s.nu_b[i] = start->v[i][l];
      for (int b = 0; b <= n; ++b) {
        plant.bodies[b].mass = start->plant.mass[b][l];
        const double* J[6];
        for (int i = 0; i < 6; ++i) J[i] = &start->plant.inertia[b][i][l];
        plant.bodies[b].inertia << *J[0], *J[3], *J[4], *J[3], *J[1], *J[5], *J[4], *J[5], *J[2];
      }
      const LaneResult lone = lane_double(plant, s);
      for (int i = 0; i < 6 + n; ++i)
        EXPECT_EQ(std::bit_cast<std::uint64_t>(lone.nudot[i]), std::bit_cast<std::uint64_t>(alone->a[i][l]))
            << c.name << " lane " << l;
    }
  }
}

// The plant under held torques: steps of the lane plant (T = double) against
// RK4 on the Eigen dynamics and the Eigen plant's position rate.
TEST(SpatialLanes, HeldStepsFollowTheEigenPlant) {
  using Plant = SpatialPlant<Dyn>;
  for (const Case& c : robots()) {
    const int n = c.robot.n();
    const SpatialTree tree(c.robot);
    auto b = std::make_unique<SpatialLaneBlock>();
    b->tree = &tree;
    b->chunks = 1;
    fill(*b, c.robot, 0, 7);
    b->h[0] = 1e-3;
    lanes::spatial_normalize_block<double>(*b);
    lanes::spatial_zero_momentum_block<double>(*b);
    // The same plant and state for Eigen.
    SpatialRobot plant = c.robot;
    for (int k = 0; k <= n; ++k) {
      plant.bodies[k].mass = b->plant.mass[k][0];
      const auto& J = b->plant.inertia[k];
      plant.bodies[k].inertia << J[0][0], J[3][0], J[4][0], J[3][0], J[1][0], J[5][0], J[4][0], J[5][0], J[2][0];
    }
    const SpatialModel<Dyn> model(plant);
    Plant::Pos x(7 + n);
    Plant::Vel v(6 + n);
    Dims<Dyn>::VecN tau(n);
    for (int i = 0; i < 7 + n; ++i) x[i] = b->x[i][0];
    for (int i = 0; i < 6 + n; ++i) v[i] = b->v[i][0];
    for (int i = 0; i < n; ++i) tau[i] = b->tau[i][0];
    SpatialScratch<Dyn> ws;
    auto rates = [&](const Plant::Pos& xs, const Plant::Vel& vs, Plant::Pos& dx, Plant::Vel& dv) {
      spatial_kinematics<Dyn>(model, xs.tail(n), ws.kin);
      spatial_accelerations<Dyn>(model, vs.head<6>(), vs.tail(n), tau, ws, dv);
      Plant::position_rate(xs, vs, dx);
    };
    const double h = b->h[0];
    for (int step = 0; step < 200; ++step) {
      lanes::spatial_held_step_block<double>(*b);
      Plant::Pos d1, d2, d3, d4;
      Plant::Vel a1, a2, a3, a4;
      rates(x, v, d1, a1);
      rates(x + 0.5 * h * d1, v + 0.5 * h * a1, d2, a2);
      rates(x + 0.5 * h * d2, v + 0.5 * h * a2, d3, a3);
      rates(x + h * d3, v + h * a3, d4, a4);
      x += h / 6 * (d1 + 2 * d2 + 2 * d3 + d4);
      v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      Plant::normalize(x);
    }
    VecX lane_x(7 + n), lane_v(6 + n);
    for (int i = 0; i < 7 + n; ++i) lane_x[i] = b->x[i][0];
    for (int i = 0; i < 6 + n; ++i) lane_v[i] = b->v[i][0];
    EXPECT_LE(rel(lane_x, x), 1e-10) << c.name;
    EXPECT_LE(rel(lane_v, v), 1e-10) << c.name;
  }
}

// Held steps in lanes: every lane the bits of its lone run, step after step.
TEST(SpatialLanes, HeldStepsInEveryLaneAreTheLoneRuns) {
  for (const Case& c : robots()) {
    const int n = c.robot.n();
    const SpatialTree tree(c.robot);
    auto start = std::make_unique<SpatialLaneBlock>();
    start->tree = &tree;
    for (int l = 0; l < kBatchLanes; ++l) {
      fill(*start, c.robot, l, 300 + l);
      start->h[l] = 1e-3 * (1.0 + 0.1 * l);
    }
    auto alone = std::make_unique<SpatialLaneBlock>(*start);
    alone->chunks = kBatchLanes;
    for (int step = 0; step < 20; ++step) lanes::spatial_held_step_block<double>(*alone);
    for (SimdTarget target : available_simd_targets()) {
      const SpatialLaneKernelTable& t = spatial_lane_kernels(target);
      auto batch = std::make_unique<SpatialLaneBlock>(*start);
      batch->chunks = kBatchLanes / t.width;
      for (int step = 0; step < 20; ++step) t.held_step(*batch);
      const std::string what = c.name + " on " + to_string(target);
      expect_same_bits(batch->x, alone->x, 7 + n, what + " positions");
      expect_same_bits(batch->v, alone->v, 6 + n, what + " velocities");
    }
  }
}

}  // namespace
}  // namespace ftclab
