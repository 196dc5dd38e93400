// Actuator effectiveness and bias over time from fault events.
#include <gtest/gtest.h>

#include "core/faults/actuator_faults.hpp"

namespace ftclab {
namespace {

FaultEvent event(int actuator, double start, double eff, FaultKind kind = FaultKind::step) {
  FaultEvent e;
  e.actuator = actuator;
  e.start = start;
  e.effectiveness = eff;
  e.kind = kind;
  return e;
}

double rho_at(const FaultSchedule& f, int i, double t) {
  double rho, bias;
  f.at(i, t, rho, bias);
  return rho;
}

TEST(Faults, HealthyWithoutEvents) {
  FaultSchedule f({}, 2);
  double rho = 0, bias = 1;
  f.at(1, 7.0, rho, bias);
  EXPECT_EQ(rho, 1.0);
  EXPECT_EQ(bias, 0.0);
}

TEST(Faults, StepFromItsStartOnOneActuatorOnly) {
  FaultSchedule f({event(0, 5.0, 0.7), event(1, 8.0, 0.8)}, 2);
  EXPECT_EQ(rho_at(f, 0, 4.999), 1.0);
  EXPECT_EQ(rho_at(f, 0, 5.0), 0.7);
  EXPECT_EQ(rho_at(f, 1, 5.0), 1.0);
  EXPECT_EQ(rho_at(f, 1, 8.0), 0.8);
}

TEST(Faults, LaterEventOverridesAndRampStartsFromTheValueInForce) {
  FaultEvent ramp = event(0, 4.0, 0.2, FaultKind::ramp);
  ramp.duration = 2.0;
  // Given out of order on purpose: the schedule sorts by start.
  FaultSchedule f({ramp, event(0, 1.0, 0.6)}, 1);
  EXPECT_EQ(rho_at(f, 0, 2.0), 0.6);
  EXPECT_NEAR(rho_at(f, 0, 5.0), 0.4, 1e-15);  // halfway from 0.6 to 0.2
  EXPECT_NEAR(rho_at(f, 0, 9.0), 0.2, 1e-15);
}

TEST(Faults, IntermittentAlternatesWithPeriodAndDuty) {
  FaultEvent e = event(0, 2.0, 0.3, FaultKind::intermittent);
  e.period = 1.0;
  e.duty = 0.25;
  e.bias = 0.5;
  FaultSchedule f({e}, 1);
  double rho, bias;
  f.at(0, 2.1, rho, bias);
  EXPECT_EQ(rho, 0.3);
  EXPECT_EQ(bias, 0.5);
  f.at(0, 2.5, rho, bias);
  EXPECT_EQ(rho, 1.0);
  EXPECT_EQ(bias, 0.0);
  EXPECT_EQ(rho_at(f, 0, 3.2), 0.3);
}

TEST(Faults, BiasOfAStepFault) {
  FaultEvent e = event(1, 1.0, 0.9);
  e.bias = -0.25;
  FaultSchedule f({e}, 2);
  double rho, bias;
  f.at(1, 3.0, rho, bias);
  EXPECT_EQ(rho, 0.9);
  EXPECT_EQ(bias, -0.25);
}

// steady_until: where the values stop being constant, and at() the same bits
// for any t and piece up to there (the lane driver looks them up only then).
TEST(Faults, SteadyUntilTheNextEventExceptWhileARampIsUnderWay) {
  FaultEvent ramp = event(1, 2.0, 0.4, FaultKind::ramp);
  ramp.duration = 1.0;
  FaultEvent blink = event(0, 5.0, 0.2, FaultKind::intermittent);
  blink.period = 0.5;
  blink.duty = 0.4;
  const FaultSchedule f({event(0, 1.0, 0.7), ramp, blink}, 2);
  EXPECT_EQ(f.steady_until(0.5), 1.0);
  EXPECT_EQ(f.steady_until(1.5), 2.0);
  EXPECT_EQ(f.steady_until(2.5), 2.5);  // the ramp is under way
  EXPECT_EQ(f.steady_until(3.5), 5.0);  // after its end: its end value
  EXPECT_DOUBLE_EQ(f.steady_until(5.1), 5.2);  // the intermittent fault's edges
  EXPECT_DOUBLE_EQ(f.steady_until(5.3), 5.5);
  for (const double piece : {0.5, 1.5, 3.5, 5.1, 5.3})
    for (int i = 0; i < 2; ++i) {
      double rho0, bias0;
      f.at(i, piece, piece, rho0, bias0);
      const double until = f.steady_until(piece);
      for (double later = piece; later < until && later < piece + 2.0; later += 0.0123) {
        double rho, bias;
        f.at(i, later + 0.01, later, rho, bias);
        EXPECT_EQ(rho, rho0) << "actuator " << i << " piece " << later;
        EXPECT_EQ(bias, bias0);
      }
    }
}

}  // namespace
}  // namespace ftclab
