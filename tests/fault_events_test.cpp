// Fault events in the closed loop (docs/model.md, "Events"): a step is
// integrated on the fault piece inside it, and a step with an event inside is
// split there, so a faulted run converges at RK4's fourth order, whatever the
// fault kind, the plant kind and the control mode, with the event on the time
// grid or off it. Each case is run at dt, dt/2 and dt/4 against a reference at
// dt/16 (whose own error, 4^4 = 256 times smaller than at dt/4, moves the
// second order by under 0.01); halving dt must divide the final state's error by 2^4 (order in
// [3.75, 4.25], an error ratio of 13.5 to 19; measured 3.91 to 4.03, and a
// first-order onset error read as order -0.9 to 2.2 against dt/64).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/controllers/registry.hpp"
#include "core/faults/actuator_faults.hpp"
#include "core/loop/lane_simulate.hpp"
#include "core/sim/simulate.hpp"
#include "tests/spatial_robots.hpp"

namespace ftclab {
namespace {

enum class Plant { planar, planar_general, spatial };

std::string name_of(Plant p) {
  switch (p) {
    case Plant::planar: return "planar (lanes)";
    case Plant::planar_general: return "planar, 4 links (general simulator)";
    default: return "spatial chain";
  }
}

// A smooth closed loop (CTC, no torque limit, no noise) that only the faults make non-smooth.
Scenario base_scenario(Plant plant, double dt, bool sampled) {
  Scenario s;
  int n = 2;
  if (plant == Plant::spatial) {
    n = 3;
    s.robot.spatial = std::make_shared<const SpatialRobot>(random_chain(n, 7));
    s.robot.links.clear();
  } else if (plant == Plant::planar_general) {
    n = 4;
    s.robot.links.resize(n, s.robot.links.back());
  }
  s.plant.link_mass_scale.assign(n, 1.0);
  s.plant.link_inertia_scale.assign(n, 1.0);
  s.plant.base_mass_scale = 1.1;  // the controller's model is not the plant: the fault's effect is not cancelled
  s.reference.amplitude.assign(n, 0.3);
  s.reference.frequency.assign(n, 1.3);
  s.reference.phase.assign(n, 0.2);
  s.reference.offset.assign(n, 0.1);
  s.disturbance.amplitude.assign(n, 0.5);
  s.disturbance.frequency.assign(n, 2.0);
  s.disturbance.phase.assign(n, 0.0);
  s.initial.joint_angles.assign(n, 0.3);
  s.initial.joint_rates.assign(n, 0.1);
  s.controller = default_controller_params("ctc", n);
  s.simulation.dt = dt;
  s.simulation.duration = 1.6;
  s.simulation.record_every = 1 << 30;  // the first and the last row
  if (sampled) s.simulation.control_period = 0.02;  // a multiple of every dt below
  s.evaluation.settle_time = 0.0;
  return s;
}

enum class Onset { on_grid, off_grid };

// One fault on actuator 1 of each kind; off the grid, its times are no multiple of any dt.
void add_fault(Scenario& s, FaultKind kind, bool bias, Onset onset) {
  const double shift = onset == Onset::off_grid ? 0.0037 : 0.0;
  FaultEvent f;
  f.actuator = 1;
  f.kind = kind;
  f.start = 0.4 + shift;
  f.effectiveness = bias ? 1.0 : 0.35;
  f.bias = bias ? 6.0 : 0.0;
  f.duration = 0.5 + shift;
  f.period = 0.3 + shift;
  f.duty = 0.4;
  s.faults.push_back(f);
}

double final_state_error(const SimResult& a, const SimResult& ref, int n) {
  double err = 0;
  const auto last = [](const Trace& t, const std::string& c) { return t.at(t.rows() - 1, t.column(c)); };
  for (int i = 1; i <= n; ++i)
    for (const std::string& c : {"q" + std::to_string(i), "dq" + std::to_string(i)})
      err = std::max(err, std::abs(last(a.trace, c) - last(ref.trace, c)));
  return err;
}

// The observed orders of the two halvings dt -> dt/2 -> dt/4.
std::pair<double, double> orders(Plant plant, FaultKind kind, bool bias, Onset onset, bool sampled) {
  const double dt = 0.01;
  SimOptions opt;
  opt.record_trace = true;
  const auto run = [&](double h) {
    Scenario s = base_scenario(plant, h, sampled);
    add_fault(s, kind, bias, onset);
    return simulate(s, opt);
  };
  const SimResult ref = run(dt / 16);
  const int n = base_scenario(plant, dt, sampled).n();
  const double e1 = final_state_error(run(dt), ref, n), e2 = final_state_error(run(dt / 2), ref, n),
               e3 = final_state_error(run(dt / 4), ref, n);
  return {std::log2(e1 / e2), std::log2(e2 / e3)};
}

struct Case {
  Plant plant;
  FaultKind kind;
  bool bias;
  bool sampled;
};

class FaultOnsets : public testing::TestWithParam<Case> {};

TEST_P(FaultOnsets, ConvergeAtFourthOrderOnAndOffTheGrid) {
  const Case c = GetParam();
  for (Onset onset : {Onset::on_grid, Onset::off_grid}) {
    const auto [first, second] = orders(c.plant, c.kind, c.bias, onset, c.sampled);
    const std::string what = name_of(c.plant) + ", " + to_string(c.kind) + " fault" +
                             (c.bias ? ", bias" : "") + (c.sampled ? ", sampled-data" : "") +
                             (onset == Onset::on_grid ? ", on the grid" : ", off the grid");
    std::printf("%s: observed orders %.3f, %.3f\n", what.c_str(), first, second);
    EXPECT_GT(first, 3.75) << what;
    EXPECT_LT(first, 4.25) << what;
    EXPECT_GT(second, 3.75) << what;
    EXPECT_LT(second, 4.25) << what;
  }
}

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (Plant p : {Plant::planar, Plant::planar_general, Plant::spatial})
    for (FaultKind k : kFaultKinds) out.push_back({p, k, false, false});
  for (Plant p : {Plant::planar, Plant::spatial}) {
    out.push_back({p, FaultKind::step, true, false});  // a bias step
    out.push_back({p, FaultKind::step, false, true});  // sampled-data control
    out.push_back({p, FaultKind::intermittent, false, true});
  }
  return out;
}
std::string case_name(const testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  const char* plants[] = {"planar", "planar4", "spatial"};
  const char* kinds[] = {"step", "ramp", "intermittent"};
  return std::string(plants[static_cast<int>(c.plant)]) + "_" + kinds[static_cast<int>(c.kind)] + (c.bias ? "_bias" : "") +
         (c.sampled ? "_sampled" : "");
}
INSTANTIATE_TEST_SUITE_P(EveryKind, FaultOnsets, testing::ValuesIn(all_cases()), case_name);

TEST(FaultEvents, EdgesOfEachKindInOrder) {
  FaultEvent step;
  step.actuator = 0;
  step.start = 1.0;
  FaultEvent ramp = step;
  ramp.actuator = 1;
  ramp.kind = FaultKind::ramp;
  ramp.start = 2.0;
  ramp.duration = 0.5;
  FaultEvent pulses = step;
  pulses.actuator = 2;
  pulses.kind = FaultKind::intermittent;
  pulses.start = 4.0;
  pulses.period = 1.0;
  pulses.duty = 0.25;
  FaultEvent later = step;
  later.actuator = 2;
  later.start = 5.5;  // overrides the pulses from here on
  const FaultSchedule f({step, ramp, pulses, later}, 3);
  std::vector<double> edges;
  for (double t = 0.0; edges.size() < 10;) {
    t = f.next_event_after(t);
    if (!std::isfinite(t)) break;
    edges.push_back(t);
  }
  EXPECT_EQ(edges, (std::vector<double>{1.0, 2.0, 2.5, 4.0, 4.25, 5.0, 5.25, 5.5}));
  // An intermittent fault on for its whole period has no edge after its start.
  pulses.duty = 1.0;
  EXPECT_TRUE(std::isinf(FaultSchedule({pulses}, 3).next_event_after(4.0)));
}

TEST(FaultEvents, AnIntervalUsesThePieceInsideItUpToItsEnd) {
  FaultEvent step;
  step.actuator = 0;
  step.start = 1.0;
  step.effectiveness = 0.3;
  FaultEvent ramp = step;
  ramp.kind = FaultKind::ramp;
  ramp.start = 2.0;
  ramp.duration = 1.0;
  ramp.effectiveness = 0.1;
  const FaultSchedule f({step, ramp}, 1);
  double rho, bias;
  f.at(0, 1.0, 0.99, rho, bias);  // the end of [0.98, 1.0]: the healthy left limit
  EXPECT_EQ(rho, 1.0);
  f.at(0, 1.0, rho, bias);  // the value from t = 1 on
  EXPECT_EQ(rho, 0.3);
  f.at(0, 3.0, 2.99, rho, bias);  // the ramp's own piece, at its end
  EXPECT_NEAR(rho, 0.1, 1e-15);
  f.at(0, 2.5, 2.49, rho, bias);
  EXPECT_NEAR(rho, 0.2, 1e-15);
}

// A lane whose fault splits a step leaves its batch mates' bits alone, and
// takes the bits of its own lone run.
TEST(FaultEvents, ASplitStepInALaneMatchesItsLoneRunAndLeavesItsMatesAlone) {
  std::vector<Scenario> batch;
  for (int l = 0; l < kBatchLanes; ++l) {
    Scenario s = base_scenario(Plant::planar, 0.002, l % 4 == 3);
    s.controller = default_controller_params("aftc", 2);
    add_fault(s, l % 3 == 0 ? FaultKind::intermittent : FaultKind::step, l == 4, l % 2 ? Onset::off_grid : Onset::on_grid);
    s.faults[0].start += 0.0001 * l;
    batch.push_back(s);
  }
  std::vector<const Scenario*> pointers;
  for (const Scenario& s : batch) pointers.push_back(&s);
  for (SimdTarget target : available_simd_targets()) {
    const std::vector<BatchRun> runs = simulate_batch(pointers, {}, target);
    for (std::size_t l = 0; l < batch.size(); ++l) {
      ASSERT_TRUE(runs[l].error.empty()) << runs[l].error;
      const Metrics lone = simulate(batch[l]).metrics;
      for (std::size_t m = 0; m < metric_names().size(); ++m)
        EXPECT_EQ(std::bit_cast<std::uint64_t>(metric_value(runs[l].result.metrics, m)),
                  std::bit_cast<std::uint64_t>(metric_value(lone, m)))
            << "lane " << l << " on " << to_string(target) << ": " << metric_names()[m];
    }
  }
}

}  // namespace
}  // namespace ftclab
