// One number from a batch of runs: a metric per sample, with a penalty for the
// samples that diverged, then an aggregate over the samples (mean, quantile,
// CVaR or max). The objective and every constraint of a tune spec are one of
// these.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/montecarlo/runner.hpp"
#include "core/scenario/scenario.hpp"
#include "core/util/document_fields.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {

enum class AggregateKind { mean, quantile, cvar, max };
inline constexpr AggregateKind kAggregateKinds[] = {AggregateKind::mean, AggregateKind::quantile, AggregateKind::cvar,
                                                    AggregateKind::max};
const char* to_string(AggregateKind a);

struct MetricAggregate {
  std::string metric = "max_error_after_settle";  // from metric_names() or the controller's estimates
  AggregateKind aggregate = AggregateKind::mean;
  // quantile: the level p in [0, 1]; cvar: the mean of the worst 1 - alpha
  // (alpha in [0, 1)); unused for mean and max.
  double alpha = 0.9;
  // What a diverged run (or a run with an error, or an undefined value)
  // counts as, in the metric's unit.
  double divergence_penalty = 10.0;
};

// The sample's value of the metric with the penalty applied.
double penalised_value(const MetricAggregate& m, const RunRecord& run);

// The aggregate of `values` (any order, at least one):
//   mean; quantile: type 7 (statistics.hpp quantile_sorted) at alpha;
//   cvar: the mean of the largest ceil((1 - alpha) n) values (at least one);
//   max. Throws std::invalid_argument for an empty input.
double aggregate(AggregateKind kind, double alpha, std::vector<double> values);

// A two-sided 95% confidence interval of the aggregate of the population
// that `values` (one per sample, any order) are drawn from, and how it was
// obtained (docs/optimizer.md, "Pareto tuning"): mean, Student t ("t");
// quantile, order statistics at 97.5% on each side, distribution-free
// ("order_statistics"; an end is NaN when n is too small for it); cvar, a
// percentile bootstrap of 2000 resamples with counter-based draws, the same
// for the same values ("bootstrap"); max, the sample maximum as the lower end
// and no upper end ("sample_max", hi NaN).
struct AggregateInterval {
  double lo = 0.0, hi = 0.0;
  const char* method = "";
};
AggregateInterval aggregate_interval_95(AggregateKind kind, double alpha, const std::vector<double>& values);

// penalised_value of the runs of controller `c` of every sample, by sample index.
std::vector<double> penalised_values(const MetricAggregate& m, const std::vector<SampleOutcome>& samples, std::size_t c = 0);

// penalised_value over the runs of controller `c` of every sample, aggregated.
double aggregate_runs(const MetricAggregate& m, const std::vector<SampleOutcome>& samples, std::size_t c = 0);

// The fields of a metric aggregate ("/metric", "/aggregate", "/alpha",
// "/divergence_penalty"): a document lists them at its own place with prefixed().
const DocumentFields& metric_aggregate_fields();

// Reads those keys from `o` (an object that may have others, checked by
// its caller). The metric must be defined for `controller` (one of
// metric_names() or of the controller's estimates; diverged_at is undefined
// unless diverged). `default_penalty` is the divergence penalty when none is
// given. Throws SpecError at o.path(key).
MetricAggregate read_metric_aggregate(const spec::Object& o, const std::string& controller, const RobotParams& robot,
                                      double default_penalty);
nlohmann::json metric_aggregate_json(const MetricAggregate& m);

// Checks that metric `name` is defined for `controller`, as above.
void check_metric(const std::string& name, const std::string& path, const std::string& controller,
                  const RobotParams& robot);

}  // namespace ftclab
