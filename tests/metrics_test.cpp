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
  acc.add(0.5, e1, t1, 0.1);
  acc.add(1.0, e2, t2, -0.4);
  acc.add(1.5, e3, t3, 0.2);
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
}

TEST(Metrics, SuccessNeedsErrorWithinTolerance) {
  MetricsAccumulator acc(1, 1.0, 0.0, 0.1);
  const double e[] = {0.05}, tau[] = {0.0};
  acc.add(1.0, e, tau, 0.0);
  EXPECT_TRUE(acc.finish().success);
}

TEST(Metrics, DivergedRunHasUndefinedErrorsAndNoSuccess) {
  MetricsAccumulator acc(1, 1.0, 0.0, 10.0);
  const double e[] = {0.05}, tau[] = {0.0};
  acc.add(1.0, e, tau, 0.0);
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
