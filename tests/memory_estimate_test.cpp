// The service's memory estimate (server/memory_estimate.hpp) against the
// peak of real runs: every heap allocation of this process is counted
// (operator new and delete replaced), and a campaign is run and summarised
// as a montecarlo job does (run_campaign, then summary_json). The estimate
// must bound the peak, and not by more than a factor that would refuse
// jobs the machine can hold.
#include <malloc.h>

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "core/montecarlo/results.hpp"
#include "core/montecarlo/runner.hpp"
#include "optimizer/tune.hpp"
#include "server/memory_estimate.hpp"
#include "tests/montecarlo_fixtures.hpp"

namespace {

std::atomic<long long> live{0}, peak{0};

// Every form of operator new goes through here (std::stable_sort's buffer
// takes the nothrow one, aligned types the aligned one), so that every delete
// frees what was counted.
void* counted_or_null(std::size_t n, std::size_t align = 0) {
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align)
                                              : std::malloc(n ? n : 1);
  if (!p) return nullptr;
  const long long now = live.fetch_add(static_cast<long long>(malloc_usable_size(p))) +
                        static_cast<long long>(malloc_usable_size(p));
  long long seen = peak.load();
  while (now > seen && !peak.compare_exchange_weak(seen, now)) {
  }
  return p;
}

void* counted(std::size_t n, std::size_t align = 0) {
  if (void* p = counted_or_null(n, align)) return p;
  throw std::bad_alloc();
}

void uncounted(void* p) {
  if (!p) return;
  live.fetch_sub(static_cast<long long>(malloc_usable_size(p)));
  std::free(p);
}

}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_or_null(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_or_null(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_or_null(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_or_null(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { uncounted(p); }
void operator delete[](void* p) noexcept { uncounted(p); }
void operator delete(void* p, std::size_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::size_t) noexcept { uncounted(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { uncounted(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { uncounted(p); }
void operator delete(void* p, std::align_val_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::align_val_t) noexcept { uncounted(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { uncounted(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { uncounted(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { uncounted(p); }

namespace ftclab::testing {
namespace {

// The peak heap above what was live before, of running and summarising `spec`.
double measured_peak(const CampaignSpec& spec, int threads) {
  const long long before = live.load();
  peak.store(before);
  {
    RunOptions o;
    o.threads = threads;
    const CampaignResult r = run_campaign(spec, o);
    const nlohmann::json summary = summary_json(r);
    EXPECT_EQ(r.errors(), 0);
    EXPECT_TRUE(summary.is_object());
  }
  return static_cast<double>(peak.load() - before);
}

// A campaign of very short runs whose memory is its samples.
json campaign_shape(int samples, int dispersions, const std::vector<std::string>& controllers, const char* sampler) {
  json doc = short_campaign(samples);
  doc["scenario"]["simulation"] = {{"duration", 0.004}, {"dt", 0.001}};
  doc["scenario"]["evaluation"] = {{"settle_time", 0.002}};
  doc["scenario"]["faults"] = json::array();
  for (int k = 0; k < std::max(dispersions, 1); ++k)
    doc["scenario"]["faults"].push_back({{"actuator", k % 2}, {"start", 1.0 + 0.001 * k}, {"effectiveness", 0.5}});
  doc["dispersions"] = json::array();
  for (int k = 0; k < dispersions; ++k)
    doc["dispersions"].push_back({{"path", "/faults/" + std::to_string(k) + "/effectiveness"},
                                  {"distribution", "uniform"}, {"low", 0.2}, {"high", 1.0}});
  doc["controllers"] = controllers;
  doc["sampler"] = sampler;
  return doc;
}

void expect_bounded(const json& doc, int threads = 1) {
  const CampaignSpec spec = campaign_from_json(doc);
  const server::MemoryEstimate e = server::campaign_memory(spec, "");
  const double measured = measured_peak(spec, threads);
  ::testing::Test::RecordProperty("measured_bytes", std::to_string(measured));
  ::testing::Test::RecordProperty("estimated_bytes", std::to_string(e.bytes));
  std::printf("measured %.4g bytes, estimated %.4g: %s\n", measured, e.bytes, e.what.c_str());
  EXPECT_LE(measured, e.bytes) << e.what;
  EXPECT_LE(e.bytes, 3 * measured) << e.what << "; measured " << measured;
}

TEST(MemoryEstimate, BoundsACampaignOfManySamples) {
  expect_bounded(campaign_shape(30'000, 2, {"aftc", "ctc", "ntsmc"}, "random"));
}

TEST(MemoryEstimate, BoundsACampaignOnTwoThreads) {  // each thread holds its own scenarios and batch
  expect_bounded(campaign_shape(30'000, 2, {"aftc", "ctc", "ntsmc"}, "random"), 2);
}

TEST(MemoryEstimate, BoundsACampaignOfManyDispersions) {
  expect_bounded(campaign_shape(600, 400, {"aftc", "ctc"}, "random"));
}

TEST(MemoryEstimate, BoundsALatinHypercube) {
  expect_bounded(campaign_shape(600, 400, {"ctc"}, "lhs"));
}

// A search keeps every evaluation: a tune of 8000 evaluations of very short
// runs, whose memory is its history.
TEST(MemoryEstimate, BoundsATuningSearch) {
  json campaign = campaign_shape(2, 1, {"aftc"}, "random");
  for (const char* key : {"samples", "controllers", "seed"}) campaign.erase(key);  // the tune's to set
  json doc = {{"campaign", campaign},
              {"controller", "aftc"},
              {"parameters", {{{"name", "k1"}, {"low", 0.01}, {"high", 5}, {"scale", "log"}}}},
              {"objective", {{"metric", "max_error_after_settle"}, {"aggregate", "mean"}}},
              {"algorithm", "GN_DIRECT_L"},
              {"max_evaluations", 8000},
              {"train_samples", 2},
              {"validation_samples", 4}};
  const TuneSpec spec = tune_from_json(doc);
  const server::MemoryEstimate e =
      server::search_memory(spec.evaluation_budget(), static_cast<int>(spec.parameters.size()), "/max_evaluations",
                            server::campaign_memory(spec.campaign, "/campaign", spec.validation_samples));
  const long long before = live.load();
  peak.store(before);
  long long evaluations = 0;
  {
    TuneOptions o;
    o.threads = 1;
    evaluations = tune(spec, o).search.evaluations();
  }
  const double measured = static_cast<double>(peak.load() - before);
  std::printf("measured %.4g bytes, estimated %.4g: %s\n", measured, e.bytes, e.what.c_str());
  ASSERT_GE(evaluations, 6000);  // the history is what is measured
  EXPECT_LE(measured, e.bytes) << e.what;
  EXPECT_LE(e.bytes, 3 * measured) << e.what << "; measured " << measured;
}

TEST(MemoryEstimate, RefusesWhatExceedsTheLimit) {
  const CampaignSpec spec = campaign_from_json(campaign_shape(1000, 4, {"aftc"}, "random"));
  server::Limits limits;
  const server::MemoryEstimate e = server::campaign_memory(spec, "");
  limits.max_job_memory = static_cast<long long>(e.bytes) + 1;
  EXPECT_NO_THROW(server::check_job_memory(e, limits));
  limits.max_job_memory = static_cast<long long>(e.bytes) - 1;
  try {
    server::check_job_memory(e, limits);
    ADD_FAILURE() << "not refused";
  } catch (const SpecError& err) {
    EXPECT_EQ(err.path(), "/samples");
    EXPECT_NE(std::string(err.message()).find("--max-job-memory"), std::string::npos) << err.message();
  }
}

}  // namespace
}  // namespace ftclab::testing
