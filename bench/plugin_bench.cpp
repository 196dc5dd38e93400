// Cost of a controller behind the plugin ABI: the paper's fault-2 run (20 s at
// 1 ms, one thread) with the built-in CTC law and with the same law compiled
// as a plugin (tests/plugins/ctc_plugin.c: plugin_ctc, equal to ctc to 1e-12).
// The difference is the ABI's price per call: the row-major copies of M and C,
// the input struct and an indirect call the compiler cannot inline.
#include <benchmark/benchmark.h>

#include "core/plugins/plugin_loader.hpp"
#include "core/reproduce/paper.hpp"

namespace ftclab {
namespace {

void BM_PaperRunCtc(benchmark::State& state, const char* controller) {
  const Scenario s = paper_scenario("fault2", controller);
  for (auto _ : state) {
    SimResult r = simulate(s);
    benchmark::DoNotOptimize(r.metrics.max_error_after_settle);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_PaperRunCtc, built_in, "ctc")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperRunCtc, plugin, "plugin_ctc")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ftclab

int main(int argc, char** argv) {
  ftclab::load_controller_plugins({FTCLAB_BENCH_CTC_PLUGIN});
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
