#include "core/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/model/spatial_robot.hpp"
#include "core/scenario/scenario.hpp"

namespace ftclab {
namespace {

struct Field {
  MetricDescription doc;
  double Metrics::*number = nullptr;
  bool Metrics::*flag = nullptr;
};

// Units are SI as the page prints them ("N m", "rad s²"); "" for a pure
// number (a ratio, a joint index, a flag), stated, never left out.
const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      {{"max_error_after_settle", "rad", "max over t >= settle_time and joints of |e_i|"}, &Metrics::max_error_after_settle},
      {{"rms_error_after_settle", "rad", "RMS over t >= settle_time and joints of e_i"}, &Metrics::rms_error_after_settle},
      {{"final_error", "rad", "max_i |e_i| at the end"}, &Metrics::final_error},
      {{"iae", "rad s", "integral of sum_i |e_i| dt"}, &Metrics::iae},
      {{"itae", "rad s²", "integral of t sum_i |e_i| dt"}, &Metrics::itae},
      {{"max_torque", "N m", "max over time and joints of the commanded |tau_i|"}, &Metrics::max_torque},
      {{"control_energy", "N² m² s", "integral of ||tau||^2 dt"}, &Metrics::control_energy},
      {{"torque_variation", "N m", "sum of ||tau_k - tau_(k-1)||_1: the chattering index"}, &Metrics::torque_variation},
      {{"base_angle_max", "rad", "max over time of |theta0|"}, &Metrics::base_angle_max},
      {{"base_angle_final", "rad", "theta0 at the end"}, &Metrics::base_angle_final},
      {{"max_velocity_ratio", "", "max over time and joints of |qdot_i| / velocity limit_i; > 1: a limit exceeded"},
       &Metrics::max_velocity_ratio},
      {{"max_velocity_ratio_joint", "", "the joint (0-based) where max_velocity_ratio peaked"},
       &Metrics::max_velocity_ratio_joint},
      {{"max_effort_ratio", "", "max over time and joints of |tau_i| / effort limit_i; > 1: more than the actuator gives"},
       &Metrics::max_effort_ratio},
      {{"max_effort_ratio_joint", "", "the joint (0-based) where max_effort_ratio peaked"}, &Metrics::max_effort_ratio_joint},
      {{"diverged", "", "the run blew up", true}, nullptr, &Metrics::diverged},
      {{"diverged_at", "s", "when it diverged (null unless diverged)"}, &Metrics::diverged_at},
      {{"success", "", "not diverged and max_error_after_settle <= tolerance", true}, nullptr, &Metrics::success},
  };
  return f;
}

}  // namespace

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Field& f : fields()) v.push_back(f.doc.name);
    return v;
  }();
  return names;
}

const std::vector<MetricDescription>& metric_descriptions() {
  static const std::vector<MetricDescription> docs = [] {
    std::vector<MetricDescription> v;
    for (const Field& f : fields()) v.push_back(f.doc);
    return v;
  }();
  return docs;
}

nlohmann::json metric_descriptions_json() {
  nlohmann::json all = nlohmann::json::array();
  for (const MetricDescription& d : metric_descriptions())
    all.push_back({{"name", d.name}, {"unit", d.unit}, {"description", d.description}, {"boolean", d.boolean}});
  return all;
}

bool is_boolean_metric(std::size_t index) { return fields().at(index).flag != nullptr; }

double metric_value(const Metrics& m, std::size_t index) {
  const Field& f = fields().at(index);
  return f.number ? m.*f.number : (m.*f.flag ? 1.0 : 0.0);
}

void set_metric_value(Metrics& m, std::size_t index, double v) {
  const Field& f = fields().at(index);
  if (f.number) m.*f.number = v;
  else m.*f.flag = v != 0.0;
}

double metric_value(const Metrics& m, std::string_view name) {
  const auto& f = fields();
  for (std::size_t k = 0; k < f.size(); ++k)
    if (name == f[k].doc.name) return metric_value(m, k);
  for (const Estimate& e : m.estimates)
    if (e.metric == name) return e.value;
  return std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json metrics_to_json(const Metrics& m) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field& f : fields()) {
    if (f.flag) {
      j[f.doc.name] = m.*f.flag;
    } else {
      const double v = m.*f.number;
      j[f.doc.name] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    }
  }
  for (const Estimate& e : m.estimates)
    j[e.metric] = std::isfinite(e.value) ? nlohmann::json(e.value) : nlohmann::json(nullptr);
  return j;
}

PeakRatio::PeakRatio(const std::vector<double>& limit, int n) {
  std::vector<double> inverse(n, 0.0);
  bool any = false;
  for (int i = n - 1; i >= 0; --i)
    if (i < static_cast<int>(limit.size()) && limit[i] > 0) {
      inverse[i] = 1.0 / limit[i];
      joint_ = i;  // the first joint with a limit until another peaks higher
      any = true;
    }
  if (any) inverse_ = std::move(inverse);
}

void PeakRatio::add(const double* v) {
  for (std::size_t i = 0; i < inverse_.size(); ++i) {
    const double ratio = std::abs(v[i]) * inverse_[i];
    if (ratio > peak_) {
      peak_ = ratio;
      joint_ = static_cast<int>(i);
    }
  }
}

void PeakRatio::write(double& peak, double& joint) const {
  peak = inverse_.empty() ? Metrics::kNaN : peak_;
  joint = inverse_.empty() ? Metrics::kNaN : joint_;
}

MetricsAccumulator::MetricsAccumulator(int n, double dt, double settle_time, double tolerance,
                                       const std::vector<double>& velocity_limit, bool within_velocity_limits,
                                       const std::vector<double>& effort_limit)
    : n_(n), dt_(dt), settle_time_(settle_time), tolerance_(tolerance), velocity_(velocity_limit, n),
      effort_(effort_limit, n), within_velocity_limits_(within_velocity_limits), last_e_(n, 0.0), last_tau_(n, 0.0) {}

MetricsAccumulator::MetricsAccumulator(const Scenario& s)
    : MetricsAccumulator(s.n(), s.simulation.dt, s.evaluation.settle_time, s.evaluation.tolerance,
                         s.robot.is_spatial() ? s.robot.spatial->velocity_limit : std::vector<double>{},
                         s.evaluation.within_velocity_limits,
                         s.robot.is_spatial() ? s.robot.spatial->effort_limit : std::vector<double>{}) {}

void MetricsAccumulator::add(double t, const double* e, const double* dq, const double* tau, double base_angle) {
  velocity_.add(dq);
  effort_.add(tau);
  double sum_abs = 0.0, sum_sq = 0.0, max_abs = 0.0;
  double tau_sq = 0.0, tau_max = 0.0, tau_change = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double a = std::abs(e[i]);
    sum_abs += a;
    sum_sq += e[i] * e[i];
    max_abs = std::max(max_abs, a);
    tau_sq += tau[i] * tau[i];
    tau_max = std::max(tau_max, std::abs(tau[i]));
    tau_change += std::abs(tau[i] - last_tau_[i]);
    last_e_[i] = e[i];
    last_tau_[i] = tau[i];
  }
  m_.iae += sum_abs * dt_;
  m_.itae += t * sum_abs * dt_;
  m_.max_torque = std::max(m_.max_torque, tau_max);
  m_.control_energy += tau_sq * dt_;
  if (has_tau_) m_.torque_variation += tau_change;
  has_tau_ = true;
  m_.base_angle_max = std::max(m_.base_angle_max, std::abs(base_angle));
  m_.base_angle_final = base_angle;
  m_.final_error = max_abs;
  if (t >= settle_time_) {
    m_.max_error_after_settle = samples_after_settle_ == 0 ? max_abs : std::max(m_.max_error_after_settle, max_abs);
    sum_sq_after_settle_ += sum_sq / n_;
    ++samples_after_settle_;
  }
}

nlohmann::json diverged_reason_json(const Metrics& m) {
  return m.diverged_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.diverged_reason);
}

nlohmann::json simulate_result_json(const Metrics& m) {
  return {{"metrics", metrics_to_json(m)}, {"diverged_reason", diverged_reason_json(m)}};
}

void MetricsAccumulator::mark_diverged(double t) {
  m_.diverged = true;
  m_.diverged_at = t;
}

Metrics MetricsAccumulator::finish() const {
  Metrics m = m_;
  velocity_.write(m.max_velocity_ratio, m.max_velocity_ratio_joint);
  effort_.write(m.max_effort_ratio, m.max_effort_ratio_joint);
  if (m.diverged) {  // tracking errors of a run that blew up are undefined, not "the worst so far"
    m.max_error_after_settle = m.rms_error_after_settle = m.final_error = Metrics::kNaN;
    m.max_velocity_ratio = m.max_velocity_ratio_joint = Metrics::kNaN;  // the rates ran away
    m.success = false;
    return m;
  }
  if (samples_after_settle_ > 0) m.rms_error_after_settle = std::sqrt(sum_sq_after_settle_ / samples_after_settle_);
  m.success = !m.diverged && samples_after_settle_ > 0 && m.max_error_after_settle <= tolerance_ &&
              !(within_velocity_limits_ && m.max_velocity_ratio > 1.0);
  return m;
}

}  // namespace ftclab
