// Speed of the spatial path on the 7-joint arm (examples/robots): the parts
// of one RK4 stage (the plant's kinematics and forward dynamics, the
// controller's kinematics and reduced model M, C, the AFTC law), the whole
// stage, and a 20-s, 1-ms AFTC run (examples/robots/arm7_fault.json), one thread.
#include <benchmark/benchmark.h>

#include "core/controllers/registry.hpp"
#include "core/dynamics/spatial_dynamics.hpp"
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

}  // namespace
}  // namespace ftclab

BENCHMARK_MAIN();
