// Speed of the simulation core: whole paper runs (20 s at 1 ms, one thread;
// the lane kernels' stages are in lanes_bench.cpp).
#include <benchmark/benchmark.h>

#include "core/controllers/registry.hpp"
#include "core/reproduce/paper.hpp"

namespace ftclab {
namespace {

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
