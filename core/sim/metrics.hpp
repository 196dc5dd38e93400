// Closed-loop metrics, sampled at step ends t_k = k dt (k = 1..K); the torque
// paired with step k is the commanded torque of its first RK4 stage.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/sim/metric_sums.hpp"

namespace ftclab {

// A controller's estimate at the end of a run (its registry description names them).
struct Estimate {
  std::string metric;  // e.g. "b_hat_final"
  double value;
};

struct Metrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double max_error_after_settle = kNaN;  // max_i, t_k >= settle |e_i| [rad]
  double rms_error_after_settle = kNaN;  // sqrt(mean_k (1/n) sum_i e_i^2) over t_k >= settle [rad]
  double final_error = kNaN;             // max_i |e_i(t_K)| [rad]
  double iae = 0.0;                      // sum_k sum_i |e_i| dt [rad s]
  double itae = 0.0;                     // sum_k t_k sum_i |e_i| dt [rad s^2]
  double max_torque = 0.0;               // max_k max_i |tau_i| [N m]
  double control_energy = 0.0;           // sum_k ||tau_k||^2 dt [N^2 m^2 s]
  double torque_variation = 0.0;         // sum_k ||tau_k - tau_(k-1)||_1, chattering index [N m]
  double base_angle_max = 0.0;           // max_k |theta0| [rad]
  double base_angle_final = kNaN;        // theta0(t_K) [rad]
  // max_k max_i |qdot_i| / vmax_i over the joints with a velocity limit
  // (URDF <limit velocity>); > 1: a limit was exceeded. NaN without limits.
  double max_velocity_ratio = kNaN;
  double max_velocity_ratio_joint = kNaN;  // the joint (0-based) where it peaked
  // max_k max_i |tau_i| / effort_i over the joints with an effort limit (URDF
  // <limit effort>), tau commanded as for max_torque; > 1: the controller
  // asked for more than the actuator gives. NaN without limits.
  double max_effort_ratio = kNaN;
  double max_effort_ratio_joint = kNaN;
  bool diverged = false;
  double diverged_at = kNaN;             // [s], NaN (JSON null) unless diverged
  // Why (docs/model.md, "Divergence"): "controller C: non-finite torque on
  // joint i at t = ... s", "plant: joint i rate beyond 1000 rad/s at t = ... s";
  // empty unless diverged. Not a metric: no CSV column, not in metric_names().
  std::string diverged_reason;
  // !diverged && max_error_after_settle <= tolerance (and, when the scenario's
  // evaluation.within_velocity_limits asks, max_velocity_ratio <= 1)
  bool success = false;
  std::vector<Estimate> estimates;       // the controller's estimates, in its description's order
};

// A metric every run has, described once: the JSON and CSV name, its unit
// (SI as printed: "rad", "N m", "rad s²"; "" for a pure number, a joint index
// or a flag) and what it measures. The service serves the list
// (GET /api/v1/controllers, "metrics"); the page labels every table and axis
// from it.
struct MetricDescription {
  std::string name;
  std::string unit;
  std::string description;
  bool boolean = false;  // reads as 0/1 in CSV, true/false in JSON
};

// Every run's metrics in their fixed order (below).
const std::vector<MetricDescription>& metric_descriptions();
// [{"name", "unit", "description", "boolean"}], in that order.
nlohmann::json metric_descriptions_json();

// The metrics every run has, by name, in a fixed order (the JSON and CSV
// order; a controller's estimates follow them). Booleans read as 0/1;
// undefined values are NaN.
const std::vector<std::string>& metric_names();
bool is_boolean_metric(std::size_t index);
double metric_value(const Metrics& m, std::size_t index);
// Sets metric `index` (a boolean from v != 0).
void set_metric_value(Metrics& m, std::size_t index, double v);
// A metric of metric_names() or an estimate by name; NaN when the run has none of that name.
double metric_value(const Metrics& m, std::string_view name);

// {"max_error_after_settle": ..., ..., then the estimates}; NaN becomes null,
// booleans stay booleans.
nlohmann::json metrics_to_json(const Metrics& m);
// The diverged_reason key of a run's result document, beside its metrics: the text, or null.
nlohmann::json diverged_reason_json(const Metrics& m);
// A simulate run's document, as `ftclab simulate` prints it and a service
// simulate job's result holds it: {"metrics": ..., "diverged_reason": ...}.
nlohmann::json simulate_result_json(const Metrics& m);

struct Scenario;  // core/scenario/scenario.hpp

// The peak over time of max_i |v_i| / limit_i over the joints with a limit
// (> 0; NaN or a missing entry is none), and the joint where it was.
class PeakRatio {
 public:
  PeakRatio(const std::vector<double>& limit, int n);
  void add(const double* v);
  // Into the metric pair: NaN, NaN when no joint has a limit.
  void write(double& peak, double& joint) const;
  bool any() const { return !inverse_.empty(); }

 private:
  std::vector<double> inverse_;  // 1 / limit_i, 0 without one; empty: no joint has one
  double peak_ = 0.0;
  int joint_ = 0;
};

// Accumulates the metrics one step end at a time; allocation-free after construction.
class MetricsAccumulator {
 public:
  // velocity_limit, effort_limit: per joint, NaN (or an empty vector) where there is none.
  MetricsAccumulator(int n, double dt, double settle_time, double tolerance,
                     const std::vector<double>& velocity_limit = {}, bool within_velocity_limits = false,
                     const std::vector<double>& effort_limit = {});
  explicit MetricsAccumulator(const Scenario& s);  // the scenario's evaluation and the robot's limits
  // e, dq, tau: n values at step end t (tracking errors, joint rates, torques); base_angle: theta0(t).
  void add(double t, const double* e, const double* dq, const double* tau, double base_angle);
  // The velocity and effort peaks of add() alone, for a run whose sums are
  // accumulated elsewhere (lanes: finish(sums)); needed only with has_peaks().
  void add_peaks(const double* dq, const double* tau);
  bool has_peaks() const { return velocity_.any() || effort_.any(); }
  void mark_diverged(double t);
  // Final metrics; controller-state estimates are filled in by the caller.
  Metrics finish() const { return finish(sums_); }
  // The same from sums accumulated elsewhere with add_metric_step (MetricSums<T>::initial at the start).
  Metrics finish(const MetricSums<double>& sums) const;
  double dt() const { return dt_; }
  double settle_time() const { return settle_time_; }

 private:
  int n_;
  double dt_, settle_time_, tolerance_;
  PeakRatio velocity_, effort_;
  bool within_velocity_limits_;
  bool diverged_ = false;
  double diverged_at_ = Metrics::kNaN;
  MetricSums<double> sums_;
  bool has_tau_ = false;
};

}  // namespace ftclab
