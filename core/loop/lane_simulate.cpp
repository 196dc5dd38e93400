#include "core/loop/lane_simulate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <tuple>

#include "core/controllers/registry.hpp"
#include "core/faults/actuator_faults.hpp"
#include "core/loop/driver_lane_kernels.hpp"
#include "core/loop/lane_kernels.hpp"
#include "core/loop/planar_lanes.hpp"
#include "core/loop/spatial_lane_block.hpp"
#include "core/loop/spatial_plant.hpp"
#include "core/model/robot_model.hpp"
#include "core/model/spatial_robot.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/signals/disturbance.hpp"
#include "core/loop/lane_signals.hpp"
#include "core/signals/reference.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

// The gain names of built-in law `law` (its kBuiltInLaws index), scalar and per joint.
struct GainNames {
  std::span<const char* const> scalar, joint;
};
GainNames lane_law_gains(int law) {
  int k = 0;
#define FTCLAB_LAW_GAINS(name, Law) \
  if (law == k++) return {Law<double, 1>::kScalarGains, Law<double, 1>::kJointGains};
  FTCLAB_BUILT_IN_LAWS(FTCLAB_LAW_GAINS)
#undef FTCLAB_LAW_GAINS
  throw std::logic_error("no built-in law " + std::to_string(law));
}

// Why a run ended as diverged, found in the step loop (plain values, no
// allocation) and put into words once the run is over. Joints are 0-based,
// as the faults' actuator indices are.
inline constexpr std::size_t kReasonRoom = 320;  // a reason's longest text, about (divergence_text)

struct Divergence {
  enum Kind { none, torque, state, state_rate, plant_position, plant_velocity };
  Kind kind = none;
  int index = 0;         // the joint (torque), state, or plant coordinate (position or velocity k)
  bool finite = false;   // a plant coordinate beyond kDivergenceBound rather than NaN or infinite
  double t = 0.0;        // [s]: the stage's time for a torque or state rate, the step's end for a state or the plant
  explicit operator bool() const { return kind != none; }
};

// A velocity beyond the bound or not finite.
inline bool velocity_diverged(double v) { return !(std::abs(v) <= kDivergenceBound); }
// Not finite (written so that a loop over lanes vectorises).
inline bool not_finite(double v) { return !(std::abs(v) <= std::numeric_limits<double>::max()); }

// The plant coordinate k (of positions or velocities) that left its bound, or none.
template <class Loop, class Position, class Velocity>
Divergence plant_divergence(int n, Position position, Velocity velocity) {
  const auto at = [](Divergence::Kind kind, int k, double v) { return Divergence{kind, k, std::isfinite(v), 0.0}; };
  for (int k = 0; k < Loop::positions(n); ++k)
    if (Loop::position_diverged(k, position(k))) return at(Divergence::plant_position, k, position(k));
  for (int k = 0; k < Loop::velocities(n); ++k)
    if (velocity_diverged(velocity(k))) return at(Divergence::plant_velocity, k, velocity(k));
  return {};
}

// "controller super_twisting: non-finite torque on joint 2 at t = 1.0005 s",
// "plant: joint 3 rate beyond 1000 rad/s at t = 0.52 s", written into `out`
// (whose capacity the lane reserved: no allocation, so that a diverging lane
// allocates what a healthy one does).
template <class Loop>
void divergence_text(const Divergence& d, const std::string& controller, const std::vector<std::string>& state_names,
                     std::string& out) {
  char t[32];  // the time's shortest text (number_text, without a string)
  *std::to_chars(t, t + sizeof t - 1, d.t).ptr = '\0';
  const char* who = controller.c_str();
  const auto state = [&] { return state_names.at(static_cast<std::size_t>(d.index)).c_str(); };
  char text[320];
  switch (d.kind) {
    case Divergence::none: out.clear(); return;
    case Divergence::torque:
      std::snprintf(text, sizeof text, "controller %s: non-finite torque on joint %d at t = %s s", who, d.index, t);
      break;
    case Divergence::state:
      std::snprintf(text, sizeof text, "controller %s: non-finite state %s at t = %s s", who, state(), t);
      break;
    case Divergence::state_rate:
      std::snprintf(text, sizeof text, "controller %s: non-finite rate of state %s at t = %s s", who, state(), t);
      break;
    case Divergence::plant_position:
    case Divergence::plant_velocity: {
      const bool rate = d.kind == Divergence::plant_velocity;
      const int first_joint = rate ? Loop::kJointRates : Loop::kJointAngles;
      const bool planar_base = first_joint == 1;  // the base angle and rate alone
      char what[48];
      if (d.index >= first_joint)
        std::snprintf(what, sizeof what, "joint %d %s", d.index - first_joint, rate ? "rate" : "angle");
      else if (planar_base)
        std::snprintf(what, sizeof what, "%s", rate ? "base rate" : "base angle");
      else
        std::snprintf(what, sizeof what, "base %s %d", rate ? "velocity" : "position", d.index);
      const char* unit = d.index >= first_joint || planar_base ? (rate ? " rad/s" : " rad") : "";
      if (d.finite)
        std::snprintf(text, sizeof text, "plant: %s beyond %g%s at t = %s s", what, kDivergenceBound, unit, t);
      else
        std::snprintf(text, sizeof text, "plant: %s not finite at t = %s s", what, t);
      break;
    }
  }
  out.assign(text);
}

bool nominal_plant(const PlantScales& p) {
  auto all_one = [](const std::vector<double>& v) { return std::all_of(v.begin(), v.end(), [](double x) { return x == 1.0; }); };
  return p.base_mass_scale == 1.0 && p.base_inertia_scale == 1.0 && all_one(p.link_mass_scale) &&
         all_one(p.link_inertia_scale);
}

// The law's place in LaneKernelTable: a built-in law's, or the called law's.
int lane_law(const Scenario& s) {
  const int k = built_in_law_index(s.controller.type);
  return k >= 0 ? k : kLaneCalledLaw;
}

// What the driver knows of a plant: its rows in the block and its kernels,
// where the joints sit in its positions and velocities, its initial state,
// base angle, pose columns and divergence. A planar robot on the kernels of
// link count N (1, 2, 3 or kRuntimeLinks):
template <int N>
struct PlanarLoop {
  static constexpr int kN = N;
  template <int S>
  using Block = LaneBlock<N, S>;
  using Kernels = LaneKernelTable;
  static constexpr int kJointAngles = 1, kJointRates = 1;  // after the base angle and rate
  static constexpr int kPoseCount = 0;                     // base_angle says it all
  static const Kernels& kernels(SimdTarget t) { return lane_kernels(t); }
  static Kernels::Step step(const Kernels& k, int law) { return k.step[lane_link_slot(N)][law]; }
  static Kernels::Control control(const Kernels& k, int law) { return k.control[lane_link_slot(N)][law]; }
  static std::size_t work_bytes(const Kernels& k, int law) { return k.work_bytes[lane_link_slot(N)][law]; }
  static int positions(int n) { return n + 1; }
  static int velocities(int n) { return n + 1; }
  static std::vector<std::string> pose_columns() { return {}; }

  // Lane l's plant rows, and its initial state: the base rate from zero angular momentum.
  template <class B>
  static void fill(B& b, int l, const Scenario& s, double* q0, double* dq0) {
    const RobotModel plant = make_robot_model(s.robot, s.plant), nominal = make_robot_model(s.robot);
    const int n = s.n(), q = n + 1;
    lanes::Model<double, N> model;
    model.n = n;
    for (int k = 0; k < q; ++k) {
      b.inertial.J[k][l] = plant.J[k];
      b.inertial.nominal_J[k][l] = nominal.J[k];
      model.J[k] = plant.J[k];
      for (int m = 0; m < q; ++m) {
        b.inertial.G[k][m][l] = plant.G(k, m);
        b.inertial.nominal_G[k][m][l] = nominal.G(k, m);
        model.G[k][m] = plant.G(k, m);
      }
    }
    q0[0] = s.initial.base_angle;
    dq0[0] = 0.0;
    for (int i = 0; i < n; ++i) {
      q0[i + 1] = s.initial.joint_angles[i];
      dq0[i + 1] = s.initial.joint_rates[i];
    }
    lanes::Trig<double, N> trig;
    lanes::Dyn<double, N> dyn;
    lanes::body_trig(q0, trig, n);
    lanes::inertia(model, trig, dyn);
    double p = dyn.D[0][1] * dq0[1];
    for (int i = 1; i < n; ++i) p = p + dyn.D[0][i + 1] * dq0[i + 1];
    dq0[0] = -p / dyn.D[0][0];
  }

  // position(k) -> the lane's position k.
  template <class Position>
  static double base_angle(Position position) { return position(0); }
  // Every lane's base angle: the row of position 0.
  template <class B>
  static const double* base_angles(const B& b, double*) { return b.q[0]; }
  static void pose(const double*, double*) {}
  // Position k beyond the bound or not finite (plant_divergence checks the velocities alike).
  static bool position_diverged(int, double v) { return velocity_diverged(v); }
};

// A spatial robot (URDF), any number of joints up to kMaxLinks.
struct SpatialLoop {
  static constexpr int kN = kRuntimeLinks;
  template <int S>
  using Block = SpatialLoopBlock<S>;
  using Kernels = SpatialLaneKernelTable;
  static constexpr int kJointAngles = SpatialRows::kJointAngles, kJointRates = SpatialRows::kJointRates;
  static constexpr int kQuat = SpatialLaneBlock::kQuat;
  static constexpr int kPoseCount = 7;  // SpatialPlant::pose_columns
  static const Kernels& kernels(SimdTarget t) { return spatial_lane_kernels(t); }
  static LaneKernelTable::Step step(const Kernels& k, int law) { return k.step[law]; }
  static LaneKernelTable::Control control(const Kernels& k, int law) { return k.control[law]; }
  static std::size_t work_bytes(const Kernels& k, int law) { return k.work_bytes[law]; }
  static int positions(int n) { return n + 7; }
  static int velocities(int n) { return n + 6; }
  static std::vector<std::string> pose_columns() { return SpatialPlant<Eigen::Dynamic>::pose_columns(); }

  // Lane l's plant rows, and its initial state (SpatialPlant::initial: the
  // base turned by base_angle about z, the mass centre at the origin, zero momentum).
  template <class B>
  static void fill(B& b, int l, const Scenario& s, double* q0, double* dq0) {
    const SpatialRobot& robot = *s.robot.spatial;
    b.inertial.plant.set(l, scaled(robot, s.plant));
    b.inertial.nominal.set(l, robot);
    SpatialPlant<Eigen::Dynamic> plant(s, false);
    SpatialPlant<Eigen::Dynamic>::Pos x;
    SpatialPlant<Eigen::Dynamic>::Vel v;
    plant.initial(s, x, v);
    std::copy(x.data(), x.data() + x.size(), q0);
    std::copy(v.data(), v.data() + v.size(), dq0);
  }

  template <class Position>
  static double base_angle(Position position) {
    const double quat[4] = {position(kQuat), position(kQuat + 1), position(kQuat + 2), position(kQuat + 3)};
    return spatial_base_angle(quat);
  }
  // Every lane's base angle, into `out`.
  template <class B>
  static const double* base_angles(const B& b, double* out) {
    for (int l = 0; l < kBatchLanes; ++l) out[l] = base_angle([&](int k) { return b.q[k][l]; });
    return out;
  }
  static void pose(const double* q, double* out) { spatial_pose_values(q, out); }
  // Not finite anywhere, or a joint angle or any velocity beyond the bound
  // (the base may travel: its position is only checked for finiteness).
  static bool position_diverged(int k, double v) {
    return !std::isfinite(v) || (k >= kJointAngles && !(std::abs(v) <= kDivergenceBound));
  }
};

// Lanes of one batch: same robot, links, law, dt, steps and control period.
// Loop: the plant (PlanarLoop<N>, SpatialLoop); S: the block's room for
// controller states.
template <class Loop, int S>
class LaneDriver {
 public:
  static constexpr int N = Loop::kN;
  using Block = typename Loop::template Block<S>;
  using Kernels = typename Loop::Kernels;
  using Vec = typename Dims<N>::VecN;
  static constexpr int MaxN = kLawMaxN<N>;
  static constexpr int P = Block::P, V = Block::V;  // positions and velocities, at most

  LaneDriver(std::span<const Scenario* const> scenarios, const Kernels& kernels, const DriverLaneKernelTable& driver,
             const SimOptions& options)
      : kernels_(kernels), driver_(driver), options_(options), block_(std::make_unique<Block>()),
        saved_(std::make_unique<Snapshot[]>(kBatchLanes)), signal_rows_(std::make_unique<LaneSignalRows>()),
        metric_rows_(std::make_unique<LaneMetricRows>()) {
    *block_ = Block{};  // every row zero, the defaults set
    const Scenario& s0 = *scenarios[0];
    n_ = s0.n();
    law_ = lane_law(s0);
    for (const Scenario* s : scenarios) lanes_.push_back(std::make_unique<Lane>(*s, law_ == kLaneCalledLaw));
    width_ = static_cast<int>(lanes_.size());
    Block& b = *block_;
    b.n = n_;
    if constexpr (std::is_same_v<Loop, SpatialLoop>) {
      tree_ = std::make_unique<SpatialTree>(*s0.robot.spatial);
      b.tree = tree_.get();
    }
    if (law_ == kLaneCalledLaw) {
      call_ = std::make_unique<LaneCall<N, S>>();
      *call_ = LaneCall<N, S>{};
      call_->compute = &LaneDriver::compute_lanes;
      call_->context = this;
      b.call = call_.get();
    }
    if (const std::size_t bytes = Loop::work_bytes(kernels, law_); bytes > 0) {
      work_.reset(static_cast<std::byte*>(::operator new(bytes, std::align_val_t{64})));
      b.work = work_.get();
    }
    b.chunks = (width_ + kernels.width - 1) / kernels.width;
    for (double& h : b.h) h = s0.simulation.dt;
    b.exact = true;
    b.shared = true;
    for (int l = 0; l < width_; ++l) {
      const Scenario& s = *scenarios[l];
      const bool exact = s.sensors.angle_noise_std == 0.0 && s.sensors.rate_noise_std == 0.0;
      b.exact = b.exact && exact;
      b.shared = b.shared && exact && nominal_plant(s.plant);
      noisy_ = noisy_ || has_noise(s);
      fill_lane(l, s);
    }
    signal_rows_->share(n_, width_);
    metric_rows_->reset();
    for (int l = 0; l < kBatchLanes; ++l) metric_rows_->settle[l] = lanes_[l < width_ ? l : 0]->metrics.settle_time();
    b.states = states_;
    state_names_ = lanes_[0]->controller->state_names();  // one law per batch: the reasons' state names
    // Lanes beyond the batch (up to the kernel's register width) copy lane 0:
    // they compute harmless values nobody reads.
    padded_ = b.chunks * kernels.width;
    for (int l = width_; l < padded_; ++l) copy_lane(0, l);
    for (int l = width_; l < kBatchLanes; ++l) signal_rows_->copy_lane(0, l);
  }

  std::vector<SimResult> run() {
    Block& b = *block_;
    const Scenario& s0 = lanes_[0]->s;
    const double dt = s0.simulation.dt;
    const long long steps = s0.steps();
    const int period_steps = control_period_steps(s0);
    const int record_every = s0.simulation.record_every;
    std::vector<SimResult> results(width_);
    const bool tracing = width_ == 1 && (options_.record_trace || options_.trace_sink);
    Trace& trace = results[0].trace;
    if (tracing) {
      trace.columns = trace_columns(n_, Loop::pose_columns(), lanes_[0]->controller->state_names());
      trace.values.reserve(static_cast<std::size_t>(options_.trace_sink ? 1 : steps / record_every + 2) *
                           trace.columns.size());
      if (options_.trace_sink) options_.trace_sink->begin(trace.columns);
    }
    const auto step_fn = Loop::step(kernels_, law_);
    const auto control_fn = Loop::control(kernels_, law_);

    signals_at(0.0, 0, 0.0);
    double tau1[MaxN][kBatchLanes];
    double t_end = 0.0;
    bool interrupted = false;
    int active = width_;
    Snapshot before;

    for (long long k = 0; k < steps; ++k) {
      if (options_.cancel && k % kCancelCheckSteps == 0 && options_.cancel->load(std::memory_order_relaxed)) {
        interrupted = true;
        break;
      }
      const double t = static_cast<double>(k) * dt;
      const double t_mid = t + 0.5 * dt;
      const double t_next = static_cast<double>(k + 1) * dt;
      if (noisy_)
        for (int l = 0; l < width_; ++l)
          if (lanes_[l]->active && lanes_[l]->noisy) draw_noise(l, k);
      // The step [t, t_next), one interval of length dt unless a lane's fault
      // event falls inside it (docs/model.md, "Events").
      // Every stage of an interval is on the fault piece inside it.
      if (!(first_event_ > t)) {  // some lane's next event may have passed
        first_event_ = INFINITY;
        for (int l = 0; l < width_; ++l) {
          Lane& lane = *lanes_[l];
          if (!lane.active) continue;
          if (lane.upcoming <= t) lane.upcoming = lane.faults.next_event_after(t);
          first_event_ = std::min(first_event_, lane.upcoming);
        }
      }
      const bool split = first_event_ < t_next;
      if (split) {
        for (int l = 0; l < width_; ++l)
          if (lanes_[l]->active) faults_at(l, t, step_interval(t, t, t_next, dt, lanes_[l]->upcoming).mid, 0);
      } else {
        faults_of_active_lanes(t, t_mid, 0);  // every lane's interval is [t, t_next): its middle t_mid
      }
      if (!split) {
        const double times[] = {t_mid, t_next};
        const int slots[] = {1, 2};
        shared_signals(2, times, slots);
        faults_of_active_lanes(t_mid, t_mid, 1);
        faults_of_active_lanes(t_next, t_mid, 2);
      }
      const bool emit_now = tracing && k % record_every == 0;
      if (emit_now) snapshot(0, before);
      const bool continuous = period_steps == 0;
      if (!continuous && k % period_steps == 0) {
        control_fn(&b);
        const double held_for = period_steps * dt;
        for (int l = 0; l < padded_; ++l) {
          for (int i = 0; i < n(); ++i) b.tau_held[i][l] = b.tau[i][l];
          for (int i = 0; i < states_; ++i) b.x[i][l] += held_for * b.dx[i][l];
        }
        if (emit_now) snapshot(0, before);  // the controller states as the row shows them
      }
      if (split) {
        split_step(t, t_next, dt, step_fn, !continuous);
        first_event_ = -INFINITY;  // the lanes' next events moved on
      } else {
        step_fn(&b, !continuous);
      }
      std::memcpy(tau1, continuous ? b.tau : b.tau_held, sizeof(tau1));
      if (emit_now) emit(trace, t, before, 0, tau1);
      t_end = t_next;
      std::swap(b.slot[0], b.slot[2]);  // the step's end is the next step's start
      const typename Block::Signals& now = b.sig[b.slot[0]];

      bool suspect[kBatchLanes];
      suspects(tau1, suspect);
      for (int l = 0; l < width_; ++l) {
        Lane& lane = *lanes_[l];
        if (!lane.active) continue;
        if (const Divergence d = suspect[l] ? diverged(l, t, t_next, tau1) : Divergence{}) {
          lane.divergence = d;
          lane.metrics.mark_diverged(t_next);
          lane.final_metrics = lane.metrics.finish(metric_rows_->lane(l));  // its sums up to the step before
          lane.active = false;
          --active;
          first_event_ = -INFINITY;  // no longer among the lanes of first_event_ and the faults' steady range
          copy_states(l, lane.final_x);
          if (width_ > 1) restore_initial(l);  // harmless values for its batch mates' registers
          continue;
        }
        if (!lane.metrics.has_peaks()) continue;
        double dq[MaxN], tau[MaxN];
        for (int i = 0; i < n(); ++i) {
          dq[i] = b.dq[Loop::kJointRates + i][l];
          tau[i] = tau1[i][l];
        }
        lane.metrics.add_peaks(dq, tau);
      }
      if (active == 0) break;
      // Every lane's sums on lanes (a diverged lane's are left behind: its final_metrics hold).
      driver_.metrics(*metric_rows_, {n(), padded_, k > 0, t_next, dt, b.q + Loop::kJointAngles, now.qd, tau1,
                                      Loop::base_angles(b, base_angle_)});
    }

    if (tracing) {
      faults_at(0, t_end, t_end, 0);  // the row shows the value from t_end on
      double tau_end[MaxN][kBatchLanes];
      if (period_steps == 0) {
        control_fn(&b);
        std::memcpy(tau_end, b.tau, sizeof(tau_end));
      } else {
        std::memcpy(tau_end, b.tau_held, sizeof(tau_end));
      }
      snapshot(0, before);
      emit(trace, t_end, before, 0, tau_end);
      if (options_.trace_sink) trace = Trace{};
    }

    for (int l = 0; l < width_; ++l) {
      Lane& lane = *lanes_[l];
      SimResult& r = results[l];
      r.interrupted = interrupted;
      r.metrics = lane.divergence ? std::move(lane.final_metrics) : lane.metrics.finish(metric_rows_->lane(l));
      if (lane.divergence) {
        divergence_text<Loop>(lane.divergence, lane.s.controller.type, state_names_, lane.reason);
        r.metrics.diverged_reason = std::move(lane.reason);
      }
      if (lane.active) copy_states(l, lane.final_x);
      for (const EstimateDescription& e : lane.description.estimates) r.metrics.estimates.push_back({e.metric, e.value(lane.final_x)});
    }
    return results;
  }

 private:
  struct Lane {
    Lane(const Scenario& sc, bool called)
        : s(sc), reference(sc.reference), disturbance(sc.disturbance), faults(sc.faults, sc.n()),
          description(controller_description(sc.controller.type)),
          controller(make_controller<N>(sc.controller, sc.n())),
          metrics(sc),
          upcoming(faults.next_event_after(0.0)) {
      reason.reserve(kReasonRoom);
      if (!called) return;
      // A called law's input and output, sized once: compute_lanes runs in the step loop.
      const int n = sc.n();
      for (auto* v : {&in.qr, &in.dqr, &in.qd, &in.dqd, &in.ddqd, &tau}) v->setZero(n);
      in.M.setZero(n, n);
      in.C.setZero(n, n);
      x.setZero(controller->state_size());
      dx.setZero(controller->state_size());
    }
    const Scenario& s;
    Reference reference;
    Disturbance disturbance;
    FaultSchedule faults;
    const ControllerDescription& description;
    std::unique_ptr<Controller<N>> controller;  // the law's initial state and state names
    MetricsAccumulator metrics;  // the run's metric settings and peaks; its sums are on lanes (metric_rows_)
    Metrics final_metrics;       // a diverged lane's, from the step before it diverged
    double upcoming;  // the lane's first fault event after the current time
    // Effectiveness and bias, the same on every piece of [steady_from, steady_until) (faults_at).
    double rho[MaxN], bias[MaxN];
    double steady_from = INFINITY, steady_until = -INFINITY;
    long long fault_values = 0;                       // how often rho and bias were looked up
    long long fault_values_in[3] = {-1, -1, -1};      // which of those each signal slot (sig[k]) holds
    bool active = true;
    Divergence divergence;  // why the lane stopped, when it diverged
    Divergence law_fault;   // a called law's first non-finite output, at any RK4 stage (compute_lanes)
    std::string reason;     // its text, room reserved up front (divergence_text)
    const bool noisy = has_noise(s);
    double q0[P], dq0[V];
    double x0[S], final_x[S];  // controller states at the start and at the end
    // A called law's hand-over (compute_lanes).
    ControlInput<N> in;
    ControllerState x, dx;
    Vec tau;
  };

  struct Snapshot {
    double q[P], dq[V], x[S], qd[MaxN], rho[MaxN];
  };

  void fill_lane(int l, const Scenario& s) {
    Block& b = *block_;
    Lane& lane = *lanes_[l];
    Loop::fill(b, l, s, lane.q0, lane.dq0);
    signal_rows_->set(l, n(), lane.reference, lane.disturbance);
    const auto& limits = s.actuators.torque_limit;
    for (int i = 0; i < n(); ++i) b.limit[i][l] = limits.empty() ? INFINITY : limits[i];
    if (law_ != kLaneCalledLaw) {
      const GainNames names = lane_law_gains(law_);
      for (std::size_t k = 0; k < names.scalar.size(); ++k) b.gain[k][l] = s.controller.gain(names.scalar[k])[0];
      for (std::size_t k = 0; k < names.joint.size(); ++k)
        for (int i = 0; i < n(); ++i) b.joint_gain[k][i][l] = s.controller.gain(names.joint[k])[i];
    }
    ControllerState x0;
    lane.controller->initial_state(x0);
    const int states = static_cast<int>(x0.size());
    if (l > 0 && states != states_) throw std::logic_error("lanes of one batch with different controller state sizes");
    states_ = states;
    if (states_ > S)
      throw ControllerFailure("controller " + s.controller.type + " has " + std::to_string(states_) +
                              " states; a run holds at most " + std::to_string(S));
    std::copy(x0.data(), x0.data() + states_, lane.x0);
    restore_initial(l);
  }

  void restore_initial(int l) {
    Block& b = *block_;
    const Lane& lane = *lanes_[l];
    for (int k = 0; k < positions(); ++k) b.q[k][l] = lane.q0[k];
    for (int k = 0; k < velocities(); ++k) b.dq[k][l] = lane.dq0[k];
    for (int k = 0; k < states_; ++k) b.x[k][l] = lane.x0[k];
  }

  // Copies every per-lane value of lane `from` to lane `to`.
  void copy_lane(int from, int to) {
    // The block is rows of kBatchLanes doubles (and a few scalars before them).
    auto* base = reinterpret_cast<double*>(&block_->inertial);
    auto* end = reinterpret_cast<double*>(block_.get() + 1);
    for (double* row = base; row + kBatchLanes <= end; row += kBatchLanes) row[to] = row[from];
  }

  // Lane l's controller states into `x`: no allocation, it runs in the step loop.
  void copy_states(int l, double* x) const {
    for (int k = 0; k < states_; ++k) x[k] = block_->x[k][l];
  }

  // The signals of every lane at t into slot `slot` (on lanes: driver_lane_kernels),
  // the faults of every active lane on the piece in force at `piece`.
  void signals_at(double t, int slot, double piece) {
    shared_signals(1, &t, &slot);
    faults_of_active_lanes(t, piece, slot);
  }

  // The reference and disturbance of every lane at t[k] into slot[k], k < count (at most kSharedSignalTimes).
  void shared_signals(int count, const double* t, const int* slot) {
    if (signal_rows_->uniform) {
      LaneSignalsOut out[lanes::kSharedSignalTimes];
      for (int k = 0; k < count; ++k) out[k] = signals_out(slot[k]);
      driver_.shared_signals(*signal_rows_, n(), padded_, t, count, out);
      return;
    }
    for (int k = 0; k < count; ++k) {
      for (double& time : times_) time = t[k];
      lane_signals(slot[k]);
    }
  }

  LaneSignalsOut signals_out(int slot) {
    typename Block::Signals& sig = block_->sig[block_->slot[slot]];
    return {sig.t, sig.qd, sig.dqd, sig.ddqd, sig.disturbance};
  }

  // The reference and disturbance of every lane, each at its times_[l], into slot `slot`.
  void lane_signals(int slot) { driver_.signals(*signal_rows_, n(), padded_, times_, signals_out(slot)); }

  // faults_at for every active lane; nothing to do while `piece` is in every
  // lane's steady range and no lane looked its values up since they were
  // written into this slot.
  void faults_of_active_lanes(double t, double piece, int slot) {
    const int at = block_->slot[slot];
    if (piece >= steady_from_ && piece < steady_until_ && faults_in_[at] == fault_lookups_) return;
    steady_from_ = -INFINITY;
    steady_until_ = INFINITY;
    for (int l = 0; l < width_; ++l) {
      const Lane& lane = *lanes_[l];
      if (!lane.active) continue;
      faults_at(l, t, piece, slot);
      steady_from_ = std::max(steady_from_, lane.steady_from);
      steady_until_ = std::min(steady_until_, lane.steady_until);
    }
    faults_in_[at] = fault_lookups_;
  }

  // Lane l's effectiveness and bias at t into slot `slot`, on the piece in
  // force at `piece`: looked up again only where the lane's values may change
  // (an event passed, a ramp under way), the same values either way, and
  // written only into a slot that does not hold them yet.
  void faults_at(int l, double t, double piece, int slot) {
    Lane& lane = *lanes_[l];
    if (!(piece >= lane.steady_from && piece < lane.steady_until)) {
      for (int i = 0; i < n(); ++i) lane.faults.at(i, t, piece, lane.rho[i], lane.bias[i]);
      lane.steady_from = piece;
      lane.steady_until = lane.faults.steady_until(piece);  // = piece under a ramp: looked up at every call
      ++lane.fault_values;
      ++fault_lookups_;
    }
    const int at = block_->slot[slot];
    if (lane.fault_values_in[at] == lane.fault_values) return;
    lane.fault_values_in[at] = lane.fault_values;
    typename Block::Signals& sig = block_->sig[at];
    for (int i = 0; i < n(); ++i) {
      sig.rho[i][l] = lane.rho[i];
      sig.bias[i][l] = lane.bias[i];
    }
  }

  // A step in which some lane has a fault event: each lane integrates up to
  // its events and on from them, in rounds of one interval per lane; a lane
  // whose step is done sits a round out (its state is put back). A lane with
  // no event inside the step takes one interval [t, t_next) of length dt,
  // with the values of an unsplit step, so that its bits do not depend on its
  // batch mates. The slots hold the first interval's start signals on entry
  // and every lane's signals at t_next on return.
  void split_step(double t, double t_next, double dt, LaneKernelTable::Step step_fn, bool held) {
    Block& b = *block_;
    double a[kBatchLanes];
    for (double& start : a) start = t;
    double tau_first[MaxN][kBatchLanes];
    for (bool first = true;; first = false) {
      bool any = false;
      bool idle[kBatchLanes] = {};
      double mids[kBatchLanes], ends[kBatchLanes];
      for (int l = 0; l < kBatchLanes; ++l) mids[l] = ends[l] = t_next;  // lanes that sit out: values nobody uses
      for (int l = 0; l < width_; ++l) {
        Lane& lane = *lanes_[l];
        if (!lane.active) continue;
        idle[l] = a[l] == t_next;
        if (idle[l]) {
          b.h[l] = 0.0;
          continue;
        }
        any = true;
        if (lane.upcoming <= a[l]) lane.upcoming = lane.faults.next_event_after(a[l]);
        const StepInterval interval = step_interval(a[l], t, t_next, dt, lane.upcoming);
        b.h[l] = interval.h;
        mids[l] = interval.mid;
        ends[l] = interval.end;
      }
      if (!any) break;
      // Every lane's signals at its interval's start (the first round's are in
      // place), middle and end, its faults on the piece of the middle.
      const auto at = [&](int slot, const double* times) {
        if (times) std::copy(times, times + kBatchLanes, times_);
        lane_signals(slot);
        for (int l = 0; l < width_; ++l)
          if (lanes_[l]->active && !idle[l]) faults_at(l, times_[l], mids[l], slot);
      };
      if (!first) at(0, a);
      at(1, mids);
      at(2, ends);
      for (int l = 0; l < width_; ++l)
        if (lanes_[l]->active && !idle[l]) a[l] = ends[l];
      for (int l = 0; l < width_; ++l)
        if (idle[l]) snapshot(l, saved_[l]);
      step_fn(&b, held);
      if (first) std::memcpy(tau_first, b.tau, sizeof(tau_first));
      for (int l = 0; l < width_; ++l)
        if (idle[l]) restore(l, saved_[l]);
    }
    // Every lane's end signals at t_next; the first round's torque as the step's own.
    signals_at(t_next, 2, t_next);
    std::memcpy(b.tau, tau_first, sizeof(tau_first));
    for (double& h : b.h) h = dt;
  }

  // Noise held over step k (simulate.hpp).
  void draw_noise(int l, long long k) {
    Block& b = *block_;
    for (int i = 0; i < n(); ++i) {
      const StepNoise w = step_noise(lanes_[l]->s, i, k);
      b.noise_disturbance[i][l] = w.disturbance;
      b.noise_angle[i][l] = w.angle;
      b.noise_rate[i][l] = w.rate;
    }
  }

  // The lanes that diverged() may find diverged (a superset): each row's test
  // over all lanes at once, in loops that vectorise.
  void suspects(const double (&tau)[MaxN][kBatchLanes], bool (&out)[kBatchLanes]) const {
    const Block& b = *block_;
    bool bad[kBatchLanes] = {};
    const auto any_of = [&](const double(&row)[kBatchLanes], auto test) {
      for (int l = 0; l < kBatchLanes; ++l) bad[l] = bad[l] | test(row[l]);
    };
    for (int i = 0; i < n(); ++i) any_of(tau[i], not_finite);
    for (int k = 0; k < states_; ++k) any_of(b.x[k], not_finite);
    for (int k = 0; k < positions(); ++k) any_of(b.q[k], [k](double v) { return Loop::position_diverged(k, v); });
    for (int k = 0; k < velocities(); ++k) any_of(b.dq[k], velocity_diverged);
    for (int l = 0; l < kBatchLanes; ++l) out[l] = bad[l] || law_faulted_;
  }

  // Lane l after the step [t, t_next) whose first stage commanded `tau`: the
  // controller's non-finite output (a called law's at any stage, a built-in
  // law's first-stage torque) or state first (it would make the plant's state
  // non-finite too), then the plant's bound.
  Divergence diverged(int l, double t, double t_next, const double (&tau)[MaxN][kBatchLanes]) const {
    const Block& b = *block_;
    if (lanes_[l]->law_fault) return lanes_[l]->law_fault;
    for (int i = 0; i < n(); ++i)
      if (!std::isfinite(tau[i][l])) return {Divergence::torque, i, false, t};
    for (int k = 0; k < states_; ++k)
      if (!std::isfinite(b.x[k][l])) return {Divergence::state, k, false, t_next};
    Divergence d = plant_divergence<Loop>(n(), [&](int k) { return b.q[k][l]; }, [&](int k) { return b.dq[k][l]; });
    d.t = t_next;
    return d;
  }

  void restore(int l, const Snapshot& s) {
    Block& b = *block_;
    for (int k = 0; k < positions(); ++k) b.q[k][l] = s.q[k];
    for (int k = 0; k < velocities(); ++k) b.dq[k][l] = s.dq[k];
    for (int k = 0; k < states_; ++k) b.x[k][l] = s.x[k];
  }

  void snapshot(int l, Snapshot& s) const {
    const Block& b = *block_;
    for (int k = 0; k < positions(); ++k) s.q[k] = b.q[k][l];
    for (int k = 0; k < velocities(); ++k) s.dq[k] = b.dq[k][l];
    for (int k = 0; k < states_; ++k) s.x[k] = b.x[k][l];
    for (int i = 0; i < n(); ++i) {
      s.qd[i] = b.sig[b.slot[0]].qd[i][l];
      s.rho[i] = b.sig[b.slot[0]].rho[i][l];
    }
  }

  // The called law at stage `at` for lanes first .. first + count - 1 of the
  // block's call rows (LaneCall); a lane beyond the batch, or one that has
  // diverged, gets zeros.
  static void compute_lanes(void* context, int first, int count, int at) {
    auto& self = *static_cast<LaneDriver*>(context);
    LaneCall<N, S>& c = *self.call_;
    const Block& b = *self.block_;
    const int n = self.n_, states = self.states_;
    for (int l = first; l < first + count; ++l) {
      if (l >= self.width_ || !self.lanes_[l]->active) {
        for (int i = 0; i < n; ++i) c.tau[i][l] = 0.0;
        for (int k = 0; k < states; ++k) c.dx[k][l] = 0.0;
        continue;
      }
      Lane& lane = *self.lanes_[l];
      ControlInput<N>& in = lane.in;
      in.t = b.sig[b.slot[at]].t[l];
      for (int i = 0; i < n; ++i) {
        in.qr[i] = c.qr[i][l];
        in.dqr[i] = c.dqr[i][l];
        in.qd[i] = c.qd[i][l];
        in.dqd[i] = c.dqd[i][l];
        in.ddqd[i] = c.ddqd[i][l];
      }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          in.M(i, j) = c.M[i + j * n][l];
          in.C(i, j) = c.C[i + j * n][l];
        }
      for (int k = 0; k < states; ++k) lane.x[k] = c.x[k][l];
      lane.controller->compute(in, lane.x, lane.tau, lane.dx);
      for (int i = 0; i < n; ++i) c.tau[i][l] = lane.tau[i];
      for (int k = 0; k < states; ++k) c.dx[k][l] = lane.dx[k];
      // A lane sitting a split step's round out (h = 0) computes values nobody uses.
      if (!lane.law_fault && b.h[l] != 0.0) {
        lane.law_fault = first_non_finite(lane.tau, lane.dx, n, states, in.t);
        self.law_faulted_ = self.law_faulted_ || bool(lane.law_fault);
      }
    }
  }

  // The first non-finite torque or state rate of a called law's output at t, or none.
  static Divergence first_non_finite(const Vec& tau, const ControllerState& dx, int n, int states, double t) {
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(tau[i])) return {Divergence::torque, i, false, t};
    for (int k = 0; k < states; ++k)
      if (!std::isfinite(dx[k])) return {Divergence::state_rate, k, false, t};
    return {};
  }

  void emit(Trace& trace, double t, const Snapshot& at, int l, const double (&tau)[MaxN][kBatchLanes]) {
    double tau_l[MaxN];
    for (int i = 0; i < n(); ++i) tau_l[i] = tau[i][l];
    double pose[Loop::kPoseCount + 1];
    Loop::pose(at.q, pose);
    TraceRow row;
    row.t = t;
    row.base_angle = Loop::base_angle([&](int k) { return at.q[k]; });
    row.pose = pose;
    row.pose_count = Loop::kPoseCount;
    row.q = at.q + Loop::kJointAngles;
    row.dq = at.dq + Loop::kJointRates;
    row.q_ref = at.qd;
    row.tau = tau_l;
    row.rho = at.rho;
    row.n = n_;
    row.x = at.x;
    row.states = states_;
    append_trace_row(trace.values, row);
    if (!options_.trace_sink) return;
    options_.trace_sink->row(trace.values.data(), trace.values.size());
    trace.values.clear();  // keeps its capacity: no allocation per row
  }

  const Kernels& kernels_;
  const DriverLaneKernelTable& driver_;
  SimOptions options_;
  std::unique_ptr<Block> block_;
  std::unique_ptr<Snapshot[]> saved_;  // split steps: the lanes that sit a round out
  std::unique_ptr<LaneSignalRows> signal_rows_;  // every lane's reference and disturbance
  std::unique_ptr<LaneMetricRows> metric_rows_;  // every lane's metric sums
  std::vector<std::unique_ptr<Lane>> lanes_;
  std::unique_ptr<LaneCall<N, S>> call_;  // a called law's hand-over rows
  struct AlignedDelete {
    void operator()(std::byte* p) const { ::operator delete(p, std::align_val_t{64}); }
  };
  std::unique_ptr<std::byte, AlignedDelete> work_;  // the chunks' work area, when too large for the stack
  std::unique_ptr<SpatialTree> tree_;               // a spatial robot's tree, every lane's
  int n_ = 0;  // links
  // Links, positions and velocities: compile-time constants for fixed N, so that loops unroll.
  int n() const { return lanes::links<N>(n_); }
  int positions() const { return Loop::positions(n()); }
  int velocities() const { return Loop::velocities(n()); }
  int width_ = 0, padded_ = 0, law_ = 0, states_ = 0;
  bool law_faulted_ = false;  // some lane's called law gave a non-finite output (its law_fault)
  bool noisy_ = false;        // some lane has noise
  double first_event_ = -INFINITY;  // the first of the active lanes' next fault events (upcoming); -inf: look again
  // The active lanes' faults: how often any lane looked its values up, and
  // which of those counts each signal slot (sig[k]) holds every lane's values
  // of; [steady_from_, steady_until_): where no lane's values change.
  long long fault_lookups_ = 0;
  long long faults_in_[3] = {-1, -1, -1};
  double steady_from_ = INFINITY, steady_until_ = -INFINITY;
  std::vector<std::string> state_names_;  // the law's, for divergence_text
  double times_[kBatchLanes];                    // each lane's time of the signals lane_signals evaluates
  double base_angle_[kBatchLanes];               // each lane's base angle, where it is not a position row
};

// Calls f.template operator()<Loop, S>() with the plant and kernels that run
// `s`, and the block's room S for its law's states.
template <class F>
decltype(auto) dispatch_lane_kernels(const Scenario& s, F&& f) {
  const bool called = lane_law(s) == kLaneCalledLaw;
  if (s.robot.is_spatial()) {
    if (called) return f.template operator()<SpatialLoop, kMaxCalledLawStates>();
    return f.template operator()<SpatialLoop, kLaneStates<kRuntimeLinks>>();
  }
  const auto with = [&]<int N>() { return f.template operator()<PlanarLoop<N>, kLaneStates<N>>(); };
  // A called law runs on the run-time link count's kernels for any n (planar_lanes.hpp).
  if (called) return f.template operator()<PlanarLoop<kRuntimeLinks>, kMaxCalledLawStates>();
  switch (s.n()) {
    case 1: return with.template operator()<1>();
    case 2: return with.template operator()<2>();
    case 3: return with.template operator()<3>();
    default: return with.template operator()<kRuntimeLinks>();
  }
}

}  // namespace

bool runs_on_fixed_lane_kernels(const Scenario& s) {
  return !s.robot.is_spatial() && s.n() <= kLaneFixedLinks && built_in_law_index(s.controller.type) >= 0;
}

SimResult simulate_lone(const Scenario& s, const SimOptions& options) {
  const Scenario* one[] = {&s};
  return dispatch_lane_kernels(s, [&]<class Loop, int S>() {
    constexpr SimdTarget scalar = SimdTarget::scalar;
    return std::move(LaneDriver<Loop, S>(one, Loop::kernels(scalar), driver_lane_kernels(scalar), options).run()[0]);
  });
}

std::vector<BatchRun> simulate_batch(std::span<const Scenario* const> scenarios, const SimOptions& options,
                                     SimdTarget target, Validated validated) {
  std::vector<BatchRun> out(scenarios.size());
  SimOptions untraced = options;
  untraced.record_trace = false;
  untraced.trace_sink = nullptr;
  // Batch shape -> the scenarios of that shape, in order. A spatial robot's
  // lanes share its tree: the robot read from one URDF (its pointer).
  using Shape = std::tuple<const SpatialRobot*, int, std::string, double, long long, double>;
  std::map<Shape, std::vector<std::size_t>> shapes;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const Scenario& s = *scenarios[i];
    try {
      if (validated == Validated::no) validate(s);
      shapes[{s.robot.spatial.get(), s.n(), s.controller.type, s.simulation.dt, s.steps(), s.simulation.control_period}]
          .push_back(i);
    } catch (const std::exception& e) {
      out[i].error = message_of(e);
    } catch (...) {
      out[i].error = "unknown exception";
    }
  }
  for (const auto& [shape, members] : shapes) {
    for (std::size_t b0 = 0; b0 < members.size(); b0 += kBatchLanes) {
      const std::size_t b1 = std::min(members.size(), b0 + kBatchLanes);
      std::vector<const Scenario*> batch;
      for (std::size_t j = b0; j < b1; ++j) batch.push_back(scenarios[members[j]]);
      try {
        std::vector<SimResult> r = dispatch_lane_kernels(*batch[0], [&]<class Loop, int S>() {
          return LaneDriver<Loop, S>(batch, Loop::kernels(target), driver_lane_kernels(target), untraced).run();
        });
        for (std::size_t j = b0; j < b1; ++j) out[members[j]].result = std::move(r[j - b0]);
      } catch (...) {
        // A lane that cannot be set up does not take its batch mates with it:
        // each runs alone and keeps its own error.
        for (std::size_t j = b0; j < b1; ++j) {
          try {
            out[members[j]].result = simulate_lone(*scenarios[members[j]], untraced);
          } catch (const std::exception& e) {
            out[members[j]].error = message_of(e);
          } catch (...) {
            out[members[j]].error = "unknown exception";
          }
        }
      }
    }
  }
  return out;
}

}  // namespace ftclab
