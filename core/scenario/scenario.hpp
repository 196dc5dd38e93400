// The scenario: every input of one closed-loop simulation, with defaults equal
// to the source paper's setup. This struct is the single source of truth for
// the scenario schema; scenario_json.cpp maps it to and from JSON.
#pragma once

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ftclab {

inline constexpr int kMaxLinks = 20;
// Fault events of one scenario, at most: each is checked at every step, and a
// list of thousands is a mistake or an attack, not a study.
inline constexpr int kMaxFaults = 1000;

struct BaseParams {
  double mass = 40.0;         // m0 [kg]
  double inertia = 34.0;      // J0 about the base mass centre [kg m^2]
  double joint_offset = 1.0;  // a0: distance from base mass centre to joint 1 [m]
};

struct LinkParams {
  double length = 3.0;   // l_i [m]
  double mass = 3.0;     // m_i [kg]
  double inertia = 1.0;  // J_i about the link's own mass centre [kg m^2]
  double com = 1.5;      // c_i: joint to mass centre along the link [m] (JSON default l_i/2)
};

struct SpatialRobot;  // core/model/spatial_robot.hpp

// A planar robot (base and links), or a spatial one given as URDF: then
// `urdf` holds the document and `spatial` the robot read from it (shared by
// every copy of the scenario), and base and links are unused.
// Which joints of a URDF the controller drives, and where the others stay.
struct UrdfJointChoice {
  // In the controller's order; empty: every revolute and continuous joint, in
  // document order. Any other movable joint is locked.
  std::vector<std::string> actuated;
  std::map<std::string, double> locked_positions;  // joint -> position [rad or m]; absent: 0
};

inline constexpr int kMaxLockedJoints = 1000;  // robot.locked_positions entries (a URDF's movable joints, at most)

struct RobotParams {
  BaseParams base;
  std::vector<LinkParams> links{LinkParams{}, LinkParams{}};
  std::string urdf;
  UrdfJointChoice urdf_joints;
  std::shared_ptr<const SpatialRobot> spatial;
  bool is_spatial() const { return spatial != nullptr; }
  int n() const;  // joints
};

// The true plant is the nominal robot with these factors on masses and inertias.
struct PlantScales {
  double base_mass_scale = 1.0;
  double base_inertia_scale = 1.0;
  std::vector<double> link_mass_scale{1.0, 1.0};
  std::vector<double> link_inertia_scale{1.0, 1.0};
};

struct InitialState {
  double base_angle = 0.0;                  // theta0 [rad]
  std::vector<double> joint_angles{0.0, 1.0};  // [rad] (JSON default: the reference at t = 0)
  std::vector<double> joint_rates{0.0, 0.0};   // [rad/s]; base rate follows from zero momentum
};

// q_d,i(t) = offset_i + amplitude_i sin(frequency_i t + phase_i)
struct ReferenceParams {
  std::vector<double> amplitude{1.0, 1.0};                   // [rad]
  std::vector<double> frequency{0.2 * M_PI, 0.2 * M_PI};     // [rad/s]
  std::vector<double> phase{0.0, M_PI / 2};                  // [rad]
  std::vector<double> offset{0.0, 0.0};                      // [rad]
};

// d_i(t) = amplitude_i sin(frequency_i t + phase_i) + N(0, noise_std^2) held per step
struct DisturbanceParams {
  std::vector<double> amplitude{0.05, 0.05};  // [N m]
  std::vector<double> frequency{1.0, 1.0};    // [rad/s]
  std::vector<double> phase{0.0, M_PI / 2};   // [rad]
  double noise_std = 0.0;                     // [N m]
};

enum class FaultKind { step, ramp, intermittent };
inline constexpr FaultKind kFaultKinds[] = {FaultKind::step, FaultKind::ramp, FaultKind::intermittent};

// From `start` on, actuator `actuator` delivers rho * sat(tau) + bias.
struct FaultEvent {
  int actuator = 0;             // 0-based joint index
  double start = 0.0;           // [s]
  double effectiveness = 1.0;   // rho in [0, 1]
  FaultKind kind = FaultKind::step;
  double duration = 0.0;        // ramp: time to reach `effectiveness` [s]
  double period = 1.0;          // intermittent: period [s]
  double duty = 0.5;            // intermittent: faulty fraction of each period, (0, 1]
  double bias = 0.0;            // additive torque while the event is active [N m]
};

struct ActuatorParams {
  // Per-actuator saturation |tau_i| <= limit [N m]; empty means no saturation.
  std::vector<double> torque_limit;
};

struct SensorParams {
  double angle_noise_std = 0.0;  // [rad], held per step
  double rate_noise_std = 0.0;   // [rad/s], held per step
};

// The controller: a type registered in core/controllers/registry.hpp and its
// gains in the order of that type's description, one value for a scalar gain
// and n for a per-joint gain. The default is the registry's default controller
// (the paper's AFTC) with its default gains for 2 links.
struct ControllerParams {
  ControllerParams();
  std::string type;
  std::vector<std::vector<double>> gains;

  // The values of gain `name` of this type; throws std::invalid_argument when
  // the type has no such gain.
  const std::vector<double>& gain(std::string_view name) const;
  std::vector<double>& gain(std::string_view name);
  // Sets every value of gain `name` (each joint of a per-joint gain).
  void set_gain(std::string_view name, double value);
};

struct SimulationParams {
  double duration = 20.0;       // [s]
  double dt = 1e-3;             // RK4 step [s]
  double control_period = 0.0;  // 0: continuous control; else sampled, a multiple of dt [s]
  int record_every = 10;        // trace row every this many steps
  unsigned long long seed = 1;  // noise streams
};

struct EvaluationParams {
  double settle_time = 5.0;  // [s]
  double tolerance = 0.01;   // [rad]
  bool within_velocity_limits = false;  // success also needs every joint within its URDF velocity limit
};

struct Scenario {
  RobotParams robot;
  PlantScales plant;
  InitialState initial;
  ReferenceParams reference;
  DisturbanceParams disturbance;
  std::vector<FaultEvent> faults;
  ActuatorParams actuators;
  SensorParams sensors;
  ControllerParams controller;
  SimulationParams simulation;
  EvaluationParams evaluation;

  int n() const { return robot.n(); }
  long long steps() const { return std::llround(simulation.duration / simulation.dt); }
};

const char* to_string(FaultKind k);

}  // namespace ftclab
