// Scenario <-> JSON. Reading has two stages: the read_* functions check shape
// (unknown keys, types, per-joint lengths) while filling a default-constructed
// struct, then validate() checks ranges on the struct, so that a scenario built
// in code gets the same checks and the same paths as one read from JSON.
#include "core/scenario/scenario_json.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/controllers/registry.hpp"
#include "core/model/spatial_robot.hpp"
#include "core/scenario/scenario_fields.hpp"
#include "core/scenario/scenario_setters.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"
#include "core/util/json_reader.hpp"
#include "core/util/number_text.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

using spec::join;


// Default for n joints from a 2-link default: joint i takes entry i % 2, so
// alternating patterns (phases 0, pi/2) carry over to any n.
std::vector<double> per_joint_default(const std::vector<double>& two_link, int n) {
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) out[i] = two_link[i % two_link.size()];
  return out;
}

std::vector<double> per_joint(const spec::Object& f, const char* key, int n,
                              const std::vector<double>& two_link_default) {
  const json* v = f.find(key);
  return v ? spec::per_joint(*v, f.path(key), n) : per_joint_default(two_link_default, n);
}

// ---------------------------------------------------------------- readers

LinkParams read_link(const json& j, const std::string& path) {
  const spec::Object f(j, path, scenario_fields().keys("/robot/links/*"));
  LinkParams l;
  f.read("length", l.length);
  f.read("mass", l.mass);
  f.read("inertia", l.inertia);
  l.com = l.length / 2;  // the struct's com default only fits the default length
  f.read("com", l.com);
  return l;
}

UrdfJointChoice read_urdf_joint_choice(const spec::Object& f) {
  UrdfJointChoice c;
  if (const json* names = f.find("actuated_joints")) {
    const std::string p = f.path("actuated_joints");
    if (spec::array(*names, p).empty() || names->size() > static_cast<std::size_t>(kMaxLinks))
      throw SpecError(p, "expected 1 to " + std::to_string(kMaxLinks) + " joint names, got " + std::to_string(names->size()));
    for (std::size_t i = 0; i < names->size(); ++i) c.actuated.push_back(spec::string((*names)[i], join(p, i)));
  }
  if (const json* locked = f.find("locked_positions")) {
    const std::string p = f.path("locked_positions");
    if (!locked->is_object()) spec::wrong_type(p, "an object (joint name: position)", *locked);
    if (locked->size() > static_cast<std::size_t>(kMaxLockedJoints))
      throw SpecError(p, "more than " + std::to_string(kMaxLockedJoints) + " locked joints");
    for (const auto& [name, value] : locked->items()) c.locked_positions[name] = spec::number(value, join(p, name));
  }
  return c;
}

RobotParams read_robot(const json& j) {
  const spec::Object f(j, "/robot", scenario_fields().keys("/robot"));
  RobotParams r;
  if (f.find("urdf_file"))
    throw SpecError(f.path("urdf_file"), "only a scenario file read by the CLI may name a URDF file; give \"urdf\", the document itself");
  if (const json* urdf = f.find("urdf")) {
    if (f.find("base") || f.find("links"))
      throw SpecError(f.path("urdf"), "give either \"urdf\" or the planar \"base\" and \"links\", not both");
    r.urdf = spec::string(*urdf, f.path("urdf"));
    r.urdf_joints = read_urdf_joint_choice(f);
    r.spatial = read_urdf(r.urdf, f.path("urdf"), r.urdf_joints, f.path());
    r.links.clear();
    return r;
  }
  for (const char* key : {"actuated_joints", "locked_positions"})
    if (f.find(key)) throw SpecError(f.path(key), "only a URDF robot (\"urdf\") has named joints to choose or lock");
  const spec::Object b(f.object_or_empty("base"), f.path("base"), scenario_fields().keys("/robot/base"));
  b.read("mass", r.base.mass);
  b.read("inertia", r.base.inertia);
  b.read("joint_offset", r.base.joint_offset);
  if (const json* links = f.find("links")) {
    const std::string p = f.path("links");
    if (spec::array(*links, p).empty() || links->size() > static_cast<std::size_t>(kMaxLinks))
      throw SpecError(p, "expected 1 to " + std::to_string(kMaxLinks) + " links, got " + std::to_string(links->size()));
    r.links.clear();
    for (std::size_t i = 0; i < links->size(); ++i) r.links.push_back(read_link((*links)[i], join(p, i)));
  }
  return r;
}

PlantScales read_plant(const json& j, int n) {
  const spec::Object f(j, "/plant", scenario_fields().keys("/plant"));
  PlantScales p;
  f.read("base_mass_scale", p.base_mass_scale);
  f.read("base_inertia_scale", p.base_inertia_scale);
  p.link_mass_scale = per_joint(f, "link_mass_scale", n, p.link_mass_scale);
  p.link_inertia_scale = per_joint(f, "link_inertia_scale", n, p.link_inertia_scale);
  return p;
}

ReferenceParams read_reference(const json& j, int n) {
  const spec::Object f(j, "/reference", scenario_fields().keys("/reference"));
  ReferenceParams r;
  r.amplitude = per_joint(f, "amplitude", n, r.amplitude);
  r.frequency = per_joint(f, "frequency", n, r.frequency);
  r.phase = per_joint(f, "phase", n, r.phase);
  r.offset = per_joint(f, "offset", n, r.offset);
  return r;
}

// The default start is on the reference, q(0) = q_d(0), so no initial error.
InitialState read_initial(const json& j, int n, const ReferenceParams& ref) {
  const spec::Object f(j, "/initial", scenario_fields().keys("/initial"));
  InitialState s;
  f.read("base_angle", s.base_angle);
  std::vector<double> on_reference(n);
  for (int i = 0; i < n; ++i) on_reference[i] = ref.offset[i] + ref.amplitude[i] * std::sin(ref.phase[i]);
  s.joint_angles = per_joint(f, "joint_angles", n, on_reference);
  s.joint_rates = per_joint(f, "joint_rates", n, s.joint_rates);
  return s;
}

DisturbanceParams read_disturbance(const json& j, int n) {
  const spec::Object f(j, "/disturbance", scenario_fields().keys("/disturbance"));
  DisturbanceParams d;
  d.amplitude = per_joint(f, "amplitude", n, d.amplitude);
  d.frequency = per_joint(f, "frequency", n, d.frequency);
  d.phase = per_joint(f, "phase", n, d.phase);
  f.read("noise_std", d.noise_std);
  return d;
}

FaultEvent read_fault(const json& j, const std::string& path) {
  const spec::Object f(j, path, scenario_fields().keys("/faults/*"));
  FaultEvent e;
  // The range [0, n-1] is checked by validate(); here it only has to be an int.
  if (const json* v = f.find("actuator"))
    e.actuator = static_cast<int>(spec::integer(*v, f.path("actuator"), INT_MIN, INT_MAX));
  f.read("start", e.start);
  f.read("effectiveness", e.effectiveness);
  if (const json* v = f.find("kind")) e.kind = spec::enum_value<FaultKind>(*v, f.path("kind"), kFaultKinds);
  f.read("duration", e.duration);
  f.read("period", e.period);
  f.read("duty", e.duty);
  f.read("bias", e.bias);
  return e;
}

std::vector<FaultEvent> read_faults(const json* j) {
  std::vector<FaultEvent> faults;
  if (!j) return faults;
  if (spec::array(*j, "/faults").size() > static_cast<std::size_t>(kMaxFaults))
    throw SpecError("/faults", "expected at most " + std::to_string(kMaxFaults) + " fault events, got " +
                                   std::to_string(j->size()));
  for (std::size_t i = 0; i < j->size(); ++i)
    faults.push_back(read_fault((*j)[i], join("/faults", i)));
  return faults;
}

// torque_limit: null (no saturation), one positive number for all actuators,
// or one per actuator. Element ranges are checked by validate().
ActuatorParams read_actuators(const json& j, const RobotParams& robot) {
  const spec::Object f(j, "/actuators", scenario_fields().keys("/actuators"));
  ActuatorParams a;
  if (const json* v = f.find_nullable("torque_limit")) a.torque_limit = read_torque_limit(*v, robot, f.path("torque_limit"));
  return a;
}

SensorParams read_sensors(const json& j) {
  const spec::Object f(j, "/sensors", scenario_fields().keys("/sensors"));
  SensorParams s;
  f.read("angle_noise_std", s.angle_noise_std);
  f.read("rate_noise_std", s.rate_noise_std);
  return s;
}

// Only the active type's gains are read; a key of another type is unknown, so
// that a gain meant for another controller is not silently ignored.
ControllerParams read_controller(const json& j, int n) {
  const spec::Object f(j, "/controller", scenario_fields().keys("/controller"));
  const ControllerDescription* type = &default_controller();
  if (const json* v = f.find("type")) type = &controller_named(*v, f.path("type"));
  return read_controller_gains(*type, f.object_or_empty("gains"), n, f.path("gains"));
}

SimulationParams read_simulation(const json& j) {
  const spec::Object f(j, "/simulation", scenario_fields().keys("/simulation"));
  SimulationParams s;
  f.read("duration", s.duration);
  f.read("dt", s.dt);
  f.read("control_period", s.control_period);
  if (const json* v = f.find("record_every"))
    s.record_every = static_cast<int>(spec::integer(*v, f.path("record_every"), INT_MIN, INT_MAX));
  if (const json* v = f.find("seed")) s.seed = spec::seed(*v, f.path("seed"));
  return s;
}

EvaluationParams read_evaluation(const json& j) {
  const spec::Object f(j, "/evaluation", scenario_fields().keys("/evaluation"));
  EvaluationParams e;
  f.read("settle_time", e.settle_time);
  f.read("tolerance", e.tolerance);
  if (const json* v = f.find("within_velocity_limits"))
    e.within_velocity_limits = spec::boolean(*v, f.path("within_velocity_limits"));
  return e;
}

// ---------------------------------------------------------------- writers

json to_json(const RobotParams& r) {
  // The actuated joints as resolved; the locked positions as given (the
  // others are 0), so that widening actuated_joints needs no entry removed.
  if (r.is_spatial()) {
    json locked = json::object();
    for (const auto& [name, value] : r.urdf_joints.locked_positions) locked[name] = value;
    return {{"urdf", r.urdf}, {"actuated_joints", r.spatial->joint_names}, {"locked_positions", locked}};
  }
  json links = json::array();
  for (const LinkParams& l : r.links)
    links.push_back({{"length", l.length}, {"mass", l.mass}, {"inertia", l.inertia}, {"com", l.com}});
  return {{"base", {{"mass", r.base.mass}, {"inertia", r.base.inertia}, {"joint_offset", r.base.joint_offset}}},
          {"links", links}};
}

json to_json(const FaultEvent& e) {
  return {{"actuator", e.actuator}, {"start", e.start},   {"effectiveness", e.effectiveness},
          {"kind", to_string(e.kind)}, {"duration", e.duration}, {"period", e.period},
          {"duty", e.duty},           {"bias", e.bias}};
}

json to_json(const ControllerParams& c) { return {{"type", c.type}, {"gains", controller_gains_to_json(c)}}; }

// ---------------------------------------------------------------- checks

void check_finite(double v, const std::string& p) {
  if (!std::isfinite(v)) throw SpecError::out_of_range(p, "must be finite", number_text(v));
}
// In [lo, hi], with either end open; the message shows the interval as written.
// v finite and in `range`, else the validator's error at p.
void check_range(double v, const ValueRange& range, const std::string& p) {
  check_finite(v, p);
  if (!range.contains(v)) throw SpecError::out_of_range(p, range.requirement(), number_text(v));
}

void check_in(double v, double lo, double hi, const std::string& p, bool lo_open = false, bool hi_open = false) {
  check_range(v, ValueRange{lo, hi, lo_open, hi_open}, p);
}

// The field's own range (scenario_fields.cpp): one number at `p`, or each
// entry of the per-joint array at `p` (which must have n entries).
void check_field(double v, const std::string& p) { check_range(v, scenario_fields().at(p).range, p); }
void check_joints(const std::vector<double>& v, int n, const std::string& p) {
  if (v.size() != static_cast<std::size_t>(n)) throw SpecError(p, spec::per_joint_count_message(n, v.size()));
  const ValueRange& range = scenario_fields().at(p).range;
  for (int i = 0; i < n; ++i) check_range(v[i], range, join(p, i));
}

// x / dt is an integer k >= 1 within 1e-9 relative (x and dt already finite, > 0).
bool is_multiple_of(double x, double dt) {
  const double r = x / dt;
  const double k = std::round(r);
  return k >= 1 && std::abs(r - k) <= 1e-9 * r;
}

void validate_robot(const RobotParams& r) {
  if (r.is_spatial()) return;  // read_urdf checked it
  const int n = r.n();
  if (n < 1 || n > kMaxLinks)
    throw SpecError("/robot/links", "expected 1 to " + std::to_string(kMaxLinks) + " links, got " + std::to_string(n));
  check_field(r.base.mass, "/robot/base/mass");
  check_field(r.base.inertia, "/robot/base/inertia");
  check_field(r.base.joint_offset, "/robot/base/joint_offset");
  for (int i = 0; i < n; ++i) {
    const LinkParams& l = r.links[i];
    const std::string p = join("/robot/links", i);
    check_field(l.length, p + "/length");
    check_field(l.mass, p + "/mass");
    check_field(l.inertia, p + "/inertia");
    check_in(l.com, 0, l.length, p + "/com");  // a rule between two fields
  }
}

void validate_fault(const FaultEvent& e, int n, const std::string& p) {
  if (e.actuator < 0 || e.actuator >= n)
    throw SpecError::out_of_range(p + "/actuator", "must be in [0, " + std::to_string(n - 1) + "]",
                                  std::to_string(e.actuator));
  check_field(e.start, p + "/start");  // a start beyond the duration is allowed: the fault never occurs
  check_field(e.effectiveness, p + "/effectiveness");
  check_field(e.duration, p + "/duration");
  if (e.kind == FaultKind::ramp && !(e.duration > 0))
    throw SpecError::out_of_range(p + "/duration", "must be > 0 for a ramp fault", number_text(e.duration));
  check_field(e.period, p + "/period");
  check_field(e.duty, p + "/duty");
  check_field(e.bias, p + "/bias");
}

void validate_controller(const ControllerParams& c, int n) {
  if (!find_controller(c.type))
    throw SpecError::out_of_range("/controller/type", "must be one of " + controller_names_text(), json(c.type).dump());
  validate_controller_gains(c, n, "/controller/gains");
}

void validate_simulation(const SimulationParams& s, const EvaluationParams& e) {
  check_field(s.dt, "/simulation/dt");
  check_field(s.duration, "/simulation/duration");
  if (!is_multiple_of(s.duration, s.dt))
    throw SpecError::out_of_range("/simulation/duration", "must be an integer multiple of dt = " + number_text(s.dt),
                                  number_text(s.duration));
  check_field(s.control_period, "/simulation/control_period");
  if (s.control_period > 0 && !is_multiple_of(s.control_period, s.dt))
    throw SpecError::out_of_range("/simulation/control_period",
                                  "must be 0 or an integer multiple of dt = " + number_text(s.dt),
                                  number_text(s.control_period));
  if (!scenario_fields().field("/simulation/record_every").range.contains(s.record_every))
    throw SpecError::out_of_range("/simulation/record_every", scenario_fields().field("/simulation/record_every").range.requirement(),
                                  std::to_string(s.record_every));
  check_field(e.settle_time, "/evaluation/settle_time");
  if (!(e.settle_time < s.duration))
    throw SpecError::out_of_range("/evaluation/settle_time", "must be < duration = " + number_text(s.duration),
                                  number_text(e.settle_time));
  check_field(e.tolerance, "/evaluation/tolerance");
}

}  // namespace

// ---------------------------------------------------------------- public API

std::vector<double> read_torque_limit(const json& v, const RobotParams& robot, const std::string& p) {
  const int n = robot.n();
  std::vector<double> limit;
  if (v.is_string()) {
    if (v.get<std::string>() != "urdf")
      throw SpecError::out_of_range(p, "must be null, a number, an array or \"urdf\"", v.dump());
    if (!robot.is_spatial()) throw SpecError(p, "\"urdf\" takes a URDF robot's effort limits; this robot is planar");
    for (int i = 0; i < n; ++i)
      if (std::isnan(robot.spatial->effort_limit[i]))
        throw SpecError(p, "joint '" + robot.spatial->joint_names[i] + "' has no effort limit (> 0) in the URDF");
    limit = robot.spatial->effort_limit;
  } else if (v.is_number()) {
    const double all = spec::number(v, p);
    // Checked here because the scalar form has no per-element path to report.
    const ValueRange& range = scenario_fields().field("/actuators/torque_limit").range;
    if (!range.contains(all)) throw SpecError::out_of_range(p, range.requirement(), number_text(all));
    limit.assign(n, all);
  } else if (v.is_array()) {
    limit = spec::per_joint(v, p, n);
  } else {
    spec::wrong_type(p, "null, a number, an array or \"urdf\"", v);
  }
  return limit;
}

ControllerParams read_controller_gains(const ControllerDescription& type, const json& gains, int n,
                                       const std::string& path) {
  ControllerParams c = default_controller_params(type, n);
  std::vector<std::string> names;
  for (const GainDescription& g : type.gains) names.push_back(g.name);
  const spec::Object a(gains, path, names);
  for (std::size_t k = 0; k < type.gains.size(); ++k) {
    const GainDescription& g = type.gains[k];
    if (g.kind == GainKind::scalar) a.read(g.name.c_str(), c.gains[k][0]);
    else c.gains[k] = per_joint(a, g.name.c_str(), n, {g.default_value});
  }
  return c;
}

json controller_gains_to_json(const ControllerParams& c) {
  const ControllerDescription& type = controller_description(c.type);
  json gains = json::object();
  for (std::size_t k = 0; k < type.gains.size(); ++k)
    gains[type.gains[k].name] = type.gains[k].kind == GainKind::scalar ? json(c.gains.at(k).at(0)) : json(c.gains.at(k));
  return gains;
}

void validate_controller_gains(const ControllerParams& c, int n, const std::string& path) {
  const ControllerDescription& type = controller_description(c.type);
  const std::string p = path + "/";
  if (c.gains.size() != type.gains.size())
    throw SpecError(path, "expected the " + std::to_string(type.gains.size()) + " gains of " + c.type + ", got " +
                              std::to_string(c.gains.size()));
  for (std::size_t k = 0; k < type.gains.size(); ++k) {
    const GainDescription& g = type.gains[k];
    const auto in_range = [&](double v, const std::string& at) { check_range(v, g.range, at); };
    if (g.kind == GainKind::per_joint) {
      if (c.gains[k].size() != static_cast<std::size_t>(n))
        throw SpecError(p + g.name, spec::per_joint_count_message(n, c.gains[k].size()));
      for (int i = 0; i < n; ++i) in_range(c.gains[k][static_cast<std::size_t>(i)], join(p + g.name, static_cast<std::size_t>(i)));
    } else {
      if (c.gains[k].size() != 1)
        throw SpecError(p + g.name, "expected one value, got " + std::to_string(c.gains[k].size()));
      in_range(c.gains[k][0], p + g.name);
    }
  }
}

Scenario scenario_from_json(const json& doc) {
  Scenario s = read_scenario(doc);
  validate(s);
  return s;
}

Scenario read_scenario(const json& doc) {
  const spec::Object f(doc, "", scenario_fields().keys(""));
  f.check_schema_key();
  Scenario s;
  s.robot = read_robot(f.object_or_empty("robot"));
  const int n = s.n();
  s.plant = read_plant(f.object_or_empty("plant"), n);
  s.reference = read_reference(f.object_or_empty("reference"), n);
  s.initial = read_initial(f.object_or_empty("initial"), n, s.reference);  // its default needs the reference
  s.disturbance = read_disturbance(f.object_or_empty("disturbance"), n);
  s.faults = read_faults(f.find("faults"));
  s.actuators = read_actuators(f.object_or_empty("actuators"), s.robot);
  s.sensors = read_sensors(f.object_or_empty("sensors"));
  s.controller = read_controller(f.object_or_empty("controller"), n);
  s.simulation = read_simulation(f.object_or_empty("simulation"));
  s.evaluation = read_evaluation(f.object_or_empty("evaluation"));
  return s;
}

ScenarioProbe::ScenarioProbe(const json& doc) : doc_(doc), parsed_(scenario_from_json(doc)) {}

void ScenarioProbe::check(const std::string& pointer, const json& value) const {
  // The field's typed setter on the parsed document: what the reader does
  // with the document so changed (core/montecarlo/sample_builder.hpp, tested
  // against the parse there), without parsing the rest again.
  FieldSetter field;
  try {
    field = scenario_setter(parsed_, doc_, pointer);
  } catch (const SpecError&) {  // no field, or one no value can be set at: the reader's own error
    json probe = doc_;
    set_by_pointer(probe, pointer, value);
    scenario_from_json(probe);
    return;
  }
  Scenario s = parsed_;
  field.set(s, value);
  if (field.reshapes_robot) read_robot_again(s);
  validate(s);
}

json scenario_to_json(const Scenario& s) {
  const PlantScales& p = s.plant;
  const ReferenceParams& r = s.reference;
  const DisturbanceParams& d = s.disturbance;
  const SimulationParams& sim = s.simulation;
  json faults = json::array();
  for (const FaultEvent& e : s.faults) faults.push_back(to_json(e));
  const std::vector<double>& limit = s.actuators.torque_limit;
  return {
      {"robot", to_json(s.robot)},
      {"plant",
       {{"base_mass_scale", p.base_mass_scale},
        {"base_inertia_scale", p.base_inertia_scale},
        {"link_mass_scale", p.link_mass_scale},
        {"link_inertia_scale", p.link_inertia_scale}}},
      {"initial",
       {{"base_angle", s.initial.base_angle},
        {"joint_angles", s.initial.joint_angles},
        {"joint_rates", s.initial.joint_rates}}},
      {"reference", {{"amplitude", r.amplitude}, {"frequency", r.frequency}, {"phase", r.phase}, {"offset", r.offset}}},
      {"disturbance",
       {{"amplitude", d.amplitude}, {"frequency", d.frequency}, {"phase", d.phase}, {"noise_std", d.noise_std}}},
      {"faults", faults},
      {"actuators", {{"torque_limit", limit.empty() ? json(nullptr) : json(limit)}}},
      {"sensors", {{"angle_noise_std", s.sensors.angle_noise_std}, {"rate_noise_std", s.sensors.rate_noise_std}}},
      {"controller", to_json(s.controller)},
      {"simulation",
       {{"duration", sim.duration},
        {"dt", sim.dt},
        {"control_period", sim.control_period},
        {"record_every", sim.record_every},
        {"seed", sim.seed}}},
      {"evaluation",
       {{"settle_time", s.evaluation.settle_time},
        {"tolerance", s.evaluation.tolerance},
        {"within_velocity_limits", s.evaluation.within_velocity_limits}}},
  };
}

void validate(const Scenario& s) {
  validate_robot(s.robot);
  const int n = s.n();
  const PlantScales& p = s.plant;
  check_field(p.base_mass_scale, "/plant/base_mass_scale");
  check_field(p.base_inertia_scale, "/plant/base_inertia_scale");
  check_joints(p.link_mass_scale, n, "/plant/link_mass_scale");
  check_joints(p.link_inertia_scale, n, "/plant/link_inertia_scale");
  check_field(s.initial.base_angle, "/initial/base_angle");
  check_joints(s.initial.joint_angles, n, "/initial/joint_angles");
  check_joints(s.initial.joint_rates, n, "/initial/joint_rates");
  check_joints(s.reference.amplitude, n, "/reference/amplitude");
  check_joints(s.reference.frequency, n, "/reference/frequency");
  check_joints(s.reference.phase, n, "/reference/phase");
  check_joints(s.reference.offset, n, "/reference/offset");
  check_joints(s.disturbance.amplitude, n, "/disturbance/amplitude");
  check_joints(s.disturbance.frequency, n, "/disturbance/frequency");
  check_joints(s.disturbance.phase, n, "/disturbance/phase");
  check_field(s.disturbance.noise_std, "/disturbance/noise_std");
  for (std::size_t i = 0; i < s.faults.size(); ++i) validate_fault(s.faults[i], n, join("/faults", i));
  if (!s.actuators.torque_limit.empty()) check_joints(s.actuators.torque_limit, n, "/actuators/torque_limit");
  check_field(s.sensors.angle_noise_std, "/sensors/angle_noise_std");
  check_field(s.sensors.rate_noise_std, "/sensors/rate_noise_std");
  validate_controller(s.controller, n);
  validate_simulation(s.simulation, s.evaluation);
  if (s.evaluation.within_velocity_limits) {
    if (!(s.robot.is_spatial() && has_limit(s.robot.spatial->velocity_limit)))
      throw SpecError("/evaluation/within_velocity_limits",
                      "no actuated joint has a velocity limit (a URDF <limit velocity> > 0) to stay within");
  }
}

json read_scenario_document(const std::string& file) {
  json doc = read_json_file(file, "", "scenario file");
  inline_urdf_file(doc, std::filesystem::path(file).parent_path(), "");
  return doc;
}

Scenario load_scenario_file(const std::string& file) { return scenario_from_json(read_scenario_document(file)); }

namespace {

// A decimal array index of RFC 6901 ("0", or no leading zero) below `size`.
bool array_index(const std::string& token, std::size_t size, std::size_t& index) {
  if (token.empty() || token.size() > 9 || (token.size() > 1 && token[0] == '0') ||
      !std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  index = std::stoul(token);
  return index < size;
}

// Whether the field at `path` is an object keyed by names of the robot's
// (FieldType::joint_positions), not by fields of the scenario.
bool is_name_keyed(const std::string& path) {
  const std::string pattern = field_pattern(path);
  for (const FieldDoc& f : scenario_fields().all())
    if (f.pointer == pattern) return f.type == FieldType::joint_positions;
  return false;
}

// set_by_pointer in a document as written: objects on the way are made, array elements must be there.
void set_as_written(json& doc, const json::json_pointer& ptr, const std::string& pointer, const json& value) {
  std::vector<std::string> tokens;
  for (json::json_pointer p = ptr; !p.empty(); p = p.parent_pointer()) tokens.insert(tokens.begin(), p.back());
  json* at = &doc;
  for (const std::string& token : tokens) {
    if (at->is_null()) *at = json::object();
    std::size_t index = 0;
    if (at->is_object()) {
      at = &(*at)[token];
    } else if (at->is_array() && array_index(token, at->size(), index)) {
      at = &(*at)[index];
    } else {
      throw SpecError(pointer, "no such field in the scenario");
    }
  }
  *at = value;
}

json::json_pointer parse_pointer(const std::string& pointer) {
  try {
    return json::json_pointer(pointer);
  } catch (const json::exception&) {
    throw SpecError(pointer, "invalid JSON Pointer");
  }
}

}  // namespace

void check_scenario_pointer(const json& doc, const std::string& pointer) {
  const json::json_pointer ptr = parse_pointer(pointer);
  bool exists = false;
  try {
    exists = doc.contains(ptr);
  } catch (const json::exception&) {  // e.g. a malformed array index such as "01"
  }
  // A member of a name-keyed field (robot.locked_positions) may be added: its
  // names are the robot's joints, not fields of the scenario.
  if (!exists && is_name_keyed(ptr.parent_pointer().to_string()) && doc.contains(ptr.parent_pointer()) &&
      doc[ptr.parent_pointer()].is_object())
    exists = true;
  if (!exists) throw SpecError(pointer, "no such field in the scenario");
}

void set_by_pointer(json& doc, const std::string& pointer, const json& value, bool as_written) {
  const json::json_pointer ptr = parse_pointer(pointer);
  if (as_written) return set_as_written(doc, ptr, pointer, value);
  check_scenario_pointer(doc, pointer);
  doc[ptr] = value;
}

}  // namespace ftclab
