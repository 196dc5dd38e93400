// Speed of the spatial path on the 7-joint arm (examples/robots): the parts
// of one RK4 stage (the plant's kinematics and forward dynamics, the
// controller's kinematics and reduced model M, C, the AFTC law), the whole
// stage, and a 20-s, 1-ms AFTC run (examples/robots/arm7_fault.json), one thread;
// then the same robot on the lane type (core/loop/spatial_lanes.hpp): its
// parts on T = double, and its kernels per sample in a batch of 8 on each
// instruction set.
#include <benchmark/benchmark.h>

#include <memory>

#include "core/controllers/aftc_law.hpp"
#include "core/controllers/registry.hpp"
#include "core/dynamics/spatial_dynamics.hpp"
#include "core/simd/simd_target.hpp"
#include "core/loop/spatial_lanes.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"

namespace ftclab {
namespace {

constexpr int Dyn = Eigen::Dynamic;

const Scenario& arm7() {
  static const Scenario s = load_scenario_file(std::string(FTCLAB_EXAMPLES_DIR) + "/robots/arm7_fault.json");
  return s;
}

struct Stage {
  SpatialModel<Dyn> model{*arm7().robot.spatial};
  SpatialScratch<Dyn> ws;
  SpatialKinematics<Dyn> nominal;
  Dims<Dyn>::VecN q, dq, tau;
  SpatialDims<Dyn>::VecV nudot;
  Vec6 nu_b;
  ControlInput<Dyn> in;
  Stage() {
    const int n = arm7().n();
    q.resize(n);
    dq.resize(n);
    tau.resize(n);
    for (int i = 0; i < n; ++i) q[i] = 0.3 + 0.1 * i, dq[i] = 0.2 - 0.05 * i, tau[i] = 1.0;
    spatial_kinematics<Dyn>(model, q, ws.kin);
    nu_b = zero_momentum_twist<Dyn>(model, ws.kin, dq);
    in.qd = q;
    in.dqd = dq;
    in.ddqd = dq;
  }
};

void BM_SpatialKinematics(benchmark::State& state) {
  Stage s;
  for (auto _ : state) {
    spatial_kinematics<Dyn>(s.model, s.q, s.ws.kin);
    benchmark::DoNotOptimize(s.ws.kin.Ic[0]);
    s.q[0] += 1e-9;
  }
}
BENCHMARK(BM_SpatialKinematics);

// H, Newton-Euler bias and the Cholesky solve, kinematics given.
void BM_SpatialForwardDynamics(benchmark::State& state) {
  Stage s;
  for (auto _ : state) {
    spatial_accelerations<Dyn>(s.model, s.nu_b, s.dq, s.tau, s.ws, s.nudot);
    benchmark::DoNotOptimize(s.nudot);
    s.dq[0] += 1e-9;
  }
}
BENCHMARK(BM_SpatialForwardDynamics);

// M and its Christoffel matrix C, kinematics given.
void BM_SpatialReducedModel(benchmark::State& state) {
  Stage s;
  for (auto _ : state) {
    spatial_reduced_model<Dyn>(s.model, s.ws.kin, s.dq, s.in.M, s.in.C);
    benchmark::DoNotOptimize(s.in.C);
    s.dq[0] += 1e-9;
  }
}
BENCHMARK(BM_SpatialReducedModel);

// One stage as the simulator runs it: both kinematics, M and C, AFTC, forward dynamics.
void BM_SpatialStage(benchmark::State& state) {
  Stage s;
  const auto aftc = make_controller<Dyn>(arm7().controller, arm7().n());
  ControllerState x(aftc->state_size()), dx(aftc->state_size());
  aftc->initial_state(x);
  for (auto _ : state) {
    s.in.qr = s.q;
    s.in.dqr = s.dq;
    spatial_kinematics<Dyn>(s.model, s.q, s.nominal);
    spatial_reduced_model<Dyn>(s.model, s.nominal, s.dq, s.in.M, s.in.C);
    aftc->compute(s.in, x, s.tau, dx);
    spatial_kinematics<Dyn>(s.model, s.q, s.ws.kin);
    spatial_accelerations<Dyn>(s.model, s.nu_b, s.dq, s.tau, s.ws, s.nudot);
    benchmark::DoNotOptimize(s.nudot);
    s.q[0] += 1e-9;
  }
}
BENCHMARK(BM_SpatialStage);

void BM_SpatialRun(benchmark::State& state) {
  for (auto _ : state) {
    SimResult r = simulate(arm7());
    benchmark::DoNotOptimize(r.metrics.max_error_after_settle);
  }
  state.SetLabel("arm7, AFTC, 20 s at 1 ms");
}
BENCHMARK(BM_SpatialRun)->Unit(benchmark::kMillisecond);

// The lane functions on T = double, called directly: the parts of a stage.
struct LaneStage {
  SpatialTree tree{*arm7().robot.spatial};
  lanes::SpatialInertials<double> in{};
  std::unique_ptr<lanes::SpatialKin<double>> kin = std::make_unique<lanes::SpatialKin<double>>();
  std::unique_ptr<lanes::SpatialSolveScratch<double>> ws = std::make_unique<lanes::SpatialSolveScratch<double>>();
  double q[kMaxLinks], dq[kMaxLinks], tau[kMaxLinks], nu_b[6], nudot[kSpatialMaxVel];
  double M[kMaxLinks * kMaxLinks], C[kMaxLinks * kMaxLinks];
  LaneStage() {
    const SpatialRobot& r = *arm7().robot.spatial;
    for (int b = 0; b <= r.n(); ++b) {
      const SpatialBody& s = r.bodies[b];
      in.mass[b] = s.mass;
      for (int i = 0; i < 3; ++i) in.com[b][i] = s.com[i];
      const double sym[6] = {s.inertia(0, 0), s.inertia(1, 1), s.inertia(2, 2), s.inertia(0, 1), s.inertia(0, 2), s.inertia(1, 2)};
      for (int i = 0; i < 6; ++i) in.inertia[b][i] = sym[i];
    }
    for (int i = 0; i < r.n(); ++i) q[i] = 0.3 + 0.1 * i, dq[i] = 0.2 - 0.05 * i, tau[i] = 1.0;
    lanes::spatial_kinematics(tree, in, q, *kin);
    lanes::zero_momentum_twist(tree, *kin, dq, nu_b);
  }
};

void BM_LaneDoubleKinematics(benchmark::State& state) {
  LaneStage s;
  for (auto _ : state) {
    lanes::spatial_kinematics(s.tree, s.in, s.q, *s.kin);
    benchmark::DoNotOptimize(s.kin->Ic[0]);
    s.q[0] += 1e-9;
  }
}
BENCHMARK(BM_LaneDoubleKinematics);

void BM_LaneDoubleForwardDynamics(benchmark::State& state) {
  LaneStage s;
  for (auto _ : state) {
    lanes::spatial_accelerations(s.tree, *s.kin, s.nu_b, s.dq, s.tau, *s.ws, s.nudot);
    benchmark::DoNotOptimize(s.nudot);
    s.dq[0] += 1e-9;
  }
}
BENCHMARK(BM_LaneDoubleForwardDynamics);

void BM_LaneDoubleReducedModel(benchmark::State& state) {
  LaneStage s;
  for (auto _ : state) {
    lanes::spatial_reduced_model(s.tree, *s.kin, s.dq, s.M, s.C);
    benchmark::DoNotOptimize(s.C);
    s.dq[0] += 1e-9;
  }
}
BENCHMARK(BM_LaneDoubleReducedModel);

// The AFTC law on T = double for the arm's 7 joints (the lanes' stage kernel leaves the law out).
void BM_LaneDoubleAftcLaw(benchmark::State& state) {
  using Law = AftcLaw<double, -1>;
  LaneStage s;
  const int n = arm7().n();
  Law::Gains g;
  law_gains_from<Law>(arm7().controller, n, g);
  double x[kMaxLinks + 2], xdot[kMaxLinks + 2];
  Law::initial_state(arm7().controller, n, x);
  lanes::spatial_reduced_model(s.tree, *s.kin, s.dq, s.M, s.C);
  LawInput<double, -1> in;
  in.n = n;
  in.qr = in.qd = s.q;
  in.dqr = in.dqd = in.ddqd = s.dq;
  in.M = s.M;
  in.C = s.C;
  for (auto _ : state) {
    Law::compute(g, in, x, s.tau, xdot);
    benchmark::DoNotOptimize(s.tau);
    s.q[0] += 1e-9;
  }
}
BENCHMARK(BM_LaneDoubleAftcLaw);

// The kernels over a batch of 8 arms (plant masses and inertias dispersed
// lane by lane), per sample: `scalar` is 8 lone runs on T = double.
enum class LaneKernel { accelerations, reduced_model, stage };

void BM_LaneBatch(benchmark::State& state, SimdTarget target, LaneKernel kernel) {
  if (!simd_target_available(target)) {
    state.SkipWithError("instruction set not available");
    return;
  }
  const SpatialLaneKernelTable& t = spatial_lane_kernels(target);
  const SpatialRobot& r = *arm7().robot.spatial;
  const int n = r.n();
  const SpatialTree tree(r);
  auto b = std::make_unique<SpatialLaneBlock>();
  b->tree = &tree;
  b->chunks = kBatchLanes / t.width;
  for (int l = 0; l < kBatchLanes; ++l) {
    PlantScales p;
    p.base_mass_scale = 1.0 + 0.01 * l;
    p.link_mass_scale.assign(n, 1.0 - 0.01 * l);
    p.link_inertia_scale.assign(n, 1.0 + 0.02 * l);
    b->plant.set(l, scaled(r, p));
    b->nominal.set(l, r);
    b->x[SpatialLaneBlock::kQuat][l] = 1.0;
    for (int i = 0; i < n; ++i) {
      b->x[SpatialLaneBlock::kJoints + i][l] = b->qr[i][l] = 0.3 + 0.1 * i + 0.01 * l;
      b->v[6 + i][l] = b->dqr[i][l] = 0.2 - 0.05 * i;
      b->tau[i][l] = 1.0;
    }
  }
  t.zero_momentum(*b);
  const SpatialLaneKernelTable::Kernel k = kernel == LaneKernel::accelerations   ? t.accelerations
                                           : kernel == LaneKernel::reduced_model ? t.reduced_model
                                                                                 : t.stage;
  for (auto _ : state) {
    k(*b);
    benchmark::DoNotOptimize(b->a[0][0]);
    benchmark::DoNotOptimize(b->C[0][0]);
    b->x[SpatialLaneBlock::kJoints][0] += 1e-9;
  }
  state.counters["per_sample"] =
      benchmark::Counter(kBatchLanes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// Kinematics and forward dynamics (the plant); kinematics, M and C (the controller's model); both.
#define FTCLAB_LANE_BENCH(target)                                                                          \
  BENCHMARK_CAPTURE(BM_LaneBatch, target##_kinematics_forward_dynamics, SimdTarget::target, LaneKernel::accelerations); \
  BENCHMARK_CAPTURE(BM_LaneBatch, target##_kinematics_reduced_model, SimdTarget::target, LaneKernel::reduced_model);    \
  BENCHMARK_CAPTURE(BM_LaneBatch, target##_stage, SimdTarget::target, LaneKernel::stage);
FTCLAB_LANE_BENCH(scalar)
FTCLAB_LANE_BENCH(avx2)
FTCLAB_LANE_BENCH(avx512)
#undef FTCLAB_LANE_BENCH

}  // namespace
}  // namespace ftclab

BENCHMARK_MAIN();
