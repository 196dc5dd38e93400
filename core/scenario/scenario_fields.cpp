#include "core/scenario/scenario_fields.hpp"

#include <climits>

#include "core/scenario/scenario.hpp"
#include "core/scenario/scenario_setters.hpp"

namespace ftclab {
namespace {

using T = FieldType;
const ValueRange kAny;
const ValueRange kPositive = ValueRange::above(0);
const ValueRange kNonNegative = ValueRange::at_least(0);


std::vector<std::string> fault_kind_names() {
  std::vector<std::string> names;
  for (FaultKind k : kFaultKinds) names.emplace_back(to_string(k));
  return names;
}

// CLI only, like scenario_file: the service never reads files a client names.
FieldDoc urdf_file_field() {
  FieldDoc f = field("/robot/urdf_file", T::string, "",
                     "CLI only: a URDF file, relative to the scenario file's folder, read into \"urdf\" (the service refuses file names).");
  f.cli_only = true;
  return f;
}

std::vector<FieldDoc> make_fields() {
  std::vector<FieldDoc> f = {
      field("", T::object, "", "An ftclab scenario: the robot, its plant, the reference, disturbances, faults, actuators, sensors, the controller, the simulation and its evaluation. Every key is optional; absent keys take the paper's values."),
      schema_key_field(),
      field("/robot", T::object, "", "The nominal model: what the controllers know. A planar robot (base and links) or a spatial one (urdf), not both."),
      targeting(field("/robot/urdf", T::string, "", "A spatial robot: the URDF document itself. Its root link is the free-floating base; the actuated joints are robot.actuated_joints; fixed joints, and movable joints that are not actuated (locked), merge their child into the parent. Excludes base and links."), urdf_target()),
      urdf_file_field(),
      targeting(field("/robot/actuated_joints", T::strings, "", "URDF robots: the names of the joints the controller drives, in the order of every per-joint array and of a fault's actuator (revolute or continuous joints). Every other movable joint is locked at its robot.locked_positions entry.", kAny, {}, "every revolute and continuous joint, in document order", 1, kMaxLinks), actuated_joints_target()),
      targeting(field("/robot/locked_positions", T::joint_positions, "rad or m", "URDF robots: where a movable joint that is not actuated is held, by joint name (an angle for a revolute or continuous joint, a length for a prismatic one); the joint then merges its child into the parent as a fixed joint at that position.", ValueRange::closed(-1e9, 1e9), {}, "0 for every locked joint", 0, kMaxLockedJoints), locked_positions_target()),
      field("/robot/base", T::object, "", "The free-floating base spacecraft."),
      targeting(field("/robot/base/mass", T::number, "kg", "Base mass.", kPositive), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.robot.base.mass; })),
      targeting(field("/robot/base/inertia", T::number, "kg m²", "Base moment of inertia about its mass centre.", kPositive), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.robot.base.inertia; })),
      targeting(field("/robot/base/joint_offset", T::number, "m", "Base mass centre to joint 1 (a0).", kNonNegative), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.robot.base.joint_offset; })),
      field("/robot/links", T::objects, "", "The links, from the base outwards; their number is n, the number of joints.", kAny, {}, "2 links", 1, kMaxLinks),
      field("/robot/links/*", T::object, "", "One link."),
      targeting(field("/robot/links/*/length", T::number, "m", "Link length, joint to joint.", kPositive), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.robot.links[i[0]].length; })),
      targeting(field("/robot/links/*/mass", T::number, "kg", "Link mass.", kPositive), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.robot.links[i[0]].mass; })),
      targeting(field("/robot/links/*/inertia", T::number, "kg m²", "Link moment of inertia about its mass centre.", kPositive), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.robot.links[i[0]].inertia; })),
      targeting(field("/robot/links/*/com", T::number, "m", "Joint to the link's mass centre, at most the length.", kNonNegative, {}, "length / 2"), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.robot.links[i[0]].com; })),
      field("/plant", T::object, "", "The true plant: the nominal robot with these factors."),
      targeting(field("/plant/base_mass_scale", T::number, "", "True base mass / nominal.", kPositive), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.plant.base_mass_scale; })),
      targeting(field("/plant/base_inertia_scale", T::number, "", "True base inertia / nominal.", kPositive), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.plant.base_inertia_scale; })),
      targeting(field("/plant/link_mass_scale", T::per_joint, "", "True link masses / nominal, one per link (URDF: per actuated joint, the body it moves).", kPositive), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.plant.link_mass_scale; })),
      targeting(field("/plant/link_inertia_scale", T::per_joint, "", "True link inertias / nominal, one per link (URDF: per actuated joint, the body it moves).", kPositive), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.plant.link_inertia_scale; })),
      field("/initial", T::object, "", "The state at t = 0."),
      targeting(field("/initial/base_angle", T::number, "rad", "Base attitude (URDF: a rotation of the base about its z axis)."), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.initial.base_angle; })),
      targeting(field("/initial/joint_angles", T::per_joint, "rad", "Joint angles; default: the reference at t = 0 (no initial error).", kAny, {}, "the reference at t = 0"), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.initial.joint_angles; })),
      targeting(field("/initial/joint_rates", T::per_joint, "rad/s", "Joint rates."), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.initial.joint_rates; })),
      field("/reference", T::object, "", "Desired joint angles q_d,i(t) = offset_i + amplitude_i sin(frequency_i t + phase_i)."),
      targeting(field("/reference/amplitude", T::per_joint, "rad", "Amplitude of each joint's sine."), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.reference.amplitude; })),
      targeting(field("/reference/frequency", T::per_joint, "rad/s", "Angular frequency of each joint's sine.", kNonNegative), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.reference.frequency; })),
      targeting(field("/reference/phase", T::per_joint, "rad", "Phase of each joint's sine."), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.reference.phase; })),
      targeting(field("/reference/offset", T::per_joint, "rad", "Offset of each joint's sine."), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.reference.offset; })),
      field("/disturbance", T::object, "", "Joint torque disturbance d_i(t) = amplitude_i sin(frequency_i t + phase_i) + N(0, noise_std²)."),
      targeting(field("/disturbance/amplitude", T::per_joint, "N m", "Amplitude of each joint's sinusoidal disturbance."), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.disturbance.amplitude; })),
      targeting(field("/disturbance/frequency", T::per_joint, "rad/s", "Angular frequency of each joint's disturbance.", kNonNegative), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.disturbance.frequency; })),
      targeting(field("/disturbance/phase", T::per_joint, "rad", "Phase of each joint's disturbance."), per_joint_at([](Scenario& s) -> std::vector<double>& { return s.disturbance.phase; })),
      targeting(field("/disturbance/noise_std", T::number, "N m", "Standard deviation of the white torque noise, drawn once per step.", kNonNegative), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.disturbance.noise_std; })),
      field("/faults", T::objects, "", "Actuator fault events: the effectiveness of one joint's actuator drops from 1 to `effectiveness` at `start`.", kAny, {}, "none", 0, kMaxFaults),
      field("/faults/*", T::object, "", "One fault event."),
      targeting(field("/faults/*/actuator", T::integer, "", "The faulty joint, 0-based (at most n - 1).", ValueRange::closed(0, kMaxLinks - 1)), integer_at([](Scenario& s, const FieldIndices& i) -> int& { return s.faults[i[0]].actuator; })),
      targeting(field("/faults/*/start", T::number, "s", "When the fault begins (beyond the duration: never).", kNonNegative), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.faults[i[0]].start; })),
      targeting(field("/faults/*/effectiveness", T::number, "", "The actuator's remaining effectiveness rho (1: healthy, 0: dead).", ValueRange::closed(0, 1)), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.faults[i[0]].effectiveness; })),
      targeting(field("/faults/*/kind", T::string, "", "step: at once; ramp: linearly over `duration`; intermittent: on and off with `period` and `duty`.", kAny, fault_kind_names()), fault_kind_at([](Scenario& s, const FieldIndices& i) -> FaultKind& { return s.faults[i[0]].kind; })),
      targeting(field("/faults/*/duration", T::number, "s", "Ramp: the time to reach `effectiveness` (> 0 for a ramp).", kNonNegative), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.faults[i[0]].duration; })),
      targeting(field("/faults/*/period", T::number, "s", "Intermittent: the period.", kPositive), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.faults[i[0]].period; })),
      targeting(field("/faults/*/duty", T::number, "", "Intermittent: the faulty fraction of each period.", ValueRange{0, 1, true, false}), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.faults[i[0]].duty; })),
      targeting(field("/faults/*/bias", T::number, "N m", "A torque added while the event is active."), number_at([](Scenario& s, const FieldIndices& i) -> double& { return s.faults[i[0]].bias; })),
      field("/actuators", T::object, "", "Actuator saturation."),
      targeting(field("/actuators/torque_limit", T::torque_limit, "N m", "|tau_i| <= limit: null (no saturation), one number for every actuator, one per actuator, or \"urdf\": the URDF's effort limits.", kPositive, {}, "null (no saturation)"), torque_limit_target()),
      field("/sensors", T::object, "", "Measurement noise, drawn once per step and held."),
      targeting(field("/sensors/angle_noise_std", T::number, "rad", "Standard deviation of the joint angle noise.", kNonNegative), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.sensors.angle_noise_std; })),
      targeting(field("/sensors/rate_noise_std", T::number, "rad/s", "Standard deviation of the joint rate noise.", kNonNegative), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.sensors.rate_noise_std; })),
      field("/controller", T::object, "", "The control law and its gains."),
      field("/controller/type", T::controller, "", "A registered controller (`ftclab controllers` lists them)."),
      targeting(field("/controller/gains", T::controller_gains, "", "The gains of the controller named by `type`; a gain of another type is an unknown key."), controller_gains_target()),
      field("/simulation", T::object, "", "The time grid of the run."),
      targeting(field("/simulation/duration", T::number, "s", "Simulated time, an integer multiple of dt.", kPositive), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.simulation.duration; })),
      targeting(field("/simulation/dt", T::number, "s", "RK4 step.", ValueRange::at_least(1e-6)), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.simulation.dt; })),
      targeting(field("/simulation/control_period", T::number, "s", "Sampled-data control: the torque is held for this long (0: updated every RK4 stage); an integer multiple of dt.", kNonNegative), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.simulation.control_period; })),
      targeting(field("/simulation/record_every", T::integer, "", "Trace every k-th step.", ValueRange::closed(1, INT_MAX)), integer_at([](Scenario& s, const FieldIndices&) -> int& { return s.simulation.record_every; })),
      targeting(field("/simulation/seed", T::seed, "", "Seed of the noise streams."), seed_at([](Scenario& s, const FieldIndices&) -> unsigned long long& { return s.simulation.seed; })),
      field("/evaluation", T::object, "", "How a run is scored."),
      targeting(field("/evaluation/settle_time", T::number, "s", "Errors are scored after this time (less than the duration).", kNonNegative), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.evaluation.settle_time; })),
      targeting(field("/evaluation/tolerance", T::number, "rad", "A run succeeds when its maximum error after settle_time is at most this.", kPositive), number_at([](Scenario& s, const FieldIndices&) -> double& { return s.evaluation.tolerance; })),
      targeting(field("/evaluation/within_velocity_limits", T::boolean, "", "URDF robots: a run succeeds only if every joint also stays within its <limit velocity> (the metric max_velocity_ratio at most 1)."), boolean_at([](Scenario& s, const FieldIndices&) -> bool& { return s.evaluation.within_velocity_limits; })),
  };
  return f;
}

}  // namespace

const DocumentFields& scenario_fields() {
  static const DocumentFields fields(make_fields());
  return fields;
}

}  // namespace ftclab
