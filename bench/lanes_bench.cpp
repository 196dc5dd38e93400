// SIMD lanes: one batch of 8 paper runs against the same 8 runs alone, per
// controller and instruction set (docs/performance.md). Each sample differs
// in its fault time and plant mass, as a campaign's do.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/loop/lane_simulate.hpp"
#include "core/reproduce/paper.hpp"

namespace {

using namespace ftclab;

std::vector<Scenario> paper_batch(const std::string& controller) {
  std::vector<Scenario> out;
  for (int l = 0; l < kBatchLanes; ++l) {
    Scenario s = paper_scenario("fault1", controller);
    s.faults[0].start = 3.0 + 0.5 * l;
    s.plant.base_mass_scale = 0.95 + 0.01 * l;
    out.push_back(s);
  }
  return out;
}

const std::string kControllers[] = {"aftc", "ntsmc", "ctc"};

// 8 lone runs (simulate(): the T = double kernels).
void BM_EightLoneRuns(benchmark::State& state) {
  const std::vector<Scenario> batch = paper_batch(kControllers[state.range(0)]);
  for (auto _ : state)
    for (const Scenario& s : batch) benchmark::DoNotOptimize(simulate(s));
  state.SetLabel(kControllers[state.range(0)]);
  state.counters["runs_per_s"] = benchmark::Counter(kBatchLanes, benchmark::Counter::kIsIterationInvariantRate);
}

// One batch of 8 lanes on a target (0 scalar, 1 sse2, 2 avx2, 3 avx512).
void BM_OneBatchOfEight(benchmark::State& state) {
  const auto target = static_cast<SimdTarget>(state.range(1));
  if (!simd_target_available(target)) {
    state.SkipWithError("target not available on this CPU");
    return;
  }
  const std::vector<Scenario> batch = paper_batch(kControllers[state.range(0)]);
  std::vector<const Scenario*> pointers;
  for (const Scenario& s : batch) pointers.push_back(&s);
  for (auto _ : state) benchmark::DoNotOptimize(simulate_batch(pointers, {}, target));
  state.SetLabel(kControllers[state.range(0)] + " " + to_string(target));
  state.counters["runs_per_s"] = benchmark::Counter(kBatchLanes, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_EightLoneRuns)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OneBatchOfEight)->ArgsProduct({{0, 1, 2}, {0, 1, 2, 3}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
