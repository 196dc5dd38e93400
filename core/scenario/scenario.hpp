// The scenario: every input of one closed-loop simulation, with defaults equal
// to the source paper's setup. This struct is the single source of truth for
// the scenario schema; scenario_json.cpp maps it to and from JSON. The robot
// (core/model/robot_params.hpp) and the controller
// (core/controllers/controller_params.hpp) are declared in the layers that own
// them, so that those layers need not include the scenario.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/controllers/controller_params.hpp"
#include "core/model/robot_params.hpp"

namespace ftclab {

// Fault events of one scenario, at most: each is checked at every step, and a
// list of thousands is a mistake or an attack, not a study.
inline constexpr int kMaxFaults = 1000;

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
