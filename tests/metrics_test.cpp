// Metrics on synthetic step data with answers computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "core/sim/metrics.hpp"

namespace ftclab {
namespace {

TEST(Metrics, KnownAnswers) {
  // dt = 0.5, settle at 1.0: samples at t = 0.5, 1.0, 1.5.
  MetricsAccumulator acc(2, 0.5, 1.0, 0.25);
  const double e1[] = {0.5, -1.0}, e2[] = {0.2, 0.1}, e3[] = {-0.3, 0.0};
  const double t1[] = {1.0, -2.0}, t2[] = {3.0, 0.0}, t3[] = {3.0, 1.0};
  const double dq[] = {0.0, 0.0};
  acc.add(0.5, e1, dq, t1, 0.1);
  acc.add(1.0, e2, dq, t2, -0.4);
  acc.add(1.5, e3, dq, t3, 0.2);
  const Metrics m = acc.finish();
  EXPECT_DOUBLE_EQ(m.max_error_after_settle, 0.3);
  EXPECT_DOUBLE_EQ(m.rms_error_after_settle, std::sqrt(((0.04 + 0.01) / 2 + 0.09 / 2) / 2));
  EXPECT_DOUBLE_EQ(m.final_error, 0.3);
  EXPECT_DOUBLE_EQ(m.iae, (1.5 + 0.3 + 0.3) * 0.5);
  EXPECT_DOUBLE_EQ(m.itae, (0.5 * 1.5 + 1.0 * 0.3 + 1.5 * 0.3) * 0.5);
  EXPECT_DOUBLE_EQ(m.max_torque, 3.0);
  EXPECT_DOUBLE_EQ(m.control_energy, (5.0 + 9.0 + 10.0) * 0.5);
  EXPECT_DOUBLE_EQ(m.torque_variation, (2.0 + 2.0) + (0.0 + 1.0));
  EXPECT_DOUBLE_EQ(m.base_angle_max, 0.4);
  EXPECT_DOUBLE_EQ(m.base_angle_final, 0.2);
  EXPECT_FALSE(m.diverged);
  EXPECT_FALSE(m.success);  // 0.3 > 0.25
  EXPECT_TRUE(std::isnan(m.max_velocity_ratio));  // no velocity limits
  EXPECT_TRUE(std::isnan(m.max_velocity_ratio_joint));
}

TEST(Metrics, VelocityRatioIsThePeakOverJointsWithALimit) {
  // Joint 0 has no limit (its rates never count), joint 1 a limit of 2 rad/s, joint 2 of 0.5.
  const std::vector<double> limits = {NAN, 2.0, 0.5};
  for (bool within : {false, true}) {
    MetricsAccumulator acc(3, 0.1, 0.0, 1.0, limits, within);
    const double e[] = {0.0, 0.0, 0.0}, tau[] = {0.0, 0.0, 0.0};
    const double dq1[] = {100.0, -3.0, 0.2}, dq2[] = {-50.0, 1.0, -0.6}, dq3[] = {0.0, 0.5, 0.1};
    acc.add(0.1, e, dq1, tau, 0.0);  // ratios 1.5, 0.4
    acc.add(0.2, e, dq2, tau, 0.0);  // ratios 0.5, 1.2
    acc.add(0.3, e, dq3, tau, 0.0);
    const Metrics m = acc.finish();
    EXPECT_DOUBLE_EQ(m.max_velocity_ratio, 1.5);
    EXPECT_EQ(m.max_velocity_ratio_joint, 1);
    EXPECT_EQ(m.success, !within);  // the error is within tolerance; the rate is not
  }
  MetricsAccumulator slow(3, 0.1, 0.0, 1.0, limits, true);
  const double e[] = {0.0, 0.0, 0.0}, tau[] = {0.0, 0.0, 0.0}, dq[] = {9.0, 1.0, 0.5};
  slow.add(0.1, e, dq, tau, 0.0);
  const Metrics m = slow.finish();
  EXPECT_DOUBLE_EQ(m.max_velocity_ratio, 1.0);  // at the limit is within it
  EXPECT_EQ(m.max_velocity_ratio_joint, 2);     // the later joint reaches 1.0 after joint 1's 0.5
  EXPECT_TRUE(m.success);
  EXPECT_TRUE(std::isnan(m.max_effort_ratio));  // no effort limits given
}

TEST(Metrics, EffortRatioIsThePeakCommandedTorqueOverTheLimit) {
  MetricsAccumulator acc(2, 0.1, 0.0, 1.0, {}, false, {10.0, NAN});
  const double e[] = {0.0, 0.0}, dq[] = {0.0, 0.0}, tau1[] = {-4.0, 1e6}, tau2[] = {25.0, 0.0};
  acc.add(0.1, e, dq, tau1, 0.0);
  acc.add(0.2, e, dq, tau2, 0.0);
  acc.mark_diverged(0.3);
  const Metrics m = acc.finish();
  EXPECT_DOUBLE_EQ(m.max_effort_ratio, 2.5);  // joint 1 has no limit: its 1e6 N m does not count
  EXPECT_EQ(m.max_effort_ratio_joint, 0);
  EXPECT_DOUBLE_EQ(m.max_torque, 1e6);
  EXPECT_TRUE(std::isnan(m.max_velocity_ratio));
}

TEST(Metrics, SuccessNeedsErrorWithinTolerance) {
  MetricsAccumulator acc(1, 1.0, 0.0, 0.1);
  const double e[] = {0.05}, dq[] = {0.0}, tau[] = {0.0};
  acc.add(1.0, e, dq, tau, 0.0);
  EXPECT_TRUE(acc.finish().success);
}

TEST(Metrics, DivergedRunHasUndefinedErrorsAndNoSuccess) {
  MetricsAccumulator acc(1, 1.0, 0.0, 10.0);
  const double e[] = {0.05}, dq[] = {0.0}, tau[] = {0.0};
  acc.add(1.0, e, dq, tau, 0.0);
  acc.mark_diverged(2.0);
  const Metrics m = acc.finish();
  EXPECT_TRUE(m.diverged);
  EXPECT_EQ(m.diverged_at, 2.0);
  EXPECT_FALSE(m.success);
  EXPECT_TRUE(std::isnan(m.max_error_after_settle));
  const nlohmann::json j = metrics_to_json(m);
  EXPECT_TRUE(j["max_error_after_settle"].is_null());
  EXPECT_EQ(j["diverged"], true);
  EXPECT_EQ(j["diverged_at"], 2.0);
}

TEST(Metrics, NamesAndValuesLineUp) {
  Metrics m;
  m.iae = 4.5;
  m.success = true;
  const auto& names = metric_names();
  ASSERT_EQ(names.size(), metrics_to_json(m).size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "iae") {
      EXPECT_EQ(metric_value(m, i), 4.5);
    }
    if (names[i] == "success") {
      EXPECT_EQ(metric_value(m, i), 1.0);
    }
  }
}

}  // namespace
}  // namespace ftclab
