// A campaign with "sensitivity": {"method": "sobol"}: the spec's rules (the
// derived sample count, what is refused), the design's rows (A, B and A_B^(i)
// share every coordinate but the ones they should), the summary's indices
// against the Ishigami closed forms through the whole campaign (a synthetic
// simulator whose metric is the Ishigami function of three dispersed
// fields), thread-count independence, the block column and replay.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "core/montecarlo/results.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/montecarlo/sampling.hpp"
#include "core/montecarlo/sobol.hpp"
#include "tests/montecarlo_fixtures.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// Three phases uniform on (-pi, pi) (the Ishigami inputs), a constant
// dispersion (no column of the design) and a choice.
json ishigami_campaign(long long base_samples, const char* sampler = "sobol") {
  json doc = {{"scenario", testing::short_scenario()}, {"controllers", {"aftc"}}, {"seed", 3}, {"sampler", sampler}};
  doc["dispersions"] = json::parse(R"([
    {"path": "/reference/phase/0", "distribution": "uniform", "low": -3.141592653589793, "high": 3.141592653589793},
    {"path": "/plant/base_mass_scale", "distribution": "constant", "value": 1.0},
    {"path": "/reference/phase/1", "distribution": "uniform", "low": -3.141592653589793, "high": 3.141592653589793},
    {"path": "/disturbance/phase/0", "distribution": "uniform", "low": -3.141592653589793, "high": 3.141592653589793}
  ])");
  doc["sensitivity"] = {{"method", "sobol"}, {"base_samples", base_samples}, {"bootstrap", 100}};
  return doc;
}

SimResult ishigami_run(const Scenario& s, const SimOptions&) {
  const double x1 = s.reference.phase[0], x2 = s.reference.phase[1], x3 = s.disturbance.phase[0];
  SimResult r;
  r.metrics.max_error_after_settle = std::sin(x1) + 7 * std::sin(x2) * std::sin(x2) + 0.1 * std::pow(x3, 4) * std::sin(x1);
  r.metrics.success = r.metrics.max_error_after_settle < 3.5;
  return r;
}

TEST(SobolCampaign, SamplesAreDerivedFromTheDesign) {
  const CampaignSpec spec = campaign_from_json(ishigami_campaign(10));
  EXPECT_EQ(spec.samples, 10 * (3 + 2));  // the constant dispersion is no column
  EXPECT_EQ(sobol_columns(spec), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(sobol_block_name(spec, 0), "A");
  EXPECT_EQ(sobol_block_name(spec, 1), "B");
  EXPECT_EQ(sobol_block_name(spec, 3), "AB2");
  EXPECT_EQ(campaign_from_json(campaign_to_json(spec)).samples, 50);  // the normalised document reads back
  json doc = ishigami_campaign(10);
  doc["samples"] = 50;
  EXPECT_EQ(campaign_from_json(doc).samples, 50);
  doc["samples"] = 60;
  EXPECT_EQ(testing::spec_error(doc).path(), "/samples");
  json spearman = testing::short_campaign();
  spearman["sensitivity"] = {{"method", "spearman"}, {"base_samples", 10}};
  EXPECT_EQ(testing::spec_error(spearman).path(), "/sensitivity/base_samples");
  spearman["sensitivity"] = {{"method", "spearman"}};
  EXPECT_EQ(campaign_from_json(spearman).samples, 24);
  json stop = ishigami_campaign(10);
  stop["stop"] = {{"ci_halfwidth", 0.05}};
  EXPECT_EQ(testing::spec_error(stop).path(), "/stop/ci_halfwidth");
  json constant_only = ishigami_campaign(10);
  constant_only["dispersions"] = json::array({constant_only["dispersions"][1]});
  EXPECT_EQ(testing::spec_error(constant_only).path(), "/sensitivity/method");
  json too_many = ishigami_campaign(kMaxSamples / 4);
  EXPECT_EQ(testing::spec_error(too_many).path(), "/sensitivity/base_samples");
}

TEST(SobolCampaign, BlocksShareTheirBaseRowsCoordinates) {
  const CampaignSpec spec = campaign_from_json(ishigami_campaign(8));
  const Sampler sampler = campaign_sampler(spec);
  const std::vector<int> columns = sobol_columns(spec);
  for (long long k = 0; k < 8; ++k) {
    std::vector<std::vector<double>> codes(5, std::vector<double>(4));
    for (int b = 0; b < 5; ++b) {
      EXPECT_EQ(sobol_design_row(spec, k * 5 + b).base_row, k);
      EXPECT_EQ(sobol_design_row(spec, k * 5 + b).block, b);
      draw_sample(spec, sampler, k * 5 + b, codes[b].data());
    }
    for (int d : columns) EXPECT_NE(codes[kSobolBlockA][d], codes[kSobolBlockB][d]);
    for (std::size_t m = 0; m < columns.size(); ++m)
      for (int d = 0; d < 4; ++d)
        EXPECT_EQ(codes[2 + m][d], d == columns[m] ? codes[kSobolBlockB][d] : codes[kSobolBlockA][d]) << k << " " << m;
  }
}

TEST(SobolCampaign, SummaryIndicesMatchIshigamiClosedForms) {
  const CampaignSpec spec = campaign_from_json(ishigami_campaign(4096));
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.simulator = two.simulator = ishigami_run;
  const CampaignResult a = run_campaign(spec, one), b = run_campaign(spec, two);
  ASSERT_EQ(a.samples.size(), 4096u * 5);
  json sa = summary_json(a), sb = summary_json(b);
  EXPECT_EQ(sa["sobol"], sb["sobol"]);  // any thread count
  const json& s = sa["sobol"]["aftc"]["max_error_after_settle"];
  const double p4 = std::pow(M_PI, 4), p8 = std::pow(M_PI, 8);
  const double v = 49.0 / 8 + 0.1 * p4 / 5 + 0.01 * p8 / 18 + 0.5, v1 = 0.5 * std::pow(1 + 0.1 * p4 / 5, 2);
  const double v13 = 8 * 0.01 * p8 / 225;
  const char* paths[] = {"/reference/phase/0", "/reference/phase/1", "/disturbance/phase/0"};
  const double first[] = {v1 / v, 49.0 / 8 / v, 0}, total[] = {(v1 + v13) / v, 49.0 / 8 / v, v13 / v};
  EXPECT_EQ(s["rows"], 4096);
  EXPECT_EQ(s["rows_left_out"], 0);
  for (int i = 0; i < 3; ++i) {
    const json& x = s[paths[i]];
    EXPECT_NEAR(x["first"].get<double>(), first[i], 0.01) << paths[i];
    EXPECT_NEAR(x["total"].get<double>(), total[i], 0.01) << paths[i];
    EXPECT_LE(x["first_ci95"][0].get<double>(), x["first"].get<double>());
    EXPECT_GE(x["total_ci95"][1].get<double>(), x["total"].get<double>());
  }
  EXPECT_FALSE(s.contains("/plant/base_mass_scale"));
  EXPECT_NEAR(s["sum_first"].get<double>(), first[0] + first[1], 0.02);
  ASSERT_TRUE(sa["sobol"]["aftc"].contains("success"));
}

TEST(SobolCampaign, RowsNameTheirBlockAndReplay) {
  const CampaignSpec spec = campaign_from_json(ishigami_campaign(4));
  RunOptions options;
  options.simulator = ishigami_run;
  const CampaignResult r = run_campaign(spec, options);
  const std::string csv = samples_csv(r);
  EXPECT_EQ(csv.rfind("sample,controller,block,/reference/phase/0,", 0), 0u);
  EXPECT_NE(csv.find("\n7,aftc,AB0,"), std::string::npos);  // base row 1, block 2: the first column (dispersion 0) from B
  EXPECT_NE(csv.find("\n8,aftc,AB2,"), std::string::npos);  // block 3: dispersion 2 (1 is constant)
  EXPECT_NE(csv.find("\n19,aftc,AB3,"), std::string::npos);
  const Sampler sampler = campaign_sampler(spec);
  for (long long i : {0LL, 6LL, 19LL}) {
    const SampleOutcome replayed = run_sample(spec, sampler, i, {}, ishigami_run);
    EXPECT_EQ(sample_csv_rows(spec, replayed), sample_csv_rows(spec, r.samples[static_cast<std::size_t>(i)]));
    EXPECT_EQ(sample_json(spec, replayed)["block"], sobol_block_name(spec, static_cast<int>(i % 5)));
  }
  // A base row with a diverged run (NaN error) is left out of the indices, and counted.
  RunOptions failing;
  failing.simulator = [](const Scenario& s, const SimOptions& o) {
    SimResult res = ishigami_run(s, o);
    if (std::abs(s.disturbance.phase[0]) > 3.0) res.metrics.max_error_after_settle = NAN;  // diverged
    return res;
  };
  const json sobol = summary_json(run_campaign(campaign_from_json(ishigami_campaign(200, "random")), failing))["sobol"];
  const json& m = sobol["aftc"]["max_error_after_settle"];
  EXPECT_GT(m["rows_left_out"].get<long long>(), 0);
  EXPECT_EQ(m["rows"].get<long long>() + m["rows_left_out"].get<long long>(), 200);
}

}  // namespace
}  // namespace ftclab
