// Speed of the simulation core: one dynamics + controller evaluation (the
// work of one RK4 stage) and whole paper runs (20 s at 1 ms, one thread).
#include <benchmark/benchmark.h>

#include "core/controllers/registry.hpp"
#include "core/dynamics/dynamics.hpp"
#include "core/reproduce/paper.hpp"

namespace ftclab {
namespace {

// One stage as the simulator does it for the paper robot with the AFTC law:
// trig, D, M, C, control law, h, and the forward solve.
void BM_StageEvaluation(benchmark::State& state) {
  using D2 = Dims<2>;
  const DynamicsModel<2> model(make_robot_model(RobotParams{}));
  const auto aftc = make_controller<2>(Scenario{}.controller, 2);  // the default controller
  PlantScratch<2> plant;
  ControlInput<2> in;
  ControllerState x(aftc->state_size()), dx(aftc->state_size());
  aftc->initial_state(x);
  D2::VecQ q(0.01, 0.3, 0.9), dq(0.0, 0.2, -0.1), ddq;
  D2::VecN tau;
  in.qd << 0.31, 0.95;
  in.dqd << 0.6, 0.1;
  in.ddqd << -0.1, -0.3;
  for (auto _ : state) {
    in.qr = q.tail<2>();
    in.dqr = dq.tail<2>();
    body_trig<2>(q, plant.trig);
    inertia_matrix<2>(model, plant.trig, plant.D);
    reduced_inertia<2>(plant.D, plant.M);
    in.M = plant.M;
    christoffel<2>(model, plant.trig, plant.D, in.dqr, in.C);
    aftc->compute(in, x, tau, dx);
    bias_vector<2>(model, plant.trig, dq, plant.h);
    solve_accelerations<2>(plant.D, plant.M, plant.h, tau, ddq);
    benchmark::DoNotOptimize(ddq);
    benchmark::DoNotOptimize(dx);
    q[1] += 1e-9;  // a new state each time: no loop-invariant hoisting
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StageEvaluation);

void BM_PaperRun(benchmark::State& state) {
  const std::string& controller = paper_controllers().at(static_cast<std::size_t>(state.range(0)));
  const Scenario s = paper_scenario("fault2", controller);
  for (auto _ : state) {
    SimResult r = simulate(s);
    benchmark::DoNotOptimize(r.metrics.max_error_after_settle);
  }
  state.SetLabel(controller);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PaperRun)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);  // the paper's three laws

}  // namespace
}  // namespace ftclab

BENCHMARK_MAIN();
