// The closed loop: RK4 convergence order, determinism, divergence as a result,
// sampled-data control, faults and noise seen in the trace.
#include <gtest/gtest.h>

#include <cmath>

#include "core/controllers/registry.hpp"
#include "core/sim/simulate.hpp"
#include "core/util/error.hpp"
#include "core/util/number_text.hpp"

namespace ftclab {
namespace {

// Smooth closed loop: CTC, sinusoidal disturbance, no faults.
Scenario smooth_ctc(double dt, double duration) {
  Scenario s;
  s.controller = default_controller_params("ctc", s.n());
  s.simulation.dt = dt;
  s.simulation.duration = duration;
  s.simulation.record_every = 1000000;
  s.evaluation.settle_time = 0.0;
  s.initial.joint_angles = {0.3, 0.5};  // start off the reference
  s.initial.joint_rates = {0.2, -0.1};
  return s;
}

std::vector<double> final_row(const SimResult& r) {
  const Trace& t = r.trace;
  const std::size_t last = t.rows() - 1;
  std::vector<double> row;
  for (std::size_t c = 0; c < t.columns.size(); ++c) row.push_back(t.at(last, c));
  return row;
}

double state_error(const SimResult& a, const SimResult& ref) {
  const Trace& t = a.trace;
  double err = 0;
  for (const char* name : {"base_angle", "q1", "q2", "dq1", "dq2"}) {
    const std::size_t c = t.column(name);
    err = std::max(err, std::abs(t.at(t.rows() - 1, c) - ref.trace.at(ref.trace.rows() - 1, c)));
  }
  return err;
}

TEST(Simulate, RungeKuttaIsFourthOrder) {
  SimOptions opt;
  opt.record_trace = true;
  const SimResult ref = simulate(smooth_ctc(0.05 / 64, 3.0), opt);
  double previous = 0;
  for (double dt : {0.05, 0.025, 0.0125}) {
    const double err = state_error(simulate(smooth_ctc(dt, 3.0), opt), ref);
    if (previous > 0) {
      const double order = std::log2(previous / err);
      EXPECT_GT(order, 3.7) << "dt " << dt;
      EXPECT_LT(order, 4.3) << "dt " << dt;
    }
    previous = err;
  }
}

TEST(Simulate, RepeatedRunsAreBitIdentical) {
  Scenario s;
  s.simulation.duration = 2.0;
  s.evaluation.settle_time = 1.0;
  s.disturbance.noise_std = 0.01;
  s.sensors.angle_noise_std = 1e-4;
  s.sensors.rate_noise_std = 1e-3;
  SimOptions opt;
  opt.record_trace = true;
  const SimResult a = simulate(s, opt), b = simulate(s, opt);
  EXPECT_EQ(a.trace.values, b.trace.values);
  s.simulation.seed = 2;
  const SimResult c = simulate(s, opt);
  EXPECT_NE(a.trace.values, c.trace.values);  // noise comes from the seed
}

TEST(Simulate, TraceLayoutAndRows) {
  Scenario s;
  s.simulation.duration = 0.105;  // 105 steps at 1 ms
  s.evaluation.settle_time = 0.05;
  s.simulation.record_every = 10;
  SimOptions opt;
  opt.record_trace = true;
  const SimResult r = simulate(s, opt);
  const std::vector<std::string> expected = {"t",     "base_angle", "q1",   "q2",   "dq1",  "dq2",   "q1_ref",
                                             "q2_ref", "e1",        "e2",   "tau1", "tau2", "rho1",  "rho2",
                                             "b_hat", "k_hat",      "chi1", "chi2"};
  EXPECT_EQ(r.trace.columns, expected);
  ASSERT_EQ(r.trace.rows(), 12u);  // t = 0, 0.01, ..., 0.1, and the last step 0.105
  EXPECT_EQ(r.trace.at(0, 0), 0.0);
  EXPECT_NEAR(r.trace.at(11, 0), 0.105, 1e-12);
  EXPECT_EQ(r.trace.at(0, r.trace.column("q2")), 1.0);  // initial joints (0, 1)
  EXPECT_EQ(r.trace.at(0, r.trace.column("chi1")), 0.1);
  // e = q - q_ref in every row
  for (std::size_t k = 0; k < r.trace.rows(); ++k)
    EXPECT_EQ(r.trace.at(k, r.trace.column("e1")),
              r.trace.at(k, r.trace.column("q1")) - r.trace.at(k, r.trace.column("q1_ref")));
}

TEST(Simulate, DivergingRunIsAResult) {
  Scenario s;
  s.controller = default_controller_params("ctc", 2);
  s.controller.set_gain("kp", 1e7);  // far beyond RK4's stability region at this dt
  s.controller.set_gain("kv", 1e4);
  s.simulation.dt = 0.01;
  SimOptions opt;
  opt.record_trace = true;
  const SimResult r = simulate(s, opt);
  EXPECT_TRUE(r.metrics.diverged);
  EXPECT_FALSE(r.metrics.success);
  EXPECT_GT(r.metrics.diverged_at, 0.0);
  EXPECT_LT(r.metrics.diverged_at, 1.0);
  EXPECT_TRUE(std::isnan(r.metrics.max_error_after_settle));
  EXPECT_NEAR(r.trace.at(r.trace.rows() - 1, 0), r.metrics.diverged_at, 1e-12);
  // The plant ran away: its reason names the plant and the step's end.
  const std::string& why = r.metrics.diverged_reason;
  EXPECT_EQ(why.rfind("plant: ", 0), 0u) << why;
  EXPECT_NE(why.find(" beyond 1000 rad"), std::string::npos) << why;
  EXPECT_NE(why.find(" at t = " + number_text(r.metrics.diverged_at) + " s"), std::string::npos) << why;
}

// A built-in law's non-finite torque is the controller's divergence, not the
// plant's: kp = 1e308 on a 3 rad error overflows CTC's first torque, which a
// torque limit would saturate into a finite one.
TEST(Simulate, ABuiltInLawsNonFiniteTorqueIsTheControllersDivergence) {
  for (const bool limited : {false, true}) {
    Scenario s;
    s.controller = default_controller_params("ctc", 2);
    s.controller.set_gain("kp", 1e308);
    s.initial.joint_angles[0] += 3.0;
    if (limited) s.actuators.torque_limit = {50.0, 50.0};
    const SimResult r = simulate(s);
    EXPECT_TRUE(r.metrics.diverged) << limited;
    EXPECT_EQ(r.metrics.diverged_reason, "controller ctc: non-finite torque on joint 0 at t = 0 s") << limited;
    EXPECT_EQ(r.metrics.diverged_at, s.simulation.dt) << limited;
  }
}

TEST(Simulate, FaultShowsInTheTraceAndAftcEstimatesIt) {
  Scenario s;
  s.simulation.duration = 12.0;
  s.simulation.record_every = 100;
  s.evaluation.settle_time = 8.0;  // judged 5 s after the fault
  FaultEvent f;
  f.actuator = 1;
  f.start = 3.0;
  f.effectiveness = 0.4;
  s.faults = {f};
  SimOptions opt;
  opt.record_trace = true;
  const SimResult r = simulate(s, opt);
  const Trace& t = r.trace;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const double time = t.at(k, 0);
    EXPECT_EQ(t.at(k, t.column("rho2")), time >= 3.0 ? 0.4 : 1.0);
    EXPECT_EQ(t.at(k, t.column("rho1")), 1.0);
  }
  // The adaptive gain grows once the fault bites: 1 - b_hat falls.
  const double b_hat = metric_value(r.metrics, "b_hat_final");
  EXPECT_GT(b_hat, 0.2);
  EXPECT_LE(b_hat, s.controller.gain("b_max")[0] + 1e-9);
  EXPECT_NEAR(metric_value(r.metrics, "effectiveness_estimate_final"), 1.0 - b_hat, 1e-15);
  EXPECT_TRUE(r.metrics.success);
}

TEST(Simulate, SampledDataControlHoldsTorqueOverThePeriod) {
  Scenario s = smooth_ctc(1e-3, 1.0);
  s.simulation.control_period = 5e-3;
  s.simulation.record_every = 1;
  SimOptions opt;
  opt.record_trace = true;
  const SimResult r = simulate(s, opt);
  const Trace& t = r.trace;
  const std::size_t tau = t.column("tau1");
  for (std::size_t k = 0; k + 1 < t.rows() - 1; ++k) {
    if ((k + 1) % 5 != 0)
      EXPECT_EQ(t.at(k, tau), t.at(k + 1, tau)) << k;
    else
      EXPECT_NE(t.at(k, tau), t.at(k + 1, tau)) << k;
  }
  // A short control period approaches continuous control.
  s.simulation.control_period = 1e-3;
  const SimResult fine = simulate(s, opt);
  s.simulation.control_period = 0.0;
  const SimResult cont = simulate(s, opt);
  EXPECT_LT(state_error(fine, cont), 1e-3);
  EXPECT_GT(state_error(r, cont), state_error(fine, cont));
}

TEST(Simulate, TorqueLimitSaturatesAppliedTorque) {
  Scenario s;
  s.simulation.duration = 3.0;
  s.evaluation.settle_time = 1.0;
  SimOptions opt;
  opt.record_trace = true;
  const SimResult free_run = simulate(s, opt);
  s.actuators.torque_limit = {1.0, 1.0};
  const SimResult limited = simulate(s, opt);
  EXPECT_GT(free_run.metrics.max_torque, 1.0);
  EXPECT_NE(final_row(free_run), final_row(limited));
  EXPECT_GT(limited.metrics.iae, free_run.metrics.iae);
}

TEST(Simulate, GeneralLinkCountsRunOnTheDynamicPath) {
  for (int n : {1, 3, 5}) {
    Scenario s;
    s.robot.links.assign(n, LinkParams{});
    s.plant.link_mass_scale.assign(n, 1.0);
    s.plant.link_inertia_scale.assign(n, 1.0);
    s.initial.joint_rates.assign(n, 0.0);
    s.reference.amplitude.assign(n, 0.5);  // q_d = 0.5 cos(0.5 t): at rest at t = 0
    s.reference.frequency.assign(n, 0.5);
    s.reference.phase.assign(n, M_PI / 2);
    s.reference.offset.assign(n, 0.0);
    s.initial.joint_angles.assign(n, 0.5);
    s.disturbance.amplitude.assign(n, 0.0);
    s.disturbance.frequency.assign(n, 1.0);
    s.disturbance.phase.assign(n, 0.0);
    s.controller = default_controller_params("ctc", n);
    s.controller.set_gain("kv", 4.0);
    s.controller.set_gain("kp", 4.0);
    s.simulation.duration = 6.0;
    const SimResult r = simulate(s);
    EXPECT_FALSE(r.metrics.diverged) << n;
    // Nominal model, no disturbance: CTC tracks exactly from a matched start.
    EXPECT_LT(r.metrics.max_error_after_settle, 1e-9) << n;
  }
}

// Reported: a 5-link AFTC scenario built in code, its per-joint arrays left
// at the paper's 2 entries, read past chi0. simulate() validates what it is
// given: a SpecError with the path of the first short array.
TEST(Simulate, AScenarioBuiltInCodeWithShortArraysIsRefusedWithItsPath) {
  Scenario s;  // the paper's 2-link defaults, AFTC
  s.robot.links.assign(5, LinkParams{});
  try {
    simulate(s);
    FAIL() << "a 5-link scenario with 2-entry arrays ran";
  } catch (const SpecError& e) {
    EXPECT_FALSE(e.path().empty());
    EXPECT_NE(e.message().find("expected 5"), std::string::npos) << e.what();
  }
  // The same with every array but the controller's gains made whole.
  const int n = 5;
  s.plant.link_mass_scale.assign(n, 1.0);
  s.plant.link_inertia_scale.assign(n, 1.0);
  s.initial.joint_rates.assign(n, 0.0);
  s.initial.joint_angles.assign(n, 0.0);
  s.reference.amplitude.assign(n, 0.5);
  s.reference.frequency.assign(n, 0.5);
  s.reference.phase.assign(n, 0.0);
  s.reference.offset.assign(n, 0.0);
  s.disturbance.amplitude.assign(n, 0.0);
  s.disturbance.frequency.assign(n, 1.0);
  s.disturbance.phase.assign(n, 0.0);
  try {
    simulate(s);
    FAIL() << "an AFTC with a 2-entry chi0 ran on 5 links";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path().rfind("/controller/gains/", 0), 0u) << e.what();
  }
}

TEST(Simulate, PlantScalesMakeTheModelUncertain) {
  Scenario s;
  s.controller = default_controller_params("ctc", s.n());
  s.disturbance.amplitude = {0.0, 0.0};
  s.initial.joint_rates = {0.2 * M_PI, 0.0};  // start on the reference: q_d'(0)
  s.simulation.duration = 8.0;
  const double exact = simulate(s).metrics.max_error_after_settle;
  s.plant.link_mass_scale = {1.3, 1.3};
  const double mismatched = simulate(s).metrics.max_error_after_settle;
  EXPECT_LT(exact, 1e-9);
  EXPECT_GT(mismatched, 1e-4);
}

}  // namespace
}  // namespace ftclab
