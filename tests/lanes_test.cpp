// SIMD lanes: the lane math against the C library, and a sample's metrics the
// same bits whether it ran alone (simulate) or in a lane batch next to other
// samples, on every instruction set this CPU has, for every built-in law,
// fault kind, noise and control mode, on planar and spatial (URDF) robots.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "core/controllers/registry.hpp"
#include "core/simd/lane_ops.hpp"
#include "core/simd/lane_ops_xsimd.hpp"
#include "core/loop/lane_kernels.hpp"
#include "core/loop/lane_simulate.hpp"
#include "core/montecarlo/campaign_spec.hpp"
#include "core/montecarlo/runner.hpp"
#include "core/plugins/plugin_loader.hpp"
#include "core/reproduce/paper.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/simd/fast_sincos.hpp"

namespace ftclab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ulps(double a, double b) {
  if (a == b) return 0.0;
  return std::abs(a - b) / std::abs(std::nextafter(b, kInf) - b);
}

TEST(LaneMath, ExpLogPowAgainstTheCLibrary) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-700.0, 700.0), unit(-30.0, 30.0);
  double worst_exp = 0.0, worst_log = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? wide(rng) : unit(rng) / 10.0;
    worst_exp = std::max(worst_exp, ulps(lanes::exp(x), std::exp(x)));
    const double y = std::exp(unit(rng));
    worst_log = std::max(worst_log, ulps(lanes::log(y), std::log(y)));
    // Near 1, where log's result is small and a rounded s = (m-1)/(m+1) would show.
    const double near_one = 1.0 + unit(rng) / 1000.0;
    worst_log = std::max(worst_log, ulps(lanes::log(near_one), std::log(near_one)));
  }
  EXPECT_LE(worst_exp, 1.0);
  EXPECT_LE(worst_log, 1.0);
  EXPECT_EQ(lanes::exp(0.0), 1.0);
  EXPECT_EQ(lanes::exp(-kInf), 0.0);
  EXPECT_EQ(lanes::exp(800.0), kInf);
  EXPECT_TRUE(std::isnan(lanes::exp(kNaN)));
  EXPECT_EQ(lanes::log(1.0), 0.0);
  EXPECT_EQ(lanes::log(0.0), -kInf);
  EXPECT_EQ(lanes::log(kInf), kInf);
  EXPECT_TRUE(std::isnan(lanes::log(-1.0)));
  EXPECT_LE(ulps(lanes::log(4.9406564584124654e-324), std::log(4.9406564584124654e-324)), 2.0);  // subnormal
  // pow: the exact cases and the general one.
  EXPECT_EQ(lanes::pow_nonnegative(3.0, 1.0), 3.0);
  EXPECT_EQ(lanes::pow_nonnegative(3.0, 2.0), 9.0);
  EXPECT_EQ(lanes::pow_nonnegative(2.0, 0.5), std::sqrt(2.0));
  EXPECT_EQ(lanes::pow_nonnegative(0.0, 0.0), 1.0);
  EXPECT_EQ(lanes::pow_nonnegative(0.0, 5.0 / 3.0), 0.0);
  EXPECT_LE(ulps(lanes::pow_nonnegative(0.37, 5.0 / 3.0), std::pow(0.37, 5.0 / 3.0)), 4.0);
  EXPECT_LE(ulps(lanes::pow_nonnegative(1e-6, 1.1), std::pow(1e-6, 1.1)), 8.0);
}

// exp and log take a fast path when every lane is ordinary and the full one
// otherwise: a lane gives the same bits either way, whatever its mate is.
TEST(LaneMath, ALaneOfExpAndLogIsTheScalarWhateverItsMate) {
  using Batch = xsimd::batch<double, xsimd::sse2>;
  const double values[] = {0.0,   -0.0,   1.0,     1.0 + 1e-12, 0.37, 2.5,    -1.0,  1e-310, 4.9406564584124654e-324,
                           708.5, -708.2, 709.5,   710.0,       -745.0, -800.0, 1e300, kInf,   -kInf,
                           kNaN,  3.7e-5, -3.7e-5, 12.0};
  for (const double a : values) {
    for (const double b : values) {
      alignas(16) double in[2] = {a, b}, e[2], l[2];
      lanes::Lanes<Batch>::store(lanes::exp(Batch::load_aligned(in)), e);
      lanes::Lanes<Batch>::store(lanes::log(Batch::load_aligned(in)), l);
      for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(e[i]), std::bit_cast<std::uint64_t>(lanes::exp(in[i]))) << "exp " << in[i];
        EXPECT_EQ(std::bit_cast<std::uint64_t>(l[i]), std::bit_cast<std::uint64_t>(lanes::log(in[i]))) << "log " << in[i];
      }
    }
  }
}

TEST(LaneMath, SinCosIsFastSinCos) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-2e5, 2e5);
  for (int i = 0; i < 100000; ++i) {
    const double x = i % 3 ? angle(rng) / 1000.0 : angle(rng);
    double s, c;
    lanes::sincos(x, s, c);
    EXPECT_LE(ulps(s, std::sin(x)), 2.0) << x;
    EXPECT_LE(ulps(c, std::cos(x)), 2.0) << x;
    EXPECT_LE(std::abs(s - std::sin(x)), 2.3e-16) << x;
  }
}

// Every metric of two runs, compared bit for bit (NaN equals NaN).
void expect_same_bits(const Metrics& a, const Metrics& b, const std::string& what) {
  for (std::size_t m = 0; m < metric_names().size(); ++m) {
    const double x = metric_value(a, m), y = metric_value(b, m);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(y))
        << what << ": " << metric_names()[m] << " " << x << " vs " << y;
  }
  ASSERT_EQ(a.estimates.size(), b.estimates.size()) << what;
  for (std::size_t e = 0; e < a.estimates.size(); ++e)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.estimates[e].value), std::bit_cast<std::uint64_t>(b.estimates[e].value))
        << what << ": " << a.estimates[e].metric;
}

// Eight different samples of one batch shape: plant scales, initial angles,
// fault times and sizes differ lane by lane (on the time grid and off it).
std::vector<Scenario> samples(const std::string& controller, FaultKind kind, bool noise, bool sampled, int n = 2) {
  std::vector<Scenario> out;
  for (int l = 0; l < kBatchLanes; ++l) {
    Scenario s = paper_scenario("fault2", controller);
    if (n != 2) {
      s.robot.links.resize(n, s.robot.links.back());
      s.reference.amplitude.resize(n, 0.2);
      s.reference.frequency.resize(n, 0.5);
      s.reference.phase.resize(n, 0.0);
      s.reference.offset.resize(n, 0.0);
      s.disturbance.amplitude.resize(n, 0.5);
      s.disturbance.frequency.resize(n, 1.0);
      s.disturbance.phase.resize(n, 0.0);
      s.initial.joint_angles.resize(n, 0.1);
      s.initial.joint_rates.resize(n, 0.0);
      s.plant.link_mass_scale.resize(n, 1.0);
      s.plant.link_inertia_scale.resize(n, 1.0);
      s.controller = default_controller_params(controller, n);
    }
    s.simulation.duration = 3.0;
    s.evaluation.settle_time = 1.0;
    s.simulation.dt = 0.002;
    if (sampled) s.simulation.control_period = 0.01;
    s.faults.clear();
    FaultEvent f;
    f.actuator = l % n;
    f.start = 0.4 + 0.13 * l + (l % 2 ? 0.00037 : 0.0);  // odd lanes' events off the time grid: split steps
    f.effectiveness = 0.3 + 0.05 * l;
    f.kind = kind;
    f.duration = 0.5 + 0.0011 * l;
    f.period = 0.3 + 0.0013 * l;
    f.duty = 0.4;
    f.bias = 0.1 * l;
    s.faults.push_back(f);
    if (l % 3 == 1) s.plant.base_mass_scale = 1.0 + 0.03 * l;
    s.initial.joint_angles[0] += 0.01 * l;
    if (noise) {
      s.sensors.angle_noise_std = 1e-4;
      s.sensors.rate_noise_std = 1e-3;
      s.disturbance.noise_std = 0.05;
      s.simulation.seed = 100 + l;
    }
    if (l == 5) s.actuators.torque_limit.assign(n, 20.0);
    out.push_back(s);
  }
  return out;
}

void expect_lanes_equal_lone(const std::vector<Scenario>& batch, const std::string& what) {
  std::vector<Metrics> lone;
  for (const Scenario& s : batch) lone.push_back(simulate(s).metrics);
  std::vector<const Scenario*> pointers;
  for (const Scenario& s : batch) pointers.push_back(&s);
  for (SimdTarget target : available_simd_targets()) {
    const std::vector<BatchRun> runs = simulate_batch(pointers, {}, target);
    for (std::size_t l = 0; l < batch.size(); ++l) {
      ASSERT_TRUE(runs[l].error.empty()) << runs[l].error;
      expect_same_bits(runs[l].result.metrics, lone[l],
                       what + " lane " + std::to_string(l) + " on " + to_string(target));
    }
  }
}

TEST(Lanes, EveryLawFaultKindNoiseAndControlModeEqualsLoneRuns) {
  for (const std::string controller : {"aftc", "ntsmc", "ctc", "pd"})
    for (FaultKind kind : kFaultKinds)
      for (bool noise : {false, true})
        for (bool sampled : {false, true}) {
          if (sampled && kind != FaultKind::step) continue;  // control mode is independent of the fault kind
          expect_lanes_equal_lone(samples(controller, kind, noise, sampled),
                                  controller + " fault " + std::to_string(static_cast<int>(kind)) +
                                      (noise ? " noise" : "") + (sampled ? " sampled" : ""));
        }
}

TEST(Lanes, OneAndThreeLinks) {
  for (int n : {1, 3})
    for (const std::string controller : {"aftc", "ntsmc"})
      expect_lanes_equal_lone(samples(controller, FaultKind::step, true, false, n), controller + " n=" + std::to_string(n));
}

// The test plugin's laws (plugin_ctc, plugin_pid), registered once.
void load_test_plugins() {
  static const bool loaded = [] {
    load_controller_plugins({FTCLAB_PLUGIN_good});
    return true;
  }();
  (void)loaded;
}

// Chains beyond three links run on the kernels of a run-time link count: one
// kernel per law for 4 to kMaxLinks links, so 4 links cover its code and 6
// and 20 its loops' bounds (the sanitizer build runs 4 and 20: tests/CMakeLists.txt).
void expect_long_chains_equal_lone(int n) {
  for (const std::string controller : {"aftc", "ntsmc", "ctc", "pd"})
    for (bool sampled : {false, true})
      expect_lanes_equal_lone(samples(controller, FaultKind::intermittent, !sampled, sampled, n),
                              controller + " n=" + std::to_string(n) + (sampled ? " sampled" : ""));
}
TEST(Lanes, FourLinks) { expect_long_chains_equal_lone(4); }
TEST(Lanes, SixLinks) { expect_long_chains_equal_lone(6); }
TEST(Lanes, TwentyLinks) {
  std::vector<Scenario> twenty = samples("aftc", FaultKind::ramp, true, false, kMaxLinks);
  for (Scenario& s : twenty) {
    s.simulation.duration = 1.0;
    s.evaluation.settle_time = 0.5;
  }
  expect_lanes_equal_lone(twenty, "aftc n=20");
}

// A plugin's law is called lane by lane; plant, stepper and signals stay in
// lanes. It runs on the run-time link count's kernels for any n.
void expect_plugin_laws_equal_lone(int n) {
  load_test_plugins();
  for (const std::string controller : {"plugin_ctc", "plugin_pid"})
    for (bool sampled : {false, true}) {
      std::vector<Scenario> batch = samples(controller, FaultKind::step, true, sampled, n);
      if (controller == "plugin_pid")
        for (Scenario& s : batch) s.controller.set_gain("kp", 300.0 + 10.0 * s.simulation.seed);
      expect_lanes_equal_lone(batch, controller + " n=" + std::to_string(n) + (sampled ? " sampled" : ""));
    }
}
TEST(Lanes, PluginLaws) { expect_plugin_laws_equal_lone(2); }
TEST(Lanes, PluginLawsOnSixLinks) { expect_plugin_laws_equal_lone(6); }

// Eight samples of a spatial robot (examples/robots/FILE) of one batch shape:
// plant scales, initial angles, fault times and sizes differ lane by lane (on
// the time grid and off it), one lane saturates.
std::vector<Scenario> spatial_samples(const std::string& file, const std::string& controller, bool noise,
                                      bool sampled, double duration) {
  const Scenario base = load_scenario_file(std::string(FTCLAB_EXAMPLES_DIR) + "/robots/" + file);
  const int n = base.n();
  std::vector<Scenario> out;
  for (int l = 0; l < kBatchLanes; ++l) {
    Scenario s = base;
    s.controller = default_controller_params(controller, n);
    s.simulation.duration = duration;
    s.evaluation.settle_time = 0.5 * duration;
    if (sampled) s.simulation.control_period = 5 * s.simulation.dt;
    s.faults.clear();
    FaultEvent f;
    f.actuator = l % n;
    f.start = 0.1 + 0.07 * l + (l % 2 ? 0.00037 : 0.0);  // odd lanes' events off the time grid: split steps
    f.effectiveness = 0.3 + 0.05 * l;
    f.kind = l % 3 == 0 ? FaultKind::ramp : FaultKind::step;
    f.duration = 0.2 + 0.0011 * l;
    f.bias = 0.1 * l;
    s.faults.push_back(f);
    if (l % 3 == 1) s.plant.link_mass_scale.assign(n, 1.0 + 0.03 * l);
    if (l % 4 == 2) s.plant.base_inertia_scale = 0.9;
    s.initial.joint_angles[0] += 0.01 * l;
    if (noise) {
      s.sensors.angle_noise_std = 1e-4;
      s.sensors.rate_noise_std = 1e-3;
      s.disturbance.noise_std = 0.05;
      s.simulation.seed = 100 + l;
    }
    if (l == 5) s.actuators.torque_limit.assign(n, 2.0);
    out.push_back(s);
  }
  return out;
}

// Spatial robots step in lanes too (core/loop/spatial_loop_chunk.hpp): the
// two-arm tree under every built-in law with and without noise, continuous and
// sampled-data; the 7-joint arm (the widest tree of the examples) under AFTC.
TEST(Lanes, SpatialRobots) {
  for (const std::string controller : {"aftc", "ntsmc", "ctc", "pd"})
    for (bool sampled : {false, true})
      expect_lanes_equal_lone(spatial_samples("dual_arm_fault.json", controller, !sampled, sampled, 0.6),
                              "dual arm " + controller + (sampled ? " sampled" : " noise"));
}
TEST(Lanes, SevenJointArm) {
  expect_lanes_equal_lone(spatial_samples("arm7_fault.json", "aftc", true, false, 0.4), "arm7 aftc");
}

// A plugin's law on a spatial robot: called lane by lane, the plant in lanes.
TEST(Lanes, SpatialPluginLaws) {
  load_test_plugins();
  for (bool sampled : {false, true})
    expect_lanes_equal_lone(spatial_samples("dual_arm_fault.json", "plugin_ctc", true, sampled, 0.4),
                            std::string("dual arm plugin_ctc") + (sampled ? " sampled" : ""));
}

TEST(Lanes, ALaneNextToAnySamplesAndInAnyPosition) {
  const std::vector<Scenario> batch = samples("ntsmc", FaultKind::ramp, true, false);
  const Metrics alone = simulate(batch[3]).metrics;
  // Sample 3 in a batch of 3, last; and in a batch of 8, reversed.
  std::vector<const Scenario*> small = {&batch[0], &batch[6], &batch[3]};
  std::vector<const Scenario*> reversed;
  for (int l = kBatchLanes - 1; l >= 0; --l) reversed.push_back(&batch[l]);
  for (SimdTarget target : available_simd_targets()) {
    expect_same_bits(simulate_batch(small, {}, target)[2].result.metrics, alone, "small batch");
    expect_same_bits(simulate_batch(reversed, {}, target)[kBatchLanes - 1 - 3].result.metrics, alone, "reversed");
  }
}

TEST(Lanes, ADivergingLaneLeavesItsMatesAlone) {
  std::vector<Scenario> batch = samples("ctc", FaultKind::step, false, false);
  batch[2].controller.set_gain("kp", 1e9);  // diverges within the run
  batch[2].controller.set_gain("kv", 1e6);
  const SimResult lone = simulate(batch[2]);
  ASSERT_TRUE(lone.metrics.diverged);
  expect_lanes_equal_lone(batch, "diverging lane");
}

TEST(Lanes, MixedShapes) {
  // Different dt, a 4-link robot (a batch of its own) and an
  // invalid scenario in one call: each result is its lone run's, the invalid
  // one an error.
  std::vector<Scenario> batch = samples("aftc", FaultKind::step, false, false);
  batch[1].simulation.dt = 0.001;
  std::vector<Scenario> four = samples("ctc", FaultKind::step, false, false, 4);
  batch[4] = four[0];
  batch[6].simulation.dt = -1.0;
  std::vector<const Scenario*> pointers;
  for (const Scenario& s : batch) pointers.push_back(&s);
  const std::vector<BatchRun> runs = simulate_batch(pointers, {});
  for (std::size_t l = 0; l < batch.size(); ++l) {
    if (l == 6) {
      EXPECT_NE(runs[l].error.find("/simulation/dt"), std::string::npos) << runs[l].error;
      continue;
    }
    ASSERT_TRUE(runs[l].error.empty()) << runs[l].error;
    expect_same_bits(runs[l].result.metrics, simulate(batch[l]).metrics, "mixed " + std::to_string(l));
  }
}

TEST(Lanes, CancelInterruptsTheBatch) {
  const std::vector<Scenario> batch = samples("aftc", FaultKind::step, false, false);
  std::vector<const Scenario*> pointers;
  for (const Scenario& s : batch) pointers.push_back(&s);
  std::atomic<bool> cancel{true};
  SimOptions o;
  o.cancel = &cancel;
  for (const BatchRun& r : simulate_batch(pointers, o)) EXPECT_TRUE(r.result.interrupted);
}

TEST(Lanes, ForcedTargetIsReported) {
  for (SimdTarget t : available_simd_targets()) {
    set_simd_target(t);
    EXPECT_EQ(active_simd_target(), t);
    EXPECT_NE(simd_summary().find(to_string(t)), std::string::npos);
  }
  EXPECT_FALSE(parse_simd_target("avx3").has_value());
}

TEST(Lanes, CampaignRowsEqualLoneRunsOnEveryTargetAndThreadCount) {
  const CampaignSpec spec = campaign_from_json(nlohmann::json::parse(R"({
    "scenario": {
      "simulation": {"duration": 2.0, "dt": 0.002},
      "evaluation": {"settle_time": 1.0},
      "faults": [{"actuator": 0, "start": 1.0, "effectiveness": 0.5, "kind": "step"}]
    },
    "controllers": ["aftc", "ntsmc", "ctc"],
    "samples": 21,
    "seed": 5,
    "dispersions": [
      {"path": "/plant/base_mass_scale", "distribution": "uniform", "low": 0.8, "high": 1.2},
      {"path": "/faults/0/start", "distribution": "uniform", "low": 0.2, "high": 1.5},
      {"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}
    ]
  })"));
  RunOptions lone;
  lone.threads = 1;
  lone.simulator = [](const Scenario& s, const SimOptions& o) { return simulate(s, o); };  // one by one
  const CampaignResult reference = run_campaign(spec, lone);
  for (SimdTarget target : available_simd_targets())
    for (int threads : {1, 2}) {
      set_simd_target(target);
      RunOptions o;
      o.threads = threads;
      const CampaignResult r = run_campaign(spec, o);
      ASSERT_EQ(r.samples.size(), reference.samples.size());
      for (std::size_t i = 0; i < r.samples.size(); ++i)
        for (std::size_t c = 0; c < spec.controllers.size(); ++c)
          expect_same_bits(r.samples[i].runs[c].metrics, reference.samples[i].runs[c].metrics,
                           std::string(to_string(target)) + " threads " + std::to_string(threads) + " sample " +
                               std::to_string(i));
    }
  set_simd_target(available_simd_targets().back());
}

}  // namespace
}  // namespace ftclab
