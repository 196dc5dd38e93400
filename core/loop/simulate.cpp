#include "core/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/controllers/registry.hpp"
#include "core/faults/actuator_faults.hpp"
#include "core/loop/lane_simulate.hpp"
#include "core/loop/rk4.hpp"
#include "core/loop/spatial_plant.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/signals/disturbance.hpp"
#include "core/signals/reference.hpp"

namespace ftclab {
namespace {

// Everything that depends on time only, computed once per distinct stage time.
template <int N>
struct TimeSignals {
  typename Dims<N>::VecN qd, dqd, ddqd, disturbance, rho, bias;
};

// Controller states are sized once, before the time-step loop (the law's own size).
template <class Plant>
struct PlantState {
  typename Plant::Pos q;   // positions
  typename Plant::Vel dq;  // velocities
  ControllerState x;
};

template <class Plant>
struct StageRates {
  typename Plant::Pos dq;   // position rates
  typename Plant::Vel ddq;  // accelerations
  ControllerState dx;
};

// The closed loop around a spatial plant (SpatialPlant<N>), one sample at a
// time; planar robots run on the lane driver (core/loop/lane_simulate.cpp).
template <int N, class Plant>
class Simulator {
 public:
  using D = Dims<N>;
  using State = PlantState<Plant>;
  using Rates = StageRates<Plant>;

  Simulator(const Scenario& s, const SimOptions& opt)
      : s_(s),
        opt_(opt),
        n_(s.n()),
        plant_(s, s.sensors.angle_noise_std == 0.0 && s.sensors.rate_noise_std == 0.0),
        reference_(s.reference),
        disturbance_(s.disturbance),
        faults_(s.faults, s.n()),
        description_(controller_description(s.controller.type)),
        controller_(make_controller<N>(s.controller, s.n())),
        metrics_(s) {
    const auto& limits = s.actuators.torque_limit;
    limit_.resize(n_);
    for (int i = 0; i < n_; ++i) limit_[i] = limits.empty() ? INFINITY : limits[i];
    tau_.setZero(n_);
    joint_torque_.setZero(n_);
    noise_.disturbance.setZero(n_);
    noise_.angle.setZero(n_);
    noise_.rate.setZero(n_);
    pose_.reserve(8);
  }

  SimResult run() {
    const double dt = s_.simulation.dt;
    const long long steps = s_.steps();
    const int period_steps = control_period_steps(s_);
    const int record_every = s_.simulation.record_every;

    State x = initial_state();
    SimResult result;
    // A streamed trace keeps one row in memory, handed to the sink when made.
    const bool tracing = opt_.record_trace || opt_.trace_sink;
    if (tracing) {
      start_trace(result.trace, opt_.trace_sink ? 1 : steps / record_every + 2);
      if (opt_.trace_sink) opt_.trace_sink->begin(result.trace.columns);
    }
    const auto emit = [&](double t, const State& at, const TimeSignals<N>& sig, const typename D::VecN& tau) {
      record(result.trace, t, at, sig, tau);
      if (!opt_.trace_sink) return;
      opt_.trace_sink->row(result.trace.values.data(), result.trace.values.size());
      result.trace.values.clear();  // keeps its capacity: no allocation per row
    };

    TimeSignals<N> sig0, sig_mid, sig1;
    signals_at(0.0, sig0);
    typename D::VecN tau1, tau_held;
    tau_held.setZero(n());
    const Eigen::Index states = x.x.size();
    for (Rates* k : {&rk_.k1, &rk_.k2, &rk_.k3, &rk_.k4}) k->dx.setZero(states);
    rk_.stage = x;
    State row_state = x;  // the state at a recorded row's time
    ControllerState dx_held = ControllerState::Zero(states);  // sampled-data control
    double t_end = 0.0;
    double upcoming = faults_.next_event_after(0.0);  // the first fault event after the current time

    for (long long k = 0; k < steps; ++k) {
      if (opt_.cancel && k % kCancelCheckSteps == 0 && opt_.cancel->load(std::memory_order_relaxed)) {
        result.interrupted = true;
        break;
      }
      const double t = static_cast<double>(k) * dt;
      const double t_next = static_cast<double>(k + 1) * dt;
      if (noisy_) draw_noise(k);
      const bool continuous = period_steps == 0;
      if (!continuous && k % period_steps == 0) {
        // Sampled-data control: tau held over the period, controller states by explicit Euler.
        control(t, sig0, x.q, x.dq, x.x, tau_held, dx_held);
        x.x += (period_steps * dt) * dx_held;
      }
      const bool emit_now = tracing && k % record_every == 0;
      if (emit_now) row_state = x;
      // The step [t, t_next) in intervals between fault events (docs/model.md, "Events"):
      // usually one, of length dt.
      for (double a = t;;) {
        if (upcoming <= a) upcoming = faults_.next_event_after(a);
        const auto [b, h, a_mid] = step_interval(a, t, t_next, dt, upcoming);
        if (a != t) signals_at(a, sig0);
        signals_at(a_mid, sig_mid, a_mid);
        signals_at(b, sig1, a_mid);
        faults_at(a, sig0, a_mid);  // the interval's own piece, also at its start
        Interval interval{*this, {a, a_mid, b}, {&sig0, &sig_mid, &sig1}, continuous ? nullptr : &tau_held,
                          a == t && continuous ? &tau1 : nullptr};
        rk4_step(interval, x, h, rk_);
        Plant::normalize(x.q);
        if (b == t_next) break;
        a = b;
      }
      if (!continuous) tau1 = tau_held;
      if (emit_now) {
        signals_at(t, sig_row_);
        emit(t, row_state, sig_row_, tau1);
      }
      t_end = t_next;
      sig0 = sig1;

      if (diverged(x)) {
        metrics_.mark_diverged(t_next);
        break;
      }
      typename D::VecN e = x.q.tail(n()) - sig1.qd;
      const typename D::VecN dq = x.dq.tail(n());
      metrics_.add(t_next, e.data(), dq.data(), tau1.data(), Plant::base_angle(x.q));
    }

    if (tracing) {
      typename D::VecN tau_end;
      if (period_steps == 0) {
        signals_at(t_end, sig0);
        rates(t_end, sig0, x, nullptr, rk_.k1, &tau_end);
      } else {
        tau_end = tau_held;
      }
      emit(t_end, x, sig0, tau_end);
      if (opt_.trace_sink) result.trace = Trace{};
    }

    result.metrics = metrics_.finish();
    for (const EstimateDescription& e : description_.estimates)
      result.metrics.estimates.push_back({e.metric, e.value(x.x.data())});
    return result;
  }

 private:
  struct Noise {
    typename D::VecN disturbance, angle, rate;
  };

  State initial_state() {
    State x;
    plant_.initial(s_, x.q, x.dq);
    x.x.resize(controller_->state_size());
    controller_->initial_state(x.x);
    return x;
  }

  // The signals at t, with the faults on the piece in force at `piece` (default t: the value from t on).
  void signals_at(double t, TimeSignals<N>& sig, double piece) const {
    reference_.at(t, sig.qd, sig.dqd, sig.ddqd);
    disturbance_.at(t, sig.disturbance);
    faults_at(t, sig, piece);
  }
  void signals_at(double t, TimeSignals<N>& sig) const { signals_at(t, sig, t); }
  void faults_at(double t, TimeSignals<N>& sig, double piece) const {
    sig.rho.resize(n());
    sig.bias.resize(n());
    for (int i = 0; i < n(); ++i) faults_.at(i, t, piece, sig.rho[i], sig.bias[i]);
  }

  // The closed loop over one interval [a, b] of a step, as the RK4 stepper
  // sees it (rk4.hpp): the signals at a, its midpoint and b; held: the
  // torque held over the step (sampled-data control), else the controller is
  // part of the state and its first stage's torque goes to *tau_first if given.
  struct Interval {
    using Scalar = double;
    using State = Simulator::State;
    using Rates = Simulator::Rates;
    Simulator& sim;
    double t[3];
    const TimeSignals<N>* sig[3];
    const typename D::VecN* held;
    typename D::VecN* tau_first;

    void rates(Rk4Stage at, const State& x, Rates& k) {
      const int i = static_cast<int>(at);
      sim.rates(t[i], *sig[i], x, held, k, at == Rk4Stage::start ? tau_first : nullptr);
    }
    template <int... W, class... K>
    void update(const State& x, double h, State& out, const K&... k) const {
      for (Eigen::Index i = 0; i < x.q.size(); ++i) out.q[i] = rk4_sum<W...>(x.q[i], h, k.dq[i]...);
      for (Eigen::Index i = 0; i < x.dq.size(); ++i) out.dq[i] = rk4_sum<W...>(x.dq[i], h, k.ddq[i]...);
      if (held == nullptr)
        for (Eigen::Index i = 0; i < x.x.size(); ++i) out.x[i] = rk4_sum<W...>(x.x[i], h, k.dx[i]...);
    }
  };

  // Noise held over step k (simulate.hpp).
  void draw_noise(long long k) {
    for (int i = 0; i < n(); ++i) {
      const StepNoise w = step_noise(s_, i, k);
      noise_.disturbance[i] = w.disturbance;
      noise_.angle[i] = w.angle;
      noise_.rate[i] = w.rate;
    }
  }

  // Controller output at (t, true state): measurement, nominal model terms, law.
  void control(double t, const TimeSignals<N>& sig, const typename Plant::Pos& q, const typename Plant::Vel& dq,
               const ControllerState& xc, typename D::VecN& tau, ControllerState& dx) {
    in_.t = t;
    in_.qr = q.tail(n()) + noise_.angle;
    in_.dqr = dq.tail(n()) + noise_.rate;
    in_.qd = sig.qd;
    in_.dqd = sig.dqd;
    in_.ddqd = sig.ddqd;
    plant_.controller_model(q, in_.qr, in_.dqr, in_.M, in_.C);
    controller_->compute(in_, xc, tau, dx);
  }

  // Stage derivatives at (t, x). With held == nullptr the controller runs at
  // this stage (continuous control) and its torque goes to *tau_out if given.
  void rates(double t, const TimeSignals<N>& sig, const State& x, const typename D::VecN* held, Rates& out,
             typename D::VecN* tau_out) {
    const typename D::VecN* tau = held;
    if (held == nullptr) {
      control(t, sig, x.q, x.dq, x.x, tau_, out.dx);
      tau = &tau_;
      if (tau_out) *tau_out = tau_;
    } else {
      out.dx.setZero(x.x.size());
    }
    for (int i = 0; i < n(); ++i) {
      const double saturated = std::clamp((*tau)[i], -limit_[i], limit_[i]);
      joint_torque_[i] = sig.rho[i] * saturated + sig.bias[i] + sig.disturbance[i] + noise_.disturbance[i];
    }
    plant_.accelerations(x.q, x.dq, joint_torque_, held == nullptr, out.ddq);
    Plant::position_rate(x.q, x.dq, out.dq);
  }

  bool diverged(const State& x) const {
    return !x.x.allFinite() || plant_.diverged(x.q, x.dq, kDivergenceBound);
  }

  void start_trace(Trace& trace, long long rows) const {
    trace.columns = trace_columns(n(), Plant::pose_columns(), controller_->state_names());
    trace.values.reserve(static_cast<std::size_t>(rows) * trace.columns.size());
  }

  void record(Trace& trace, double t, const State& x, const TimeSignals<N>& sig, const typename D::VecN& tau) const {
    pose_.clear();
    Plant::pose_values(x.q, pose_);
    TraceRow row;
    row.t = t;
    row.base_angle = Plant::base_angle(x.q);
    row.pose = pose_.data();
    row.pose_count = static_cast<int>(pose_.size());
    row.q = x.q.data() + (x.q.size() - n());
    row.dq = x.dq.data() + (x.dq.size() - n());
    row.q_ref = sig.qd.data();
    row.tau = tau.data();
    row.rho = sig.rho.data();
    row.n = n();
    row.x = x.x.data();
    row.states = static_cast<int>(x.x.size());
    append_trace_row(trace.values, row);
  }

  // Links, a compile-time constant for fixed N so that loops unroll.
  int n() const {
    if constexpr (D::kDynamic) return n_;
    else return N;
  }

  const Scenario& s_;
  SimOptions opt_;
  int n_;
  Plant plant_;
  Reference reference_;
  Disturbance disturbance_;
  FaultSchedule faults_;
  const ControllerDescription& description_;
  std::unique_ptr<Controller<N>> controller_;
  MetricsAccumulator metrics_;
  typename D::VecN limit_;
  Noise noise_;
  const bool noisy_ = has_noise(s_);
  // Scratch, reused by every stage.
  mutable std::vector<double> pose_;
  ControlInput<N> in_;
  typename D::VecN tau_, joint_torque_;
  Rk4Scratch<Interval> rk_;
  TimeSignals<N> sig_row_;
};

}  // namespace

std::size_t trace_column_count(const Scenario& s) {
  // A planar robot's trace has no pose columns: base_angle says it all.
  const std::vector<std::string> pose =
      s.robot.is_spatial() ? SpatialPlant<Eigen::Dynamic>::pose_columns() : std::vector<std::string>{};
  const int states = make_controller<Eigen::Dynamic>(s.controller, s.n())->state_size();
  return 2 + pose.size() + 6 * static_cast<std::size_t>(s.n()) + static_cast<std::size_t>(std::max(states, 0));
}

SimResult simulate(const Scenario& scenario, const SimOptions& options) {
  // A scenario built in code gets the checks of one read from JSON (per-joint
  // arrays of length n among them): nothing below reads past an array.
  validate(scenario);
  return simulate_validated(scenario, options);
}

SimResult simulate_validated(const Scenario& scenario, const SimOptions& options) {
  // Planar robots run on the lane driver (core/loop/lane_simulate.cpp), a lone run as a batch
  // of one, so that a lone run and its lane agree; spatial robots here.
  if (runs_in_lanes(scenario)) return simulate_lone(scenario, options);
  return dispatch_links(scenario.n(), [&]<int N>() { return Simulator<N, SpatialPlant<N>>(scenario, options).run(); });
}

}  // namespace ftclab
