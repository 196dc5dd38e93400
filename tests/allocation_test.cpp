// The time-step loop does not allocate: a run's heap allocations (all in its
// setup) are the same whether it takes 1,000 steps or 4,000, for every
// controller, link count and option that changes the loop. Every fault event
// and the settle time fall between the two ends, so the longer run has every
// kind of step the shorter one lacks: fault onsets, split steps and the
// metrics after the settle time.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "core/controllers/registry.hpp"
#include "core/loop/lane_simulate.hpp"
#include "core/loop/spatial_lane_block.hpp"
#include "core/plugins/plugin_loader.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"
#include "core/simd/simd_target.hpp"

namespace {
std::atomic<long long> g_allocations{0};
}

// Every replaceable non-aligned form is replaced, so that memory from any form
// of new reaches a matching delete (the sanitizer build checks the pairing;
// std::stable_sort, for one, uses the nothrow form).
namespace {
void* counted_malloc(std::size_t size) noexcept {
  ++g_allocations;
  return std::malloc(size ? size : 1);
}
void* counted_or_throw(std::size_t size) {
  if (void* p = counted_malloc(size)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_or_throw(size); }
void* operator new[](std::size_t size) { return counted_or_throw(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace ftclab {
namespace {

constexpr double kShortRun = 1.0, kLongRun = 4.0;  // [s], at dt = 1 ms

long long allocations_of_run(Scenario s, double duration) {
  s.simulation.duration = duration;
  const long long before = g_allocations.load();
  const SimResult r = simulate(s);
  EXPECT_FALSE(r.metrics.diverged);
  return g_allocations.load() - before;
}

// The scenario with the settle time before the short run's end and every
// fault starting between the two run lengths: a fault that starts elsewhere
// (the examples' start after 4 s) is moved there, in its order, a ramp
// shortened to end there too.
Scenario events_between_the_run_lengths(Scenario s) {
  s.evaluation.settle_time = 0.5 * kShortRun;
  for (std::size_t i = 0; i < s.faults.size(); ++i) {
    FaultEvent& f = s.faults[i];
    if (f.start > kShortRun && f.start < kLongRun - 1.0) continue;
    f.start = kShortRun + 0.5 + 0.25 * static_cast<double>(i);
    if (f.kind == FaultKind::ramp) f.duration = std::min(f.duration, 1.0);
  }
  return s;
}

void expect_loop_allocation_free(const Scenario& scenario) {
  const Scenario s = events_between_the_run_lengths(scenario);
  // The first run also builds one-time tables (the scenario's field list); it
  // is short, so that a table built lazily inside the loop counts as an allocation.
  allocations_of_run(s, kShortRun);
  const long long short_run = allocations_of_run(s, kShortRun);
  const long long long_run = allocations_of_run(s, kLongRun);
  EXPECT_GT(short_run, 0);  // the counter works: setup does allocate
  EXPECT_EQ(short_run, long_run);
}

// Pulses off the time grid from 1 s to the end: steps split at their edges (docs/model.md, "Events").
FaultEvent split_steps() {
  FaultEvent f;
  f.actuator = 1;
  f.kind = FaultKind::intermittent;
  f.start = 1.00037;
  f.period = 0.50013;
  f.duty = 0.3;
  f.effectiveness = 0.7;
  return f;
}

TEST(Allocation, TimeStepLoopIsAllocationFreeForEveryController) {
  for (const ControllerDescription* c : registered_controllers()) {
    Scenario s;
    s.controller = default_controller_params(*c, s.n());
    FaultEvent f;
    f.start = 2.0;
    f.effectiveness = 0.6;
    s.faults = {f, split_steps()};
    expect_loop_allocation_free(s);
  }
}

TEST(Allocation, NoisePlantScalesSaturationAndSampledControl) {
  Scenario s;
  s.disturbance.noise_std = 0.01;
  s.sensors.angle_noise_std = 1e-5;
  s.plant.link_mass_scale = {1.1, 0.9};
  s.actuators.torque_limit = {50.0, 50.0};
  expect_loop_allocation_free(s);
  s.simulation.control_period = 0.002;
  s.controller = default_controller_params("ctc", 2);
  expect_loop_allocation_free(s);
}

Scenario chain(int n) {
  Scenario s;
  s.robot.links.assign(n, LinkParams{});
  for (auto* v : {&s.plant.link_mass_scale, &s.plant.link_inertia_scale}) v->assign(n, 1.0);
  s.initial.joint_angles.assign(n, 0.0);
  s.initial.joint_rates.assign(n, 0.0);
  s.reference.amplitude.assign(n, 0.2);
  s.reference.frequency.assign(n, 0.5);
  s.reference.phase.assign(n, 0.0);
  s.reference.offset.assign(n, 0.0);
  s.disturbance.amplitude.assign(n, 0.01);
  s.disturbance.frequency.assign(n, 1.0);
  s.disturbance.phase.assign(n, 0.0);
  s.faults = {split_steps()};
  return s;
}

// Chains beyond three links: the lane kernels of a run-time link count.
TEST(Allocation, LongChainsEveryLaw) {
  for (const std::string_view law : kBuiltInLaws) {
    Scenario s = chain(6);
    s.controller = default_controller_params(std::string(law), 6);
    if (law == "ctc") {
      s.controller.set_gain("kv", 4.0);
      s.controller.set_gain("kp", 4.0);
    }
    expect_loop_allocation_free(s);
  }
  Scenario s = chain(kMaxLinks);
  s.controller = default_controller_params("ctc", kMaxLinks);
  s.controller.set_gain("kv", 4.0);
  s.controller.set_gain("kp", 4.0);
  s.sensors.angle_noise_std = 1e-5;
  expect_loop_allocation_free(s);
}

// A plugin's law called lane by lane, alone and in a batch.
TEST(Allocation, PluginLaws) {
  load_controller_plugins({FTCLAB_PLUGIN_good});
  for (const char* law : {"plugin_ctc", "plugin_pid"})
    for (int n : {2, 6}) {
      Scenario s = chain(n);
      s.controller = default_controller_params(law, n);
      if (n == 6 && std::string(law) == "plugin_ctc") {
        s.controller.set_gain("kv", 4.0);
        s.controller.set_gain("kp", 4.0);
      }
      s.simulation.control_period = n == 6 ? 0.002 : 0.0;
      expect_loop_allocation_free(s);
    }
}

// A lane that diverges is masked inside the step loop: that costs no
// allocation either. A batch of 8 with three lanes diverging at different
// steps allocates exactly what the same batch without divergence does.
TEST(Allocation, ADivergingLaneInABatch) {
  const auto allocations_of_batch = [](const std::vector<double>& initial_rates) {
    std::vector<Scenario> scenarios(kBatchLanes);
    std::vector<const Scenario*> batch;
    for (int l = 0; l < kBatchLanes; ++l) {
      scenarios[l].simulation.duration = 6.0;
      scenarios[l].initial.joint_rates = {initial_rates[l], 0.0};
      batch.push_back(&scenarios[l]);
    }
    const long long before = g_allocations.load();
    const std::vector<BatchRun> runs = simulate_batch(batch, {}, active_simd_target());
    const long long count = g_allocations.load() - before;
    int diverged = 0;
    for (const BatchRun& r : runs) {
      EXPECT_EQ(r.error, "");
      diverged += r.result.metrics.diverged;
    }
    return std::pair(count, diverged);
  };
  allocations_of_batch(std::vector<double>(kBatchLanes, 0.0));  // one-time tables
  const auto healthy = allocations_of_batch(std::vector<double>(kBatchLanes, 0.0));
  // Rates beyond the divergence bound, or a large one the controller cannot catch.
  const auto diverging = allocations_of_batch({0.0, 5e3, 0.0, 0.0, 2e3, 0.0, 1e9, 0.0});
  EXPECT_EQ(healthy.second, 0);
  EXPECT_EQ(diverging.second, 3);
  EXPECT_EQ(healthy.first, diverging.first);
}

// Spatial robots from URDF: the two-arm robot with every controller, then
// with noise, a scaled plant (kinematics not shared) and sampled-data
// control; the 7-joint arm (the dynamic-size path) with its AFTC.
TEST(Allocation, SpatialRobots) {
  const std::string dir = std::string(FTCLAB_EXAMPLES_DIR) + "/robots/";
  Scenario s = load_scenario_file(dir + "dual_arm_fault.json");
  for (const ControllerDescription* c : registered_controllers()) {
    s.controller = default_controller_params(*c, s.n());
    if (c->name == "aftc") s.controller.set_gain("epsilon", 0.1);
    expect_loop_allocation_free(s);
  }
  s.sensors.angle_noise_std = 1e-5;
  s.plant.link_mass_scale.assign(s.n(), 1.05);
  s.simulation.control_period = 0.002;
  s.faults.push_back(split_steps());
  expect_loop_allocation_free(s);
  expect_loop_allocation_free(load_scenario_file(dir + "arm7_fault.json"));
}

// The spatial lane kernels of a stage and a held step, on every instruction
// set: nothing on the heap (their work areas are on the stack).
TEST(Allocation, SpatialLaneKernels) {
  const Scenario s = load_scenario_file(std::string(FTCLAB_EXAMPLES_DIR) + "/robots/arm7_fault.json");
  const SpatialTree tree(*s.robot.spatial);
  auto b = std::make_unique<SpatialLaneBlock>();
  *b = SpatialLaneBlock{};
  b->tree = &tree;
  for (int l = 0; l < kBatchLanes; ++l) {
    b->plant.set(l, *s.robot.spatial);
    b->nominal.set(l, *s.robot.spatial);
    b->x[SpatialLaneBlock::kQuat][l] = 1.0;
    b->h[l] = 1e-3;
  }
  for (SimdTarget target : available_simd_targets()) {
    const SpatialLaneKernelTable& t = spatial_lane_kernels(target);
    b->chunks = kBatchLanes / t.width;
    const long long before = g_allocations.load();
    for (int k = 0; k < 10; ++k) {
      t.stage(*b);
      t.held_step(*b);
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << to_string(target);
  }
}

}  // namespace
}  // namespace ftclab
