// Monte-Carlo throughput: paper runs (20 s at 1 ms, AFTC, the fault-2
// scenario) per second of wall time, for each thread count, and the parallel
// efficiency against one thread of the same variant:
//   efficiency(T) = runs_per_s(T) / (T * runs_per_s(1)).
// Variants (second argument): 0 the paper scenario as it is (every sample the
// same run), 1 with the paper-robustness dispersions (fault magnitudes and
// times, disturbance, plant mass scales: a plant unlike the nominal model
// costs a second inertia matrix per stage, so these runs are slower).
// Thread counts: FTCLAB_BENCH_THREADS="1,2,4" (default "1,2"); the 1-thread
// case always runs first, since the efficiencies are relative to it.
// Samples per iteration: FTCLAB_BENCH_SAMPLES (default 128).
// On a shared machine the wall-time efficiency also measures the other
// processes; cpu_efficiency = cpu_ms_per_run(1) / cpu_ms_per_run(T), from the
// CPU time of all the process's threads, is what the runner itself costs in
// parallel (load imbalance and OpenMP waiting count as CPU time, preemption
// by other processes does not).
#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/reproduce/paper.hpp"
#include "core/scenario/scenario_json.hpp"

namespace ftclab {
namespace {

double g_one_thread_rate[2] = {0.0, 0.0};  // runs/s with one thread per variant, set by the first benchmark
double g_one_thread_cpu[2] = {0.0, 0.0};   // CPU ms per run with one thread per variant

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

CampaignSpec bench_spec(long long samples, bool dispersed = true) {
  nlohmann::json doc = {{"scenario", scenario_to_json(paper_scenario("fault2"))},
                        {"controllers", {paper_controllers().front()}},
                        {"samples", samples},
                        {"seed", 42}};
  doc["dispersions"] = nlohmann::json::parse(R"([
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/faults/1/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/faults/0/start", "distribution": "uniform", "low": 1, "high": 15},
    {"path": "/faults/1/start", "distribution": "uniform", "low": 1, "high": 15},
    {"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5},
    {"path": "/disturbance/amplitude/1", "distribution": "uniform", "low": 0, "high": 0.5},
    {"path": "/plant/base_mass_scale", "distribution": "normal", "mean": 1, "std": 0.05, "low": 0.8, "high": 1.2},
    {"path": "/plant/link_mass_scale/0", "distribution": "normal", "mean": 1, "std": 0.05, "low": 0.8, "high": 1.2}
  ])");
  if (!dispersed) doc["dispersions"] = nlohmann::json::array();
  return campaign_from_json(doc);
}

void BM_PaperCampaign(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int variant = static_cast<int>(state.range(1));
  const char* env = std::getenv("FTCLAB_BENCH_SAMPLES");
  const CampaignSpec spec = bench_spec(env ? std::atoll(env) : 128, variant == 1);
  RunOptions options;
  options.threads = threads;
  long long runs = 0;
  double seconds = 0.0, cpu = 0.0;
  for (auto _ : state) {
    const double cpu0 = process_cpu_seconds();
    const CampaignResult r = run_campaign(spec, options);
    cpu += process_cpu_seconds() - cpu0;
    runs += r.runs();
    seconds += r.wall_s;
    if (r.errors() > 0) state.SkipWithError("a run failed");
  }
  const double rate = seconds > 0 ? static_cast<double>(runs) / seconds : 0.0;
  const double cpu_ms_per_run = runs > 0 ? 1e3 * cpu / static_cast<double>(runs) : 0.0;
  if (threads == 1) {
    g_one_thread_rate[variant] = rate;
    g_one_thread_cpu[variant] = cpu_ms_per_run;
  }
  state.counters["cpu_ms_per_run"] = cpu_ms_per_run;
  if (g_one_thread_cpu[variant] > 0 && cpu_ms_per_run > 0)
    state.counters["cpu_efficiency"] = g_one_thread_cpu[variant] / cpu_ms_per_run;
  state.counters["runs_per_s"] = rate;
  state.counters["threads"] = threads;
  if (g_one_thread_rate[variant] > 0) state.counters["efficiency"] = rate / (threads * g_one_thread_rate[variant]);
  state.SetLabel(variant == 1 ? "dispersed" : "paper");
  state.SetItemsProcessed(runs);
}

// The runner's own cost per sample (draw, set the JSON Pointers, parse and
// validate the scenario, store the row) with a simulator that does nothing.
void BM_RunnerOverheadPerSample(benchmark::State& state) {
  const CampaignSpec spec = bench_spec(4096);
  RunOptions options;
  options.threads = 1;
  options.simulator = [](const Scenario&, const SimOptions&) { return SimResult{}; };
  for (auto _ : state) benchmark::DoNotOptimize(run_campaign(spec, options).samples.size());
  state.SetItemsProcessed(state.iterations() * spec.samples);
}
BENCHMARK(BM_RunnerOverheadPerSample)->Unit(benchmark::kMillisecond);

std::vector<int> thread_counts() {
  std::vector<int> counts{1};
  const char* env = std::getenv("FTCLAB_BENCH_THREADS");
  std::stringstream list(env ? env : "1,2");
  for (std::string item; std::getline(list, item, ',');) {
    const int t = std::atoi(item.c_str());
    if (t > 1) counts.push_back(t);
  }
  return counts;
}

}  // namespace
}  // namespace ftclab

int main(int argc, char** argv) {
  for (int variant : {0, 1})
    for (int t : ftclab::thread_counts())
      benchmark::RegisterBenchmark("BM_PaperCampaign", ftclab::BM_PaperCampaign)
          ->Args({t, variant})
          ->ArgNames({"threads", "dispersed"})
          ->UseRealTime()
          ->MinTime(2.0)
          ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
