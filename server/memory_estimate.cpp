#include "server/memory_estimate.hpp"

#include <algorithm>
#include <cstdio>

#include "core/controllers/registry.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/sim/metrics.hpp"
#include "core/util/error.hpp"

namespace ftclab::server {
namespace {

// glibc's malloc: a 16-byte header per block, rounded up to 16 bytes.
constexpr double kPerAllocation = 32;
// What every job holds whatever its size: the spec, its scenario, the
// simulator's state per thread, the store's statements.
constexpr double kPerJob = 4 << 20;
// A search record: its values, constraints and the details it keeps (the
// aggregate of its campaign), measured at about 0.8 KiB for tune (memory_estimate_test).
constexpr double kPerEvaluation = 1 << 10, kPerVariable = 24;
// A dispersion, per controller and once more: its values in the summary's
// worst cases and its correlations, and its field in the scenario copies.
constexpr double kPerDispersion = 2 << 10;
// A trace cell: the double of the run, its JSON value, about 22 characters of text.
constexpr double kPerTraceCell = 8 + 16 + 24;

double estimates_of(const CampaignSpec& spec) {
  std::size_t most = 0;
  for (const Contender& c : spec.controllers)
    if (const ControllerDescription* d = find_controller(c.type)) most = std::max(most, d->estimates.size());
  return static_cast<double>(most);
}

}  // namespace

MemoryEstimate campaign_memory(const CampaignSpec& spec, const std::string& prefix, long long samples) {
  const double n = static_cast<double>(samples >= 0 ? samples : spec.samples);
  const double d = static_cast<double>(spec.dispersions.size());
  const double c = static_cast<double>(spec.controllers.size());
  const double e = estimates_of(spec);
  // A finished sample: its outcome in its slot and again in the result
  // (whose vector may be twice the samples), its draw codes, its runs and
  // their estimates.
  const double per_sample = 3 * sizeof(SampleOutcome) + kPerAllocation + 8 * d + kPerAllocation +
                            c * (sizeof(RunRecord) + kPerAllocation + e * (sizeof(Estimate) + kPerAllocation));
  // A Latin hypercube's strata (4 bytes per sample and dimension); the
  // statistics of one controller: a column per metric and estimate, and
  // the ranks and orders of a correlation.
  const double sampler = spec.sampler == SamplerKind::lhs ? 4 * d * n : 0;
  const double statistics = 8 * n * (static_cast<double>(metric_names().size()) + e + 12);
  const double dispersions = kPerDispersion * d * (c + 1);
  // A sobol design's bootstrap keeps every resample's indices of one metric
  // (two per dispersion) at a time.
  const double bootstrap = spec.sensitivity.sobol() ? 16 * d * spec.sensitivity.bootstrap : 0;
  MemoryEstimate m;
  m.bytes = kPerJob + n * per_sample + sampler + statistics + dispersions + bootstrap;
  m.what = std::to_string(static_cast<long long>(n)) + " samples x " + bytes_text(per_sample) + " (" +
           std::to_string(spec.dispersions.size()) + " dispersions, " + std::to_string(spec.controllers.size()) +
           " controllers)" + (sampler > 0 ? " + the Latin hypercube's " + bytes_text(sampler) : "") +
           " + statistics " + bytes_text(statistics + dispersions + bootstrap);
  m.at = prefix + spec.samples_pointer();
  return m;
}

MemoryEstimate search_memory(long long evaluations, int variables, const std::string& evaluations_at,
                             const MemoryEstimate& campaign) {
  const double history = static_cast<double>(evaluations) * (kPerEvaluation + kPerVariable * variables);
  MemoryEstimate m;
  m.bytes = campaign.bytes + history;
  m.what = std::to_string(evaluations) + " evaluations kept, " + bytes_text(history) + ", + one campaign at a time: " +
           campaign.what;
  m.at = history > campaign.bytes ? evaluations_at : campaign.at;
  return m;
}

double trace_memory(long long rows, int columns) {
  return kPerJob + static_cast<double>(rows) * static_cast<double>(columns) * kPerTraceCell;
}

void check_job_memory(const MemoryEstimate& estimate, const Limits& limits) {
  if (!(estimate.bytes <= static_cast<double>(limits.max_job_memory)))
    throw SpecError(estimate.at, "the job would hold about " + bytes_text(estimate.bytes) + " of memory at its peak (" +
                                     estimate.what + "), this service takes at most " +
                                     bytes_text(static_cast<double>(limits.max_job_memory)) +
                                     " per job (--max-job-memory)");
}

std::string bytes_text(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (bytes >= 1024 && u < 4) {
    bytes /= 1024;
    ++u;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return buf;
}

}  // namespace ftclab::server
