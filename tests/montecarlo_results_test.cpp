// Outputs: the samples.csv format, the summary's statistics against values
// computed here from a synthetic simulator with known behaviour, and atomic
// writing.
#include "core/montecarlo/results.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/montecarlo/statistics.hpp"
#include "tests/montecarlo_fixtures.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// max_error_after_settle = 1 - effectiveness of fault 0 (+0.1 for CTC),
// success when that error is below 0.5; samples whose start is above 1.4 diverge.
SimResult synthetic(const Scenario& s, const SimOptions&) {
  SimResult r;
  const double e = 1.0 - s.faults[0].effectiveness + (s.controller.type == "ctc" ? 0.1 : 0.0);
  r.metrics.diverged = s.faults[1].start > 1.4;
  r.metrics.max_error_after_settle = r.metrics.diverged ? Metrics::kNaN : e;
  r.metrics.success = !r.metrics.diverged && e < 0.5;
  r.metrics.max_torque = 10 * s.disturbance.amplitude[0];
  return r;
}

CampaignResult synthetic_campaign(int samples) {
  const CampaignSpec spec = campaign_from_json(testing::short_campaign(samples));
  RunOptions options;
  options.threads = 2;
  options.simulator = synthetic;
  return run_campaign(spec, options);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(SamplesCsv, HeaderAndRows) {
  const CampaignResult r = synthetic_campaign(5);
  const std::string csv = samples_csv(r);
  const auto rows = lines(csv);
  ASSERT_EQ(rows.size(), 1u + 5 * 2);
  std::string expected = "sample,controller,/faults/0/effectiveness,/faults/1/start,/disturbance/amplitude/0,"
                         "/plant/base_mass_scale,/simulation/seed";
  for (const std::string& m : metric_names()) expected += "," + m;
  // The estimate columns: the union over the campaign's controllers (AFTC's; CTC has none), named and ordered as ever.
  const std::vector<std::string> estimates = {"b_hat_final", "k_hat_final", "effectiveness_estimate_final"};
  for (const std::string& m : estimates) expected += "," + m;
  EXPECT_EQ(rows[0], expected + ",error");
  EXPECT_NE(rows[0].find(",success,b_hat_final,k_hat_final,effectiveness_estimate_final,error"), std::string::npos);
  EXPECT_EQ(rows[1].rfind("0,aftc,", 0), 0u);
  EXPECT_EQ(rows[2].rfind("0,ctc,", 0), 0u);
  EXPECT_EQ(rows[9].rfind("4,aftc,", 0), 0u);
  // Values read back exactly; booleans as words; undefined values empty.
  const SampleOutcome& s = r.samples[0];
  std::vector<std::string> f;
  std::stringstream row(rows[1]);
  for (std::string x; std::getline(row, x, ',');) f.push_back(x);
  if (rows[1].back() == ',') f.push_back("");
  ASSERT_EQ(f.size(), 2 + 4 + 1 + metric_names().size() + estimates.size() + 1);
  EXPECT_EQ(std::stod(f[2]), s.codes[0]);
  EXPECT_EQ(std::stoull(f[6]), s.noise_seed);
  std::vector<std::string> columns = metric_names();
  columns.insert(columns.end(), estimates.begin(), estimates.end());
  const auto col = [&](const std::string& name) {
    return f[7 + (std::find(columns.begin(), columns.end(), name) - columns.begin())];
  };
  EXPECT_EQ(std::stod(col("max_torque")), s.runs[0].metrics.max_torque);
  EXPECT_EQ(col("diverged"), s.runs[0].metrics.diverged ? "true" : "false");
  EXPECT_EQ(col("b_hat_final"), "");  // NaN
  EXPECT_EQ(f.back(), "");           // no error
  // The CTC row leaves AFTC's estimate cells empty.
  const std::string ctc_tail = rows[2].substr(rows[2].size() - 4);
  EXPECT_EQ(ctc_tail, ",,,,");
}

TEST(SamplesCsv, ControllersWithoutEstimatesHaveNoEstimateColumns) {
  const CampaignSpec spec = campaign_from_json({{"samples", 1}, {"controllers", {"ctc", "pd"}}});
  const std::string header = samples_csv_header(spec);
  EXPECT_EQ(header.find("b_hat_final"), std::string::npos);
  EXPECT_NE(header.find(",success,error\n"), std::string::npos);
}

TEST(SamplesCsv, ErrorsAreQuotedAndTheirMetricsEmpty) {
  CampaignSpec spec = campaign_from_json({{"samples", 1}, {"noise_seed", "scenario"}});
  SampleOutcome s;
  s.index = 0;
  s.runs.resize(1);
  s.runs[0].metrics.iae = 3.0;
  s.runs[0].error = "bad, very \"bad\"\nindeed";
  const std::string rows = sample_csv_rows(spec, s);
  std::string expected = "0,aftc";
  for (std::size_t m = 0; m < metric_names().size() + 3; ++m) expected += ",";  // + AFTC's 3 estimates
  EXPECT_EQ(rows, expected + ",\"bad, very \"\"bad\"\"\nindeed\"\n");
  EXPECT_EQ(sample_json(spec, s)["runs"][0]["metrics"], nullptr);
  EXPECT_EQ(sample_json(spec, s)["runs"][0]["error"], s.runs[0].error);
}

TEST(SamplesCsv, ChoiceValuesAsWritten) {
  json doc = {{"samples", 6}, {"noise_seed", "scenario"}, {"scenario", testing::short_scenario()}};
  doc["dispersions"] = {{{"path", "/faults/0/kind"}, {"distribution", "choice"}, {"values", {"step", "intermittent"}}},
                        {{"path", "/faults/0/actuator"}, {"distribution", "choice"}, {"values", {0, 1}}}};
  const CampaignSpec spec = campaign_from_json(doc);
  RunOptions options;
  options.simulator = synthetic;
  const CampaignResult r = run_campaign(spec, options);
  for (const SampleOutcome& s : r.samples) {
    const std::string row = sample_csv_rows(spec, s);
    const std::string kind = s.codes[0] == 0 ? "step" : "intermittent";
    EXPECT_EQ(row.rfind(std::to_string(s.index) + ",aftc," + kind + "," + (s.codes[1] == 0 ? "0" : "1") + ",", 0), 0u)
        << row;
    EXPECT_EQ(sample_values_json(spec, s)["/faults/0/kind"], kind);
  }
}

TEST(Summary, StatisticsMatchTheSyntheticTruth) {
  const CampaignResult r = synthetic_campaign(300);
  const json s = summary_json(r);
  EXPECT_EQ(s["samples_run"], 300);
  EXPECT_EQ(s["samples_requested"], 300);
  EXPECT_EQ(s["runs"], 600);
  EXPECT_EQ(s["partial"], false);
  EXPECT_EQ(s["termination"], "completed");
  EXPECT_EQ(s["spec"], campaign_to_json(r.spec));
  EXPECT_GT(s["sims_per_second"].get<double>(), 0);

  // Truth from the draws: effectiveness U(0.2, 1) is code 0, start U(0.2, 1.5) code 1.
  long long successes = 0, diverged = 0;
  std::vector<double> errors;
  for (const SampleOutcome& x : r.samples) {
    const bool div = x.codes[1] > 1.4;
    diverged += div;
    successes += !div && 1 - x.codes[0] < 0.5;
    errors.push_back(div ? NAN : 1 - x.codes[0]);
  }
  const json& a = s["controllers"]["aftc"];
  EXPECT_EQ(a["runs"], 300);
  EXPECT_EQ(a["errors"], 0);
  EXPECT_EQ(a["diverged"], diverged);
  EXPECT_EQ(a["successes"], successes);
  EXPECT_DOUBLE_EQ(a["success_rate"].get<double>(), successes / 300.0);
  const Interval ci = wilson_interval(successes, 300);
  EXPECT_EQ(a["success_ci95"], json({ci.lo, ci.hi}));
  const Describe d = describe(errors);
  const json& e = a["metrics"]["max_error_after_settle"];
  EXPECT_EQ(e["count"], 300 - diverged);
  EXPECT_EQ(e["nan"], diverged);
  EXPECT_DOUBLE_EQ(e["mean"].get<double>(), d.mean);
  EXPECT_DOUBLE_EQ(e["p95"].get<double>(), d.p95);
  EXPECT_DOUBLE_EQ(e["cvar95"].get<double>(), d.cvar95);
  EXPECT_LE(e["max"].get<double>(), 0.8);
  EXPECT_EQ(a["metrics"]["success"]["mean"].get<double>(), successes / 300.0);  // booleans as 0/1
  EXPECT_EQ(a["metrics"]["b_hat_final"]["count"], 0);
  EXPECT_EQ(a["metrics"]["b_hat_final"]["mean"], nullptr);

  // Worst: first the diverged samples (by index), then the largest errors.
  const json& worst = a["worst"];
  ASSERT_EQ(worst.size(), 10u);
  std::vector<std::pair<double, long long>> ranked;  // (key, index): diverged first
  for (const SampleOutcome& x : r.samples) ranked.push_back({x.codes[1] > 1.4 ? 2.0 : 1 - x.codes[0], x.index});
  std::sort(ranked.begin(), ranked.end(), [](auto p, auto q) { return p.first != q.first ? p.first > q.first : p.second < q.second; });
  for (int k = 0; k < 10; ++k) EXPECT_EQ(worst[k]["sample"], ranked[k].second) << k;
  EXPECT_EQ(worst[0]["values"]["/faults/0/effectiveness"], r.samples[ranked[0].second].codes[0]);
  EXPECT_TRUE(worst[0]["values"].contains("/simulation/seed"));

  // Sensitivity: the error falls with effectiveness exactly (rank correlation -1),
  // the torque rises with the disturbance exactly, and is unrelated to the mass scale.
  const json& sens = a["sensitivity"];
  EXPECT_DOUBLE_EQ(sens["/faults/0/effectiveness"]["max_error_after_settle"].get<double>(), -1.0);
  EXPECT_GT(sens["/faults/0/effectiveness"]["success"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(sens["/disturbance/amplitude/0"]["max_torque"].get<double>(), 1.0);
  EXPECT_LT(std::abs(sens["/plant/base_mass_scale"]["max_torque"].get<double>()), 0.2);
  EXPECT_EQ(sens["/faults/0/effectiveness"]["control_energy"], nullptr);  // constant 0: undefined

  // Robustness map over effectiveness (x) and start (y): 12 x 12 bins that
  // count every sample once; bins below effectiveness 0.5 never succeed.
  const json& map = a["robustness_map"];
  EXPECT_EQ(map["x"]["path"], "/faults/0/effectiveness");
  EXPECT_EQ(map["y"]["path"], "/faults/1/start");
  EXPECT_EQ(map["x"]["edges"].size(), 13u);
  EXPECT_DOUBLE_EQ(map["x"]["edges"][0].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(map["x"]["edges"][12].get<double>(), 1.0);
  ASSERT_EQ(map["bins"].size(), 12u);
  long long counted = 0, counted_successes = 0;
  for (int i = 0; i < 12; ++i) {
    ASSERT_EQ(map["bins"][i].size(), 12u);
    for (int k = 0; k < 12; ++k) {
      const json& b = map["bins"][i][k];
      counted += b["count"].get<long long>();
      counted_successes += b["successes"].get<long long>();
      const double x_hi = map["x"]["edges"][i + 1].get<double>();
      if (x_hi <= 0.5) {
        EXPECT_EQ(b["successes"], 0) << i << "," << k;
      }
      if (b["count"] == 0) {
        EXPECT_EQ(b["rate"], nullptr);
      }
    }
  }
  EXPECT_EQ(counted, 300);
  EXPECT_EQ(counted_successes, successes);
  const auto& x0 = r.samples[0];
  const int bx = bin_index(x0.codes[0], 0.2, 1.0, 12, false), by = bin_index(x0.codes[1], 0.2, 1.5, 12, false);
  EXPECT_GE(map["bins"][bx][by]["count"].get<long long>(), 1);

  // Paired: AFTC's error is CTC's minus 0.1 on every non-diverged sample.
  ASSERT_EQ(s["paired"].size(), 1u);
  const json& p = s["paired"][0];
  EXPECT_EQ(p["a"], "aftc");
  EXPECT_EQ(p["b"], "ctc");
  EXPECT_EQ(p["common_samples"], 300);
  EXPECT_DOUBLE_EQ(p["max_error_after_settle"]["a_better"].get<double>(), (300.0 - diverged) / 300);
  EXPECT_DOUBLE_EQ(p["max_error_after_settle"]["ties"].get<double>(), diverged / 300.0);
  EXPECT_NEAR(p["max_error_after_settle"]["mean_difference"].get<double>(), -0.1, 1e-12);
  EXPECT_NEAR(p["max_error_after_settle"]["ci95"][0].get<double>(), -0.1, 1e-12);
  EXPECT_GE(p["success"]["a_only"].get<double>(), 0.05);
  EXPECT_EQ(p["success"]["b_only"], 0.0);
}

TEST(Summary, ItsSpecRunsTheSameCampaignAgain) {
  json doc = testing::short_campaign(16);
  doc["sampler"] = "lhs";
  doc["stop"] = {{"ci_halfwidth", 0.4}, {"check_every", 8}};
  const CampaignSpec spec = campaign_from_json(doc);
  RunOptions options;
  options.simulator = synthetic;
  const CampaignResult first = run_campaign(spec, options);
  const CampaignResult again = run_campaign(campaign_from_json(summary_json(first)["spec"]), options);
  EXPECT_EQ(samples_csv(again), samples_csv(first));
  EXPECT_EQ(again.termination, first.termination);
}

TEST(Summary, TableListsControllersInSpecOrder) {
  const json s = summary_json(synthetic_campaign(20));
  const auto t = lines(summary_table(s));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1].rfind("aftc ", 0), 0u);
  EXPECT_EQ(t[2].rfind("ctc ", 0), 0u);
}

TEST(Outputs, WrittenAtomicallyAndCompletely) {
  const auto dir = std::filesystem::temp_directory_path() / ("ftclab-results-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const CampaignResult r = synthetic_campaign(8);
  const json summary = write_campaign_outputs((dir / "out").string(), r);
  std::ifstream csv(dir / "out" / "samples.csv"), js(dir / "out" / "summary.json");
  std::stringstream c, j;
  c << csv.rdbuf();
  j << js.rdbuf();
  EXPECT_EQ(c.str(), samples_csv(r));
  EXPECT_EQ(json::parse(j.str()), summary);
  for (const auto& entry : std::filesystem::directory_iterator(dir / "out"))
    EXPECT_TRUE(entry.path().filename() == "samples.csv" || entry.path().filename() == "summary.json") << entry.path();
  // An output folder that cannot be created: an exception, nothing written.
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(write_campaign_outputs((dir / "file" / "out").string(), r), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "file" / "out"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ftclab
