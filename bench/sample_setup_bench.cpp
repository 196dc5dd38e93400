// The per-sample setup of a campaign: sample i's scenario from its draw codes,
// through the typed setters (SampleBuilder::build: the parsed scenario copied,
// the draws set, one validate) against the JSON route it replaced (the
// campaign document copied, the draws set by JSON Pointer, the whole document
// parsed again: for a URDF robot, the XML too). Planar: the paper robot with
// the paper campaign's dispersions; URDF: the 7-joint arm with
// arm7_campaign.json's.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/sample_builder.hpp"
#include "core/montecarlo/sampling.hpp"
#include "core/scenario/scenario_json.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

CampaignSpec load(const char* file) { return campaign_from_json(load_campaign_document(FTCLAB_EXAMPLES_DIR + std::string(file))); }

const CampaignSpec& campaign(int which) {
  static const CampaignSpec planar = load("/mc/paper-robustness.json");
  static const CampaignSpec urdf = load("/robots/arm7_campaign.json");
  return which == 0 ? planar : urdf;
}

// The first samples' draw codes (at most 64), cycled through.
std::vector<std::vector<double>> codes_of(const CampaignSpec& spec) {
  const Sampler sampler = campaign_sampler(spec);
  const long long n = std::min<long long>(64, spec.samples);
  std::vector<std::vector<double>> out(static_cast<std::size_t>(n), std::vector<double>(spec.dispersions.size()));
  for (long long i = 0; i < n; ++i) draw_sample(spec, sampler, i, out[static_cast<std::size_t>(i)].data());
  return out;
}

void BM_SampleTypedSetters(benchmark::State& state) {
  const CampaignSpec& spec = campaign(static_cast<int>(state.range(0)));
  const SampleBuilder builder(spec);
  const auto codes = codes_of(spec);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(builder.build(codes[i++ % codes.size()].data(), 12345));
  state.SetLabel(state.range(0) == 0 ? "planar paper campaign" : "7-joint URDF arm7 campaign");
}

void BM_SampleJsonRoute(benchmark::State& state) {
  const CampaignSpec& spec = campaign(static_cast<int>(state.range(0)));
  const auto codes = codes_of(spec);
  std::size_t i = 0;
  for (auto _ : state) {
    const double* c = codes[i++ % codes.size()].data();
    json doc = spec.scenario;
    for (std::size_t d = 0; d < spec.dispersions.size(); ++d)
      set_by_pointer(doc, spec.dispersions[d].path, draw_json(spec.dispersions[d], c[d]));
    if (spec.draws_noise_seed()) doc["simulation"]["seed"] = 12345;
    benchmark::DoNotOptimize(scenario_from_json(doc));
  }
  state.SetLabel(state.range(0) == 0 ? "planar paper campaign" : "7-joint URDF arm7 campaign");
}

BENCHMARK(BM_SampleTypedSetters)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SampleJsonRoute)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ftclab

BENCHMARK_MAIN();
