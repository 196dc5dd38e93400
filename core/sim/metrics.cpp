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
      effort_(effort_limit, n), within_velocity_limits_(within_velocity_limits) {
  for (int k = 0; k < MetricSums<double>::kCount; ++k) sums_.v[k] = MetricSums<double>::initial(k);
  for (double& tau : sums_.last_tau) tau = 0.0;
}

MetricsAccumulator::MetricsAccumulator(const Scenario& s)
    : MetricsAccumulator(s.n(), s.simulation.dt, s.evaluation.settle_time, s.evaluation.tolerance,
                         s.robot.is_spatial() ? s.robot.spatial->velocity_limit : std::vector<double>{},
                         s.evaluation.within_velocity_limits,
                         s.robot.is_spatial() ? s.robot.spatial->effort_limit : std::vector<double>{}) {}

void MetricsAccumulator::add(double t, const double* e, const double* dq, const double* tau, double base_angle) {
  add_peaks(dq, tau);
  lanes::add_metric_step(sums_, n_, has_tau_, t, dt_, settle_time_, e, tau, base_angle);
  has_tau_ = true;
}

void MetricsAccumulator::add_peaks(const double* dq, const double* tau) {
  velocity_.add(dq);
  effort_.add(tau);
}

nlohmann::json diverged_reason_json(const Metrics& m) {
  return m.diverged_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.diverged_reason);
}

nlohmann::json simulate_result_json(const Metrics& m) {
  return {{"metrics", metrics_to_json(m)}, {"diverged_reason", diverged_reason_json(m)}};
}

void MetricsAccumulator::mark_diverged(double t) {
  diverged_ = true;
  diverged_at_ = t;
}

Metrics MetricsAccumulator::finish(const MetricSums<double>& sums) const {
  using S = MetricSums<double>;
  Metrics m;
  m.iae = sums.v[S::iae];
  m.itae = sums.v[S::itae];
  m.max_torque = sums.v[S::max_torque];
  m.control_energy = sums.v[S::control_energy];
  m.torque_variation = sums.v[S::torque_variation];
  m.base_angle_max = sums.v[S::base_angle_max];
  m.base_angle_final = sums.v[S::base_angle_final];
  m.final_error = sums.v[S::final_error];
  m.max_error_after_settle = sums.v[S::max_error_after_settle];
  m.diverged = diverged_;
  m.diverged_at = diverged_at_;
  velocity_.write(m.max_velocity_ratio, m.max_velocity_ratio_joint);
  effort_.write(m.max_effort_ratio, m.max_effort_ratio_joint);
  if (m.diverged) {  // tracking errors of a run that blew up are undefined, not "the worst so far"
    m.max_error_after_settle = m.rms_error_after_settle = m.final_error = Metrics::kNaN;
    m.max_velocity_ratio = m.max_velocity_ratio_joint = Metrics::kNaN;  // the rates ran away
    m.success = false;
    return m;
  }
  const double samples = sums.v[S::samples_after_settle];
  if (samples > 0) m.rms_error_after_settle = std::sqrt(sums.v[S::sum_sq_after_settle] / samples);
  m.success = !m.diverged && samples > 0 && m.max_error_after_settle <= tolerance_ &&
              !(within_velocity_limits_ && m.max_velocity_ratio > 1.0);
  return m;
}

}  // namespace ftclab
