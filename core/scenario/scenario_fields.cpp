#include "core/scenario/scenario_fields.hpp"

#include <climits>
#include <stdexcept>

#include "core/scenario/scenario.hpp"

namespace ftclab {
namespace {

using T = FieldType;
const ValueRange kAny;
const ValueRange kPositive = ValueRange::above(0);
const ValueRange kNonNegative = ValueRange::at_least(0);

FieldDoc F(std::string pointer, FieldType type, std::string unit, std::string description, ValueRange range = {},
           std::vector<std::string> values = {}, std::string default_text = "", int min_items = 0, int max_items = 0) {
  return {std::move(pointer), type, std::move(unit), std::move(description), range, std::move(values),
          std::move(default_text), min_items, max_items};
}

std::vector<std::string> fault_kind_names() {
  std::vector<std::string> names;
  for (FaultKind k : kFaultKinds) names.emplace_back(to_string(k));
  return names;
}

std::vector<FieldDoc> make_fields() {
  std::vector<FieldDoc> f = {
      F("", T::object, "", "An ftclab scenario: the robot, its plant, the reference, disturbances, faults, actuators, sensors, the controller, the simulation and its evaluation. Every key is optional; absent keys take the paper's values."),
      F("/$schema", T::string, "", "The JSON Schema this document follows (a path or URL, for editors; ignored by ftclab)."),
      F("/robot", T::object, "", "The nominal model: what the controllers know."),
      F("/robot/base", T::object, "", "The free-floating base spacecraft."),
      F("/robot/base/mass", T::number, "kg", "Base mass.", kPositive),
      F("/robot/base/inertia", T::number, "kg m²", "Base moment of inertia about its mass centre.", kPositive),
      F("/robot/base/joint_offset", T::number, "m", "Base mass centre to joint 1 (a0).", kNonNegative),
      F("/robot/links", T::objects, "", "The links, from the base outwards; their number is n, the number of joints.", kAny, {}, "2 links", 1, kMaxLinks),
      F("/robot/links/*", T::object, "", "One link."),
      F("/robot/links/*/length", T::number, "m", "Link length, joint to joint.", kPositive),
      F("/robot/links/*/mass", T::number, "kg", "Link mass.", kPositive),
      F("/robot/links/*/inertia", T::number, "kg m²", "Link moment of inertia about its mass centre.", kPositive),
      F("/robot/links/*/com", T::number, "m", "Joint to the link's mass centre, at most the length.", kNonNegative, {}, "length / 2"),
      F("/plant", T::object, "", "The true plant: the nominal robot with these factors."),
      F("/plant/base_mass_scale", T::number, "", "True base mass / nominal.", kPositive),
      F("/plant/base_inertia_scale", T::number, "", "True base inertia / nominal.", kPositive),
      F("/plant/link_mass_scale", T::per_joint, "", "True link masses / nominal, one per link.", kPositive),
      F("/plant/link_inertia_scale", T::per_joint, "", "True link inertias / nominal, one per link.", kPositive),
      F("/initial", T::object, "", "The state at t = 0."),
      F("/initial/base_angle", T::number, "rad", "Base attitude."),
      F("/initial/joint_angles", T::per_joint, "rad", "Joint angles; default: the reference at t = 0 (no initial error).", kAny, {}, "the reference at t = 0"),
      F("/initial/joint_rates", T::per_joint, "rad/s", "Joint rates."),
      F("/reference", T::object, "", "Desired joint angles q_d,i(t) = offset_i + amplitude_i sin(frequency_i t + phase_i)."),
      F("/reference/amplitude", T::per_joint, "rad", "Amplitude of each joint's sine."),
      F("/reference/frequency", T::per_joint, "rad/s", "Angular frequency of each joint's sine.", kNonNegative),
      F("/reference/phase", T::per_joint, "rad", "Phase of each joint's sine."),
      F("/reference/offset", T::per_joint, "rad", "Offset of each joint's sine."),
      F("/disturbance", T::object, "", "Joint torque disturbance d_i(t) = amplitude_i sin(frequency_i t + phase_i) + N(0, noise_std²)."),
      F("/disturbance/amplitude", T::per_joint, "N m", "Amplitude of each joint's sinusoidal disturbance."),
      F("/disturbance/frequency", T::per_joint, "rad/s", "Angular frequency of each joint's disturbance.", kNonNegative),
      F("/disturbance/phase", T::per_joint, "rad", "Phase of each joint's disturbance."),
      F("/disturbance/noise_std", T::number, "N m", "Standard deviation of the white torque noise, drawn once per step.", kNonNegative),
      F("/faults", T::objects, "", "Actuator fault events: the effectiveness of one joint's actuator drops from 1 to `effectiveness` at `start`.", kAny, {}, "none"),
      F("/faults/*", T::object, "", "One fault event."),
      F("/faults/*/actuator", T::integer, "", "The faulty joint, 0-based (at most n - 1).", ValueRange::closed(0, kMaxLinks - 1)),
      F("/faults/*/start", T::number, "s", "When the fault begins (beyond the duration: never).", kNonNegative),
      F("/faults/*/effectiveness", T::number, "", "The actuator's remaining effectiveness rho (1: healthy, 0: dead).", ValueRange::closed(0, 1)),
      F("/faults/*/kind", T::string, "", "step: at once; ramp: linearly over `duration`; intermittent: on and off with `period` and `duty`.", kAny, fault_kind_names()),
      F("/faults/*/duration", T::number, "s", "Ramp: the time to reach `effectiveness` (> 0 for a ramp).", kNonNegative),
      F("/faults/*/period", T::number, "s", "Intermittent: the period.", kPositive),
      F("/faults/*/duty", T::number, "", "Intermittent: the faulty fraction of each period.", ValueRange{0, 1, true, false}),
      F("/faults/*/bias", T::number, "N m", "A torque added while the event is active."),
      F("/actuators", T::object, "", "Actuator saturation."),
      F("/actuators/torque_limit", T::torque_limit, "N m", "|tau_i| <= limit: null (no saturation), one number for every actuator, or one per actuator.", kPositive, {}, "null (no saturation)"),
      F("/sensors", T::object, "", "Measurement noise, drawn once per step and held."),
      F("/sensors/angle_noise_std", T::number, "rad", "Standard deviation of the joint angle noise.", kNonNegative),
      F("/sensors/rate_noise_std", T::number, "rad/s", "Standard deviation of the joint rate noise.", kNonNegative),
      F("/controller", T::object, "", "The control law and its gains."),
      F("/controller/type", T::string, "", "A registered controller (`ftclab controllers` lists them)."),
      F("/controller/gains", T::controller_gains, "", "The gains of the controller named by `type`; a gain of another type is an unknown key."),
      F("/simulation", T::object, "", "The time grid of the run."),
      F("/simulation/duration", T::number, "s", "Simulated time, an integer multiple of dt.", kPositive),
      F("/simulation/dt", T::number, "s", "RK4 step.", ValueRange::at_least(1e-6)),
      F("/simulation/control_period", T::number, "s", "Sampled-data control: the torque is held for this long (0: updated every RK4 stage); an integer multiple of dt.", kNonNegative),
      F("/simulation/record_every", T::integer, "", "Trace every k-th step.", ValueRange::closed(1, INT_MAX)),
      F("/simulation/seed", T::seed, "", "Seed of the noise streams."),
      F("/evaluation", T::object, "", "How a run is scored."),
      F("/evaluation/settle_time", T::number, "s", "Errors are scored after this time (less than the duration).", kNonNegative),
      F("/evaluation/tolerance", T::number, "rad", "A run succeeds when its maximum error after settle_time is at most this.", kPositive),
  };
  return f;
}

std::string parent_of(const std::string& pointer) { return pointer.substr(0, pointer.rfind('/')); }

}  // namespace

const std::vector<FieldDoc>& scenario_fields() {
  static const std::vector<FieldDoc> fields = make_fields();
  return fields;
}

const FieldDoc& scenario_field(std::string_view pattern) {
  for (const FieldDoc& f : scenario_fields())
    if (f.pointer == pattern) return f;
  throw std::logic_error("scenario_field: no field " + std::string(pattern));
}

std::vector<std::string> scenario_keys(std::string_view pattern) {
  std::vector<std::string> keys;
  for (const FieldDoc& f : scenario_fields())
    if (!f.pointer.empty() && parent_of(f.pointer) == pattern && f.pointer.back() != '*')
      keys.push_back(f.pointer.substr(f.pointer.rfind('/') + 1));
  if (keys.empty()) throw std::logic_error("scenario_keys: no object " + std::string(pattern));
  return keys;
}

std::string field_pattern(std::string_view path) {
  std::string out;
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t next = path.find('/', i + 1);
    const std::string_view token = path.substr(i + 1, (next == std::string_view::npos ? path.size() : next) - i - 1);
    const bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string_view::npos;
    out += '/';
    out += index ? std::string("*") : std::string(token);
    i = next == std::string_view::npos ? path.size() : next;
  }
  return out;
}

}  // namespace ftclab
