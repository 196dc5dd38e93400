#include "optimizer/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/controllers/registry.hpp"
#include "core/montecarlo/statistics.hpp"
#include "core/sim/metrics.hpp"
#include "core/util/error.hpp"
#include "optimizer/spec_reader.hpp"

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

void check_metric(const std::string& name, const std::string& path, const std::string& controller) {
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
}

MetricAggregate read_metric_aggregate(const nlohmann::json& j, const std::string& path, const std::string& controller,
                                      double default_penalty) {
  MetricAggregate m;
  m.divergence_penalty = default_penalty;
  const auto find = [&](const char* key) -> const nlohmann::json* {
    const auto it = j.find(key);
    return it == j.end() || it->is_null() ? nullptr : &*it;
  };
  const nlohmann::json* metric = find("metric");
  if (!metric) throw SpecError(path + "/metric", "required");
  m.metric = spec::string(*metric, path + "/metric");
  check_metric(m.metric, path + "/metric", controller);

  if (const nlohmann::json* a = find("aggregate")) {
    const std::string& name = spec::string(*a, path + "/aggregate");
    bool found = false;
    for (AggregateKind k : {AggregateKind::mean, AggregateKind::quantile, AggregateKind::cvar, AggregateKind::max})
      if (name == to_string(k)) {
        m.aggregate = k;
        found = true;
      }
    if (!found)
      throw SpecError(path + "/aggregate", "must be one of \"mean\", \"quantile\", \"cvar\", \"max\", got \"" + name + "\"");
  }
  const nlohmann::json* alpha = find("alpha");
  if (m.aggregate == AggregateKind::quantile || m.aggregate == AggregateKind::cvar) {
    if (!alpha) throw SpecError(path + "/alpha", std::string("required for the ") + to_string(m.aggregate) + " aggregate");
    m.alpha = spec::finite_number(*alpha, path + "/alpha");
    if (m.aggregate == AggregateKind::quantile && !(m.alpha >= 0 && m.alpha <= 1))
      throw SpecError(path + "/alpha", "must be in [0, 1], got " + spec::fmt(m.alpha));
    if (m.aggregate == AggregateKind::cvar && !(m.alpha >= 0 && m.alpha < 1))
      throw SpecError(path + "/alpha", "must be in [0, 1), got " + spec::fmt(m.alpha));
  } else if (alpha) {
    throw SpecError(path + "/alpha", std::string("only the quantile and cvar aggregates take alpha, not ") +
                                         to_string(m.aggregate));
  }
  if (const nlohmann::json* p = find("divergence_penalty"))
    m.divergence_penalty = spec::finite_number(*p, path + "/divergence_penalty");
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
