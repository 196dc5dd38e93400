#include "optimizer/aggregate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/controllers/registry.hpp"
#include "core/model/spatial_robot.hpp"
#include "core/montecarlo/statistics.hpp"
#include "core/sim/metrics.hpp"
#include "core/util/error.hpp"
#include "core/util/number_text.hpp"
#include "core/util/random.hpp"

namespace ftclab {

const char* to_string(AggregateKind a) {
  switch (a) {
    case AggregateKind::mean: return "mean";
    case AggregateKind::quantile: return "quantile";
    case AggregateKind::cvar: return "cvar";
    case AggregateKind::max: return "max";
  }
  return "unknown";
}

double penalised_value(const MetricAggregate& m, const RunRecord& run) {
  if (!run.ok() || run.metrics.diverged) return m.divergence_penalty;
  const double v = metric_value(run.metrics, m.metric);
  return std::isnan(v) ? m.divergence_penalty : v;
}

double aggregate(AggregateKind kind, double alpha, std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("aggregate: no values");
  switch (kind) {
    case AggregateKind::mean: {
      // Sorted summation: the mean of the same multiset is the same double.
      std::sort(values.begin(), values.end());
      return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
    }
    case AggregateKind::quantile:
      std::sort(values.begin(), values.end());
      return quantile_sorted(values, alpha);
    case AggregateKind::cvar:
      std::sort(values.begin(), values.end());
      return cvar_upper_sorted(values, alpha);
    case AggregateKind::max: return *std::max_element(values.begin(), values.end());
  }
  throw std::invalid_argument("aggregate: unknown kind");
}

std::vector<double> penalised_values(const MetricAggregate& m, const std::vector<SampleOutcome>& samples, std::size_t c) {
  std::vector<double> values;
  values.reserve(samples.size());
  for (const SampleOutcome& s : samples) values.push_back(penalised_value(m, s.runs.at(c)));
  return values;
}

double aggregate_runs(const MetricAggregate& m, const std::vector<SampleOutcome>& samples, std::size_t c) {
  return aggregate(m.aggregate, m.alpha, penalised_values(m, samples, c));
}

void check_metric(const std::string& name, const std::string& path, const std::string& controller,
                  const RobotParams& robot) {
  std::vector<std::string> names = metric_names();
  for (const EstimateDescription& e : controller_description(controller).estimates) names.push_back(e.metric);
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    for (const ControllerDescription* c : registered_controllers())
      for (const EstimateDescription& e : c->estimates)
        if (e.metric == name) throw SpecError(path, name + " is an estimate of " + c->name + ", undefined for " + controller);
    throw SpecError(path, "unknown metric \"" + name + "\"; the metrics of " + controller + " are " + list);
  }
  if (name == "diverged_at")
    throw SpecError(path, "diverged_at is undefined unless the run diverges; use \"diverged\" (0/1) instead");
  if (name == "max_velocity_ratio_joint" || name == "max_effort_ratio_joint")
    throw SpecError(path, name + " is a joint's index, not a figure to optimise; use " +
                              name.substr(0, name.size() - 6) + " instead");
  // Without limits the ratios are undefined in every run: the optimum would be the penalty's.
  const bool spatial = robot.is_spatial();
  if (name == "max_velocity_ratio" && !(spatial && has_limit(robot.spatial->velocity_limit)))
    throw SpecError(path, "max_velocity_ratio is undefined here: no actuated joint has a URDF <limit velocity>");
  if (name == "max_effort_ratio" && !(spatial && has_limit(robot.spatial->effort_limit)))
    throw SpecError(path, "max_effort_ratio is undefined here: no actuated joint has a URDF <limit effort>");
}

const DocumentFields& metric_aggregate_fields() {
  using T = FieldType;
  static const DocumentFields fields = [] {
    std::string metrics;
    for (const std::string& m : metric_names()) metrics += (metrics.empty() ? "" : ", ") + m;
    std::vector<std::string> aggregates;
    for (AggregateKind a : kAggregateKinds) aggregates.emplace_back(to_string(a));
    return DocumentFields({
        required(field("/metric", T::string, "", "The per-sample metric: " + metrics + ", or an estimate the controller reports (ftclab controllers).")),
        field("/aggregate", T::string, "", "Over the samples: mean; quantile at alpha; cvar, the mean of the worst 1 - alpha; max.", {}, aggregates),
        nullable(field("/alpha", T::number, "", "quantile: the level, in [0, 1]; cvar: in [0, 1); required for both (null for mean and max).", ValueRange::closed(0, 1))),
        field("/divergence_penalty", T::number, "", "What a diverged run counts as, in the metric's unit."),
    });
  }();
  return fields;
}

AggregateInterval aggregate_interval_95(AggregateKind kind, double alpha, const std::vector<double>& values) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (values.empty()) throw std::invalid_argument("aggregate_interval_95: no values");
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const auto n = static_cast<long long>(sorted.size());
  switch (kind) {
    case AggregateKind::mean: {
      const MeanInterval m = mean_with_interval(values);
      return {m.ci95.lo, m.ci95.hi, "t"};
    }
    case AggregateKind::quantile: {
      const long long lo = quantile_lower_rank(n, alpha, 0.975), hi = quantile_upper_rank(n, alpha, 0.975);
      return {lo > 0 ? sorted[static_cast<std::size_t>(lo - 1)] : kNaN,
              hi > 0 ? sorted[static_cast<std::size_t>(hi - 1)] : kNaN, "order_statistics"};
    }
    case AggregateKind::cvar: {
      constexpr int kResamples = 2000;
      constexpr std::uint64_t kStream = 0x626f6f7473747261ULL;  // "bootstra"
      std::vector<double> stats(kResamples), draw(sorted.size());
      for (int b = 0; b < kResamples; ++b) {
        for (std::size_t i = 0; i < draw.size(); ++i) {
          const std::uint64_t counter = static_cast<std::uint64_t>(b) * draw.size() + i;
          draw[i] = sorted[static_cast<std::size_t>(random_bits(static_cast<std::uint64_t>(n), kStream, counter) %
                                                    static_cast<std::uint64_t>(n))];
        }
        stats[static_cast<std::size_t>(b)] = aggregate(AggregateKind::cvar, alpha, draw);
      }
      std::sort(stats.begin(), stats.end());
      return {quantile_sorted(stats, 0.025), quantile_sorted(stats, 0.975), "bootstrap"};
    }
    case AggregateKind::max: return {sorted.back(), kNaN, "sample_max"};
  }
  throw std::logic_error("aggregate_interval_95: unknown aggregate");
}

MetricAggregate read_metric_aggregate(const spec::Object& o, const std::string& controller, const RobotParams& robot,
                                      double default_penalty) {
  MetricAggregate m;
  m.divergence_penalty = default_penalty;
  m.metric = spec::string(o.required("metric"), o.path("metric"));
  check_metric(m.metric, o.path("metric"), controller, robot);
  if (const nlohmann::json* a = o.find("aggregate"))
    m.aggregate = spec::enum_value<AggregateKind>(*a, o.path("aggregate"), kAggregateKinds);
  // null: no alpha (what metric_aggregate_json writes for mean and max).
  const nlohmann::json* alpha = o.find_nullable("alpha");
  if (m.aggregate == AggregateKind::quantile || m.aggregate == AggregateKind::cvar) {
    if (!alpha) throw SpecError(o.path("alpha"), std::string("required for the ") + to_string(m.aggregate) + " aggregate");
    m.alpha = spec::number(*alpha, o.path("alpha"));
    if (m.aggregate == AggregateKind::quantile && !(m.alpha >= 0 && m.alpha <= 1))
      throw SpecError::out_of_range(o.path("alpha"), "must be in [0, 1]", number_text(m.alpha));
    if (m.aggregate == AggregateKind::cvar && !(m.alpha >= 0 && m.alpha < 1))
      throw SpecError::out_of_range(o.path("alpha"), "must be in [0, 1)", number_text(m.alpha));
  } else if (alpha) {
    throw SpecError(o.path("alpha"), std::string("only the quantile and cvar aggregates take alpha, not ") +
                                         to_string(m.aggregate));
  }
  if (const nlohmann::json* p = o.find("divergence_penalty"))
    m.divergence_penalty = spec::number(*p, o.path("divergence_penalty"));
  return m;
}

nlohmann::json metric_aggregate_json(const MetricAggregate& m) {
  nlohmann::json j = {{"metric", m.metric}, {"aggregate", to_string(m.aggregate)}};
  j["alpha"] = m.aggregate == AggregateKind::quantile || m.aggregate == AggregateKind::cvar ? nlohmann::json(m.alpha)
                                                                                             : nlohmann::json(nullptr);
  j["divergence_penalty"] = m.divergence_penalty;
  return j;
}

}  // namespace ftclab
