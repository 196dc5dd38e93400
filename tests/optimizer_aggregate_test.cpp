// Aggregates against hand-computed answers, the divergence penalty, and the
// metric spec errors with their paths.
#include "optimizer/aggregate.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/scenario/scenario_json.hpp"
#include "core/sim/metrics.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

MetricAggregate read(const json& j, const std::string& path, const std::string& controller,
                     const RobotParams& robot = {}) {
  return read_metric_aggregate(spec::Object(j, path, metric_aggregate_fields().keys("")), controller, robot, 10.0);
}

SpecError read_error(const json& j, const std::string& c = "aftc", const RobotParams& robot = {}) {
  try {
    read(j, "/objective", c, robot);
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "no SpecError for " << j.dump();
  return SpecError("<none>", "<none>");
}

TEST(Aggregate, KnownAnswers) {
  const std::vector<double> v = {7, 3, 10, 1, 5, 9, 2, 8, 4, 6};  // 1..10, shuffled
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::mean, 0, v), 5.5);
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::max, 0, v), 10.0);
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::quantile, 0.9, v), 9.1);  // h = 9 * 0.9 = 8.1: 9 + 0.1 (10 - 9)
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::quantile, 0.5, v), 5.5);
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::quantile, 0.0, v), 1.0);
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::cvar, 0.9, v), 10.0);       // worst 10%: one value
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::cvar, 0.75, v), 9.0);       // ceil(2.5) = 3: (8 + 9 + 10) / 3
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::cvar, 0.0, v), 5.5);        // everything: the mean
  EXPECT_DOUBLE_EQ(aggregate(AggregateKind::cvar, 0.99, {4.0}), 4.0);  // at least one value
  EXPECT_THROW(aggregate(AggregateKind::mean, 0, {}), std::invalid_argument);
}

TEST(Aggregate, TheMeanDoesNotDependOnTheOrder) {
  std::vector<double> v = {1e16, 1.0, -1e16, 3.0, 0.1, 0.2, 0.3};
  const double m = aggregate(AggregateKind::mean, 0, v);
  std::reverse(v.begin(), v.end());
  EXPECT_EQ(aggregate(AggregateKind::mean, 0, v), m);
}

TEST(Aggregate, DivergedErroredAndUndefinedRunsCountAsThePenalty) {
  MetricAggregate m;
  m.metric = "max_error_after_settle";
  m.divergence_penalty = 7.5;
  RunRecord ok;
  ok.metrics.max_error_after_settle = 0.02;
  EXPECT_EQ(penalised_value(m, ok), 0.02);
  RunRecord diverged = ok;
  diverged.metrics.diverged = true;
  EXPECT_EQ(penalised_value(m, diverged), 7.5);
  RunRecord error = ok;
  error.error = "boom";
  EXPECT_EQ(penalised_value(m, error), 7.5);
  RunRecord undefined;  // max_error_after_settle NaN
  EXPECT_EQ(penalised_value(m, undefined), 7.5);

  std::vector<SampleOutcome> samples(4);
  for (auto& s : samples) s.runs = {ok};
  samples[2].runs = {diverged};
  m.aggregate = AggregateKind::mean;
  EXPECT_DOUBLE_EQ(aggregate_runs(m, samples), (3 * 0.02 + 7.5) / 4);
}

TEST(Aggregate, ParsesAndWritesBack) {
  const json j = {{"metric", "max_torque"}, {"aggregate", "quantile"}, {"alpha", 0.99}, {"divergence_penalty", 500}};
  const MetricAggregate m = read(j, "/constraints/0", "ctc");
  EXPECT_EQ(m.metric, "max_torque");
  EXPECT_EQ(m.aggregate, AggregateKind::quantile);
  EXPECT_EQ(m.alpha, 0.99);
  EXPECT_EQ(m.divergence_penalty, 500);
  EXPECT_EQ(metric_aggregate_json(m), j);
  const MetricAggregate d = read({{"metric", "iae"}}, "/objective", "aftc");
  EXPECT_EQ(d.aggregate, AggregateKind::mean);
  EXPECT_EQ(d.divergence_penalty, 10.0);
  EXPECT_TRUE(metric_aggregate_json(d)["alpha"].is_null());
}

TEST(Aggregate, ErrorsNameTheField) {
  EXPECT_EQ(read_error(json::object()).path(), "/objective/metric");
  const SpecError unknown = read_error({{"metric", "max_eror"}});
  EXPECT_EQ(unknown.path(), "/objective/metric");
  EXPECT_NE(unknown.message().find("max_error_after_settle"), std::string::npos);  // lists the metrics
  EXPECT_EQ(read_error({{"metric", "iae"}, {"aggregate", "median"}}).path(), "/objective/aggregate");
  EXPECT_EQ(read_error({{"metric", "iae"}, {"aggregate", "cvar"}}).path(), "/objective/alpha");  // required
  EXPECT_EQ(read_error({{"metric", "iae"}, {"aggregate", "cvar"}, {"alpha", 1.0}}).path(), "/objective/alpha");
  EXPECT_EQ(read_error({{"metric", "iae"}, {"aggregate", "quantile"}, {"alpha", -0.1}}).path(), "/objective/alpha");
  EXPECT_EQ(read_error({{"metric", "iae"}, {"aggregate", "mean"}, {"alpha", 0.5}}).path(), "/objective/alpha");
  EXPECT_EQ(read_error({{"metric", "iae"}, {"divergence_penalty", "big"}}).path(), "/objective/divergence_penalty");
  EXPECT_EQ(read_error({{"metric", "b_hat_final"}}, "ctc").path(), "/objective/metric");
  EXPECT_EQ(read_error({{"metric", "diverged_at"}}).path(), "/objective/metric");
  // Joint indices are no objectives; the limit ratios need the limits (the planar robot has none).
  EXPECT_EQ(read_error({{"metric", "max_velocity_ratio_joint"}}).path(), "/objective/metric");
  EXPECT_NE(read_error({{"metric", "max_velocity_ratio"}}).message().find("no actuated joint has a URDF <limit velocity>"),
            std::string::npos);
  EXPECT_EQ(read_error({{"metric", "max_effort_ratio"}}).path(), "/objective/metric");
  const Scenario arm = load_scenario_file(std::string(FTCLAB_EXAMPLES_DIR) + "/robots/arm7_fault.json");
  EXPECT_EQ(read({{"metric", "max_velocity_ratio"}}, "/objective", "aftc", arm.robot).metric, "max_velocity_ratio");
}

}  // namespace
}  // namespace ftclab
