// Controllers through the C plugin ABI: CTC re-implemented in a plugin gives
// the built-in CTC's metrics and trace to 1e-12 (so M, C, references and
// state reach it row-major and right), a stateful plugin law runs a campaign
// identically on 1 and 2 threads, a failing compute is that sample's error,
// and every broken plugin is refused with its reason.
#include <filesystem>

#include <gtest/gtest.h>

#include <cmath>

#include "core/controllers/registry.hpp"
#include "core/loop/lane_simulate.hpp"
#include "core/montecarlo/campaign_spec.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/montecarlo/statistics.hpp"
#include "core/plugins/plugin_loader.hpp"
#include "core/reproduce/paper.hpp"
#include "core/simd/simd_target.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

void load_good_plugin() {
  static const bool loaded = [] {
    load_controller_plugins({FTCLAB_PLUGIN_good});
    return true;
  }();
  (void)loaded;
}

std::string refusal(const char* path) {
  try {
    load_controller_plugins({path});
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "");
    return e.message();
  }
  return "(loaded)";
}

TEST(Plugins, RegistersItsControllersWithItsPathAsSource) {
  load_good_plugin();
  const ControllerDescription& c = controller_description("plugin_ctc");
  EXPECT_EQ(c.source, FTCLAB_PLUGIN_good);
  ASSERT_EQ(c.gains.size(), 2u);
  EXPECT_EQ(c.gains[1].name, "kp");
  EXPECT_TRUE(c.gains[1].log_scale);
  EXPECT_TRUE(c.states_from_law);
  EXPECT_NE(find_controller("plugin_pid"), nullptr);
}

TEST(Plugins, CtcThroughTheAbiEqualsTheBuiltInLaw) {
  load_good_plugin();
  for (const char* name : {"healthy", "fault1", "fault2"}) {
    Scenario built_in = paper_scenario(name, "ctc");
    Scenario plugin = built_in;
    plugin.controller = default_controller_params("plugin_ctc", plugin.n());
    SimOptions o;
    o.record_trace = true;
    const SimResult a = simulate(built_in, o), b = simulate(plugin, o);
    EXPECT_EQ(a.metrics.diverged, b.metrics.diverged) << name;
    for (std::size_t m = 0; m < metric_names().size(); ++m) {
      const double x = metric_value(a.metrics, m), y = metric_value(b.metrics, m);
      if (std::isnan(x)) EXPECT_TRUE(std::isnan(y)) << name << " " << metric_names()[m];
      else EXPECT_NEAR(x, y, 1e-12 * std::max(1.0, std::abs(x))) << name << " " << metric_names()[m];
    }
    ASSERT_EQ(a.trace.values.size(), b.trace.values.size());
    for (std::size_t k = 0; k < a.trace.values.size(); ++k)
      ASSERT_NEAR(a.trace.values[k], b.trace.values[k], 1e-12 * std::max(1.0, std::abs(a.trace.values[k]))) << name;
  }
}

TEST(Plugins, StatefulPluginCampaignIsTheSameOnOneAndTwoThreads) {
  load_good_plugin();
  nlohmann::json doc = {{"samples", 8}, {"seed", 4}, {"controllers", {"plugin_pid", "aftc"}}};
  doc["scenario"] = {{"simulation", {{"duration", 2.0}, {"dt", 0.002}}}, {"evaluation", {{"settle_time", 1.0}}},
                     {"faults", {{{"actuator", 0}, {"start", 0.5}, {"effectiveness", 0.6}}}}};
  doc["dispersions"] = {{{"path", "/faults/0/effectiveness"}, {"distribution", "uniform"}, {"low", 0.3}, {"high", 1.0}}};
  CampaignSpec spec = campaign_from_json(doc);
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const CampaignResult a = run_campaign(spec, one), b = run_campaign(spec, two);
  EXPECT_EQ(samples_csv(a), samples_csv(b));
  EXPECT_EQ(a.errors(), 0);
  // Its trace names its states x1..xn.
  Scenario s;
  s.controller = default_controller_params("plugin_pid", 2);
  s.simulation.duration = 1.0;
  s.evaluation.settle_time = 0.5;
  SimOptions o;
  o.record_trace = true;
  const SimResult r = simulate(s, o);
  EXPECT_EQ(r.trace.columns.back(), "x2");
  EXPECT_NE(r.trace.at(r.trace.rows() - 1, r.trace.column("x1")), 0.0);  // the integral moved
}

TEST(Plugins, ANonzeroCodeFailsThatRunOnly) {
  load_good_plugin();
  nlohmann::json doc = {{"samples", 2}, {"controllers", {"plugin_ctc", "ctc"}}};
  doc["scenario"] = {{"simulation", {{"duration", 1.0}}}, {"evaluation", {{"settle_time", 0.5}}},
                     {"controller", {{"type", "plugin_ctc"}, {"gains", {{"kp", 123}}}}}};
  const CampaignResult r = run_campaign(campaign_from_json(doc), RunOptions{});
  ASSERT_EQ(r.samples.size(), 2u);
  for (const SampleOutcome& s : r.samples) {
    EXPECT_NE(s.runs[0].error.find("compute returned 42"), std::string::npos) << s.runs[0].error;
    EXPECT_TRUE(s.runs[1].ok());  // the campaign goes on
  }
}

// A contender whose gains make every run fail (the plugin's compute refuses
// kp = 123) is counted as failing, not left out: its success rate is 0 with
// the interval of 0 successes in every run, and it is never better in a pair.
TEST(Plugins, AContenderWhoseRunsAllFailHasNoSuccess) {
  load_good_plugin();
  nlohmann::json doc = {{"samples", 6}, {"seed", 2}};
  doc["controllers"] = {{{"name", "broken"}, {"type", "plugin_ctc"}, {"gains", {{"kp", 123}}}},
                        {{"name", "working"}, {"type", "plugin_ctc"}}};
  doc["scenario"] = {{"simulation", {{"duration", 1.0}}}, {"evaluation", {{"settle_time", 0.5}, {"tolerance", 10.0}}}};
  const CampaignResult r = run_campaign(campaign_from_json(doc), RunOptions{});
  const nlohmann::json summary = summary_json(r);
  const nlohmann::json& broken = summary["controllers"]["broken"];
  EXPECT_EQ(broken["runs"], 6);
  EXPECT_EQ(broken["errors"], 6);
  EXPECT_EQ(broken["successes"], 0);
  EXPECT_EQ(broken["success_rate"], 0.0);
  const Interval none = wilson_interval(0, 6);
  EXPECT_EQ(broken["success_ci95"], nlohmann::json({none.lo, none.hi}));
  const nlohmann::json& working = summary["controllers"]["working"];
  EXPECT_EQ(working["errors"], 0);
  EXPECT_EQ(working["success_rate"], 1.0);  // the loose tolerance: every run succeeds
  // The pair counts every sample: the errored runs lose each one.
  const nlohmann::json& pair = summary["paired"][0];
  EXPECT_EQ(pair["common_samples"], 6);
  EXPECT_EQ(pair["max_error_after_settle"]["b_better"], 1.0);
  EXPECT_EQ(pair["success"]["b_only"], 1.0);
  EXPECT_EQ(pair["success"]["a_only"], 0.0);
  const std::string table = summary_table(summary);
  EXPECT_EQ(table.find("- [-, -]"), std::string::npos) << table;
  EXPECT_NE(table.find("0.000 [0.000, "), std::string::npos) << table;
}

// The default scenario, shortened, run by controller `type` with its default gains.
Scenario short_run(const char* type, double duration) {
  Scenario s;
  s.simulation.duration = duration;
  s.evaluation.settle_time = duration / 2;
  s.controller = default_controller_params(type, s.n());
  return s;
}

TEST(Plugins, AnAbsurdStateSizeFailsThatRunWithTheBound) {
  load_good_plugin();
  Scenario s = short_run("plugin_pid", 0.1);
  s.controller.gains[2] = {7777.0};
  try {
    simulate(s);
    ADD_FAILURE() << "2^30 states were accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("state_size returned 1073741824; it must be in [0, 4096]"), std::string::npos)
        << e.what();
  }
}

// A non-finite output of a plugin law ends its run as diverged, with the
// reason naming the controller, the joint (0-based) or state, and the time of
// the RK4 stage where it appeared: not the plant's divergence it causes.
double reason_time(const std::string& reason) {
  const std::size_t at = reason.find(" at t = ");
  return at == std::string::npos ? NAN : std::stod(reason.substr(at + 8));
}

TEST(Plugins, ANonFiniteTorqueOrStateIsTheControllersDivergence) {
  load_good_plugin();
  Scenario torque = short_run("plugin_ctc", 1.0);
  torque.controller.gains[0] = {666.0};  // kv = 666: joint 1's torque is NaN from t = 0.25 s
  const SimResult r = simulate(torque);
  EXPECT_TRUE(r.metrics.diverged);
  const std::string& why = r.metrics.diverged_reason;
  EXPECT_EQ(why.rfind("controller plugin_ctc: non-finite torque on joint 1 at t = ", 0), 0u) << why;
  EXPECT_GE(reason_time(why), 0.25) << why;
  EXPECT_LE(reason_time(why), 0.25 + torque.simulation.dt) << why;
  EXPECT_LE(reason_time(why), r.metrics.diverged_at);
  EXPECT_LE(r.metrics.diverged_at, 0.25 + 2 * torque.simulation.dt);

  Scenario state = short_run("plugin_pid", 1.0);
  state.controller.gains[1] = {555.0};  // kd = 555: state x2's rate is infinite from t = 0.25 s
  const SimResult s = simulate(state);
  EXPECT_TRUE(s.metrics.diverged);
  EXPECT_EQ(s.metrics.diverged_reason.rfind("controller plugin_pid: non-finite rate of state x2 at t = ", 0), 0u)
      << s.metrics.diverged_reason;

  // The same reason and time in a batch of lanes as alone; its mates run on.
  Scenario fine = torque;
  fine.controller.gains[0] = {0.28};
  const std::vector<const Scenario*> batch = {&fine, &torque, &fine};
  for (SimdTarget target : available_simd_targets()) {
    const std::vector<BatchRun> runs = simulate_batch(batch, {}, target);
    EXPECT_EQ(runs[1].result.metrics.diverged_reason, why);
    EXPECT_EQ(runs[1].result.metrics.diverged_at, r.metrics.diverged_at);
    EXPECT_FALSE(runs[0].result.metrics.diverged);
    EXPECT_TRUE(runs[2].result.metrics.diverged_reason.empty());
  }
}

// A plugin built with -fvisibility=hidden exports its one symbol (the header
// marks it); a bare file name is the file in the current folder, not a name
// to look up on the library path.
TEST(Plugins, AHiddenVisibilityBuildLoadsAndABareNameIsInTheCurrentFolder) {
  load_controller_plugins({FTCLAB_PLUGIN_HIDDEN_VISIBILITY});
  EXPECT_NE(find_controller("hidden_ctc"), nullptr);
  EXPECT_NE(find_controller("hidden_pid"), nullptr);
  const std::filesystem::path lib = FTCLAB_PLUGIN_BAD_NO_SYMBOL;
  const std::filesystem::path here = std::filesystem::current_path();
  std::filesystem::current_path(lib.parent_path());
  const std::string name = lib.filename().string();
  const std::string bare = refusal(name.c_str());  // loaded, then refused for what it lacks
  std::filesystem::current_path(here);
  EXPECT_NE(bare.find("no symbol ftclab_controllers"), std::string::npos) << bare;
}

TEST(Plugins, BrokenPluginsAreRefusedWithTheirReason) {
  load_good_plugin();
  EXPECT_NE(refusal("/nonexistent/plugin.so").find("no such file"), std::string::npos);
  EXPECT_NE(refusal(FTCLAB_NOT_A_LIBRARY).find("not a loadable shared library"), std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_NO_SYMBOL).find("no symbol ftclab_controllers"), std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_ABI).find("ABI version 99, this ftclab speaks version 1"), std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_NAME_CLASH).find("\"ctc\" is already registered (built-in)"), std::string::npos);
  // A name goes into JSON Pointers, CSV headers and file names: identifiers only.
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_NAME_CHARS).find("\"plugin/ctc\" is not an identifier"), std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_GAIN_RANGE).find("gain \"kp\" has low 1 > high 0.5"), std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_GAIN_DEFAULT).find("gain \"kp\" default -0.4 is outside its range"),
            std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_NULL_COMPUTE).find("has a null compute"), std::string::npos);
  // Every declared size and name, at load (the CLI's exit 2), naming the controller and the field.
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_STATE_SIZE)
                .find("controller \"plugin_pid\": state_size(n = 3, default gains) returned -1; it must be in [0, 4096]"),
            std::string::npos)
      << refusal(FTCLAB_PLUGIN_BAD_STATE_SIZE);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_GAIN_COUNT).find("controller \"plugin_pid\" has gain_count -3; it must be in [0, 256]"),
            std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_GAIN_NULL_NAME).find("controller \"plugin_pid\": gain 1 has no name"),
            std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_GAIN_DUPLICATE).find("controller \"plugin_pid\": gain \"kp\" is listed twice"),
            std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_GAIN_NAN_DEFAULT)
                .find("controller \"plugin_pid\": gain \"kd\" has the default nan; it must be finite"),
            std::string::npos);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_BAD_GAIN_NAN_RANGE)
                .find("controller \"plugin_pid\": gain \"kd\" has the range [0, nan]; low and high must be numbers"),
            std::string::npos);
  // A refused library registers none of its controllers (plugin_ctc of each came first).
  EXPECT_EQ(controller_description("plugin_ctc").source, FTCLAB_PLUGIN_good);
  EXPECT_NE(refusal(FTCLAB_PLUGIN_good).find("already registered"), std::string::npos);  // loaded twice
}

}  // namespace
}  // namespace ftclab
