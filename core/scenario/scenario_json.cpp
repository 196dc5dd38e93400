// Scenario <-> JSON. Reading has two stages: the read_* functions check shape
// (unknown keys, types, per-joint lengths) while filling a default-constructed
// struct, then validate() checks ranges on the struct, so that a scenario built
// in code gets the same checks and the same paths as one read from JSON.
#include "core/scenario/scenario_json.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string_view>

#include "core/controllers/registry.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// ---------------------------------------------------------------- paths, text

// RFC 6901: '~' is written "~0" and '/' is written "~1" inside a token.
std::string escape(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string join(const std::string& path, std::string_view key) { return path + "/" + escape(key); }
std::string join(const std::string& path, std::size_t index) { return path + "/" + std::to_string(index); }

// Shortest text that reads back as the same double ("1.3", not "1.3000000000000000444").
std::string fmt(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string got_type(const json& v) { return std::string("got ") + v.type_name(); }

std::string entries_message(int n, std::size_t got) {
  return "expected " + std::to_string(n) + (n == 1 ? " entry" : " entries") + " (one per link), got " +
         std::to_string(got);
}

constexpr std::array kFaultKinds{FaultKind::step, FaultKind::ramp, FaultKind::intermittent};

// ---------------------------------------------------------------- typed reads

double as_number(const json& v, const std::string& path) {
  if (!v.is_number()) throw SpecError(path, "expected a number, " + got_type(v));
  return v.get<double>();
}

// Integral floats (3.0) are accepted: JSON does not distinguish them from 3,
// and some writers (JavaScript, Python floats) emit them.
long long as_integer(const json& v, const std::string& path, long long lo, long long hi) {
  if (!v.is_number()) throw SpecError(path, "expected an integer, " + got_type(v));
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (d != std::floor(d)) throw SpecError(path, "expected an integer, got " + fmt(d));
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
      throw SpecError(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + fmt(d));
    return static_cast<long long>(d);
  }
  const bool too_big = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi);
  if (too_big || v.get<long long>() < lo || v.get<long long>() > hi)
    throw SpecError(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
  return v.get<long long>();
}

// The seed spans the full unsigned 64-bit range, beyond long long.
unsigned long long as_seed(const json& v, const std::string& path) {
  if (v.is_number_unsigned()) return v.get<unsigned long long>();
  if (!v.is_number()) throw SpecError(path, "expected an integer, " + got_type(v));
  const double d = v.get<double>();
  if (v.is_number_float() && d != std::floor(d)) throw SpecError(path, "expected an integer, got " + fmt(d));
  if (d < 0 || d >= 0x1p64) throw SpecError(path, "must be a non-negative integer, got " + v.dump());
  return static_cast<unsigned long long>(d);
}

template <class Enum, std::size_t N>
Enum as_enum(const json& v, const std::string& path, const std::array<Enum, N>& values) {
  if (!v.is_string()) throw SpecError(path, "expected a string, " + got_type(v));
  std::string allowed;
  for (Enum e : values) {
    if (v.get_ref<const std::string&>() == to_string(e)) return e;
    allowed += (allowed.empty() ? "\"" : ", \"") + std::string(to_string(e)) + "\"";
  }
  throw SpecError(path, "must be one of " + allowed + ", got " + v.dump());
}

// Default for n joints from a 2-link default: joint i takes entry i % 2, so
// alternating patterns (phases 0, pi/2) carry over to any n.
std::vector<double> per_joint_default(const std::vector<double>& two_link, int n) {
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) out[i] = two_link[i % two_link.size()];
  return out;
}

std::vector<double> as_per_joint(const json& v, const std::string& path, int n) {
  if (!v.is_array()) throw SpecError(path, "expected an array, " + got_type(v));
  if (v.size() != static_cast<std::size_t>(n)) throw SpecError(path, entries_message(n, v.size()));
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) out[i] = as_number(v[i], join(path, i));
  return out;
}

// A JSON object whose keys have been checked against the schema; absent
// fields leave the caller's default in place.
class Fields {
 public:
  Fields(const json& j, std::string path, std::initializer_list<const char*> keys) : j_(j), path_(std::move(path)) {
    check_keys(keys);
  }
  Fields(const json& j, std::string path, const std::vector<std::string>& keys) : j_(j), path_(std::move(path)) {
    check_keys(keys);
  }

  std::string path(const char* key) const { return join(path_, key); }
  const json* find(const char* key) const {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  // A sub-object; an absent one reads as {} so that its fields take defaults.
  const json& object(const char* key) const {
    static const json empty = json::object();
    const json* v = find(key);
    return v ? *v : empty;
  }
  void get(const char* key, double& out) const {
    if (const json* v = find(key)) out = as_number(*v, path(key));
  }
  std::vector<double> per_joint(const char* key, int n, const std::vector<double>& two_link_default) const {
    const json* v = find(key);
    return v ? as_per_joint(*v, path(key), n) : per_joint_default(two_link_default, n);
  }

 private:
  template <class Keys>
  void check_keys(const Keys& keys) const {
    if (!j_.is_object()) throw SpecError(path_, "expected an object, " + got_type(j_), path_.empty());
    for (const auto& item : j_.items()) {
      const auto known = [&](const auto& k) { return item.key() == k; };
      if (std::none_of(keys.begin(), keys.end(), known)) throw SpecError(join(path_, item.key()), "unknown key");
    }
  }

  const json& j_;
  std::string path_;
};


// ---------------------------------------------------------------- readers

LinkParams read_link(const json& j, const std::string& path) {
  const Fields f(j, path, {"length", "mass", "inertia", "com"});
  LinkParams l;
  f.get("length", l.length);
  f.get("mass", l.mass);
  f.get("inertia", l.inertia);
  l.com = l.length / 2;  // the struct's com default only fits the default length
  f.get("com", l.com);
  return l;
}

RobotParams read_robot(const json& j) {
  const Fields f(j, "/robot", {"base", "links"});
  RobotParams r;
  const Fields b(f.object("base"), f.path("base"), {"mass", "inertia", "joint_offset"});
  b.get("mass", r.base.mass);
  b.get("inertia", r.base.inertia);
  b.get("joint_offset", r.base.joint_offset);
  if (const json* links = f.find("links")) {
    const std::string p = f.path("links");
    if (!links->is_array()) throw SpecError(p, "expected an array, " + got_type(*links));
    if (links->empty() || links->size() > static_cast<std::size_t>(kMaxLinks))
      throw SpecError(p, "expected 1 to " + std::to_string(kMaxLinks) + " links, got " + std::to_string(links->size()));
    r.links.clear();
    for (std::size_t i = 0; i < links->size(); ++i) r.links.push_back(read_link((*links)[i], join(p, i)));
  }
  return r;
}

PlantScales read_plant(const json& j, int n) {
  const Fields f(j, "/plant", {"base_mass_scale", "base_inertia_scale", "link_mass_scale", "link_inertia_scale"});
  PlantScales p;
  f.get("base_mass_scale", p.base_mass_scale);
  f.get("base_inertia_scale", p.base_inertia_scale);
  p.link_mass_scale = f.per_joint("link_mass_scale", n, p.link_mass_scale);
  p.link_inertia_scale = f.per_joint("link_inertia_scale", n, p.link_inertia_scale);
  return p;
}

ReferenceParams read_reference(const json& j, int n) {
  const Fields f(j, "/reference", {"amplitude", "frequency", "phase", "offset"});
  ReferenceParams r;
  r.amplitude = f.per_joint("amplitude", n, r.amplitude);
  r.frequency = f.per_joint("frequency", n, r.frequency);
  r.phase = f.per_joint("phase", n, r.phase);
  r.offset = f.per_joint("offset", n, r.offset);
  return r;
}

// The default start is on the reference, q(0) = q_d(0), so no initial error.
InitialState read_initial(const json& j, int n, const ReferenceParams& ref) {
  const Fields f(j, "/initial", {"base_angle", "joint_angles", "joint_rates"});
  InitialState s;
  f.get("base_angle", s.base_angle);
  std::vector<double> on_reference(n);
  for (int i = 0; i < n; ++i) on_reference[i] = ref.offset[i] + ref.amplitude[i] * std::sin(ref.phase[i]);
  s.joint_angles = f.per_joint("joint_angles", n, on_reference);
  s.joint_rates = f.per_joint("joint_rates", n, s.joint_rates);
  return s;
}

DisturbanceParams read_disturbance(const json& j, int n) {
  const Fields f(j, "/disturbance", {"amplitude", "frequency", "phase", "noise_std"});
  DisturbanceParams d;
  d.amplitude = f.per_joint("amplitude", n, d.amplitude);
  d.frequency = f.per_joint("frequency", n, d.frequency);
  d.phase = f.per_joint("phase", n, d.phase);
  f.get("noise_std", d.noise_std);
  return d;
}

FaultEvent read_fault(const json& j, const std::string& path) {
  const Fields f(j, path, {"actuator", "start", "effectiveness", "kind", "duration", "period", "duty", "bias"});
  FaultEvent e;
  // The range [0, n-1] is checked by validate(); here it only has to be an int.
  if (const json* v = f.find("actuator"))
    e.actuator = static_cast<int>(as_integer(*v, f.path("actuator"), INT_MIN, INT_MAX));
  f.get("start", e.start);
  f.get("effectiveness", e.effectiveness);
  if (const json* v = f.find("kind")) e.kind = as_enum(*v, f.path("kind"), kFaultKinds);
  f.get("duration", e.duration);
  f.get("period", e.period);
  f.get("duty", e.duty);
  f.get("bias", e.bias);
  return e;
}

std::vector<FaultEvent> read_faults(const json* j) {
  std::vector<FaultEvent> faults;
  if (!j) return faults;
  if (!j->is_array()) throw SpecError("/faults", "expected an array, " + got_type(*j));
  for (std::size_t i = 0; i < j->size(); ++i) faults.push_back(read_fault((*j)[i], join("/faults", i)));
  return faults;
}

// torque_limit: null (no saturation), one positive number for all actuators,
// or one per actuator. Element ranges are checked by validate().
ActuatorParams read_actuators(const json& j, int n) {
  const Fields f(j, "/actuators", {"torque_limit"});
  ActuatorParams a;
  const json* v = f.find("torque_limit");
  const std::string p = f.path("torque_limit");
  if (!v || v->is_null()) return a;
  if (v->is_number()) {
    const double limit = v->get<double>();
    // Checked here because the scalar form has no per-element path to report.
    if (!(limit > 0)) throw SpecError(p, "must be > 0, got " + fmt(limit));
    a.torque_limit.assign(n, limit);
  } else if (v->is_array()) {
    a.torque_limit = as_per_joint(*v, p, n);
  } else {
    throw SpecError(p, "expected null, a number or an array, " + got_type(*v));
  }
  return a;
}

SensorParams read_sensors(const json& j) {
  const Fields f(j, "/sensors", {"angle_noise_std", "rate_noise_std"});
  SensorParams s;
  f.get("angle_noise_std", s.angle_noise_std);
  f.get("rate_noise_std", s.rate_noise_std);
  return s;
}

// Only the active type's gains are read; a key of another type is unknown, so
// that a gain meant for another controller is not silently ignored.
ControllerParams read_controller(const json& j, int n) {
  const Fields f(j, "/controller", {"type", "gains"});
  const ControllerDescription* type = &default_controller();
  if (const json* v = f.find("type")) type = &controller_named(*v, f.path("type"));
  ControllerParams c = default_controller_params(*type, n);
  std::vector<std::string> names;
  for (const GainDescription& g : type->gains) names.push_back(g.name);
  const Fields a(f.object("gains"), f.path("gains"), names);
  for (std::size_t k = 0; k < type->gains.size(); ++k) {
    const GainDescription& g = type->gains[k];
    if (g.kind == GainKind::scalar) a.get(g.name.c_str(), c.gains[k][0]);
    else c.gains[k] = a.per_joint(g.name.c_str(), n, {g.default_value});
  }
  return c;
}

SimulationParams read_simulation(const json& j) {
  const Fields f(j, "/simulation", {"duration", "dt", "control_period", "record_every", "seed"});
  SimulationParams s;
  f.get("duration", s.duration);
  f.get("dt", s.dt);
  f.get("control_period", s.control_period);
  if (const json* v = f.find("record_every"))
    s.record_every = static_cast<int>(as_integer(*v, f.path("record_every"), INT_MIN, INT_MAX));
  if (const json* v = f.find("seed")) s.seed = as_seed(*v, f.path("seed"));
  return s;
}

EvaluationParams read_evaluation(const json& j) {
  const Fields f(j, "/evaluation", {"settle_time", "tolerance"});
  EvaluationParams e;
  f.get("settle_time", e.settle_time);
  f.get("tolerance", e.tolerance);
  return e;
}

// ---------------------------------------------------------------- writers

json to_json(const RobotParams& r) {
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

json to_json(const ControllerParams& c) {
  const ControllerDescription& type = controller_description(c.type);
  json gains = json::object();
  for (std::size_t k = 0; k < type.gains.size(); ++k)
    gains[type.gains[k].name] = type.gains[k].kind == GainKind::scalar ? json(c.gains.at(k).at(0)) : json(c.gains.at(k));
  return {{"type", c.type}, {"gains", gains}};
}

// ---------------------------------------------------------------- checks

void check_finite(double v, const std::string& p) {
  if (!std::isfinite(v)) throw SpecError(p, "must be finite, got " + fmt(v));
}
void check_gt(double v, double lo, const std::string& p) {
  check_finite(v, p);
  if (!(v > lo)) throw SpecError(p, "must be > " + fmt(lo) + ", got " + fmt(v));
}
void check_ge(double v, double lo, const std::string& p) {
  check_finite(v, p);
  if (!(v >= lo)) throw SpecError(p, "must be >= " + fmt(lo) + ", got " + fmt(v));
}
// In [lo, hi], with either end open; the message shows the interval as written.
void check_in(double v, double lo, double hi, const std::string& p, bool lo_open = false, bool hi_open = false) {
  check_finite(v, p);
  const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok)
    throw SpecError(p, std::string("must be in ") + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
                           (hi_open ? ")" : "]") + ", got " + fmt(v));
}

template <class Check>
void check_joints(const std::vector<double>& v, int n, const std::string& p, Check check) {
  if (v.size() != static_cast<std::size_t>(n)) throw SpecError(p, entries_message(n, v.size()));
  for (int i = 0; i < n; ++i) check(v[i], join(p, i));
}
const auto positive = [](double v, const std::string& p) { check_gt(v, 0, p); };
const auto non_negative = [](double v, const std::string& p) { check_ge(v, 0, p); };
const auto finite = [](double v, const std::string& p) { check_finite(v, p); };

// x / dt is an integer k >= 1 within 1e-9 relative (x and dt already finite, > 0).
bool is_multiple_of(double x, double dt) {
  const double r = x / dt;
  const double k = std::round(r);
  return k >= 1 && std::abs(r - k) <= 1e-9 * r;
}

void validate_robot(const RobotParams& r) {
  const int n = r.n();
  if (n < 1 || n > kMaxLinks)
    throw SpecError("/robot/links", "expected 1 to " + std::to_string(kMaxLinks) + " links, got " + std::to_string(n));
  check_gt(r.base.mass, 0, "/robot/base/mass");
  check_gt(r.base.inertia, 0, "/robot/base/inertia");
  check_ge(r.base.joint_offset, 0, "/robot/base/joint_offset");
  for (int i = 0; i < n; ++i) {
    const LinkParams& l = r.links[i];
    const std::string p = join("/robot/links", i);
    check_gt(l.length, 0, p + "/length");
    check_gt(l.mass, 0, p + "/mass");
    check_gt(l.inertia, 0, p + "/inertia");
    check_in(l.com, 0, l.length, p + "/com");
  }
}

void validate_fault(const FaultEvent& e, int n, const std::string& p) {
  if (e.actuator < 0 || e.actuator >= n)
    throw SpecError(p + "/actuator",
                    "must be in [0, " + std::to_string(n - 1) + "], got " + std::to_string(e.actuator));
  check_ge(e.start, 0, p + "/start");  // a start beyond the duration is allowed: the fault never occurs
  check_in(e.effectiveness, 0, 1, p + "/effectiveness");
  check_ge(e.duration, 0, p + "/duration");
  if (e.kind == FaultKind::ramp && !(e.duration > 0))
    throw SpecError(p + "/duration", "must be > 0 for a ramp fault, got " + fmt(e.duration));
  check_gt(e.period, 0, p + "/period");
  check_in(e.duty, 0, 1, p + "/duty", true, false);
  check_finite(e.bias, p + "/bias");
}

void validate_controller(const ControllerParams& c, int n) {
  const ControllerDescription* type = find_controller(c.type);
  if (!type) throw SpecError("/controller/type", "must be one of " + controller_names_text() + ", got \"" + c.type + "\"");
  const std::string p = "/controller/gains/";
  if (c.gains.size() != type->gains.size())
    throw SpecError("/controller/gains", "expected the " + std::to_string(type->gains.size()) + " gains of " + c.type +
                                             ", got " + std::to_string(c.gains.size()));
  for (std::size_t k = 0; k < type->gains.size(); ++k) {
    const GainDescription& g = type->gains[k];
    const auto in_range = [&](double v, const std::string& path) {
      check_finite(v, path);
      if (!g.range.contains(v)) throw SpecError(path, g.range.requirement() + ", got " + fmt(v));
    };
    if (g.kind == GainKind::per_joint) {
      check_joints(c.gains[k], n, p + g.name, in_range);
    } else {
      if (c.gains[k].size() != 1)
        throw SpecError(p + g.name, "expected one value, got " + std::to_string(c.gains[k].size()));
      in_range(c.gains[k][0], p + g.name);
    }
  }
}

void validate_simulation(const SimulationParams& s, const EvaluationParams& e) {
  check_gt(s.dt, 0, "/simulation/dt");
  check_ge(s.dt, 1e-6, "/simulation/dt");
  check_gt(s.duration, 0, "/simulation/duration");
  if (!is_multiple_of(s.duration, s.dt))
    throw SpecError("/simulation/duration",
                    "must be an integer multiple of dt = " + fmt(s.dt) + ", got " + fmt(s.duration));
  check_ge(s.control_period, 0, "/simulation/control_period");
  if (s.control_period > 0 && !is_multiple_of(s.control_period, s.dt))
    throw SpecError("/simulation/control_period",
                    "must be 0 or an integer multiple of dt = " + fmt(s.dt) + ", got " + fmt(s.control_period));
  if (s.record_every < 1)
    throw SpecError("/simulation/record_every", "must be >= 1, got " + std::to_string(s.record_every));
  check_ge(e.settle_time, 0, "/evaluation/settle_time");
  if (!(e.settle_time < s.duration))
    throw SpecError("/evaluation/settle_time",
                    "must be < duration = " + fmt(s.duration) + ", got " + fmt(e.settle_time));
  check_gt(e.tolerance, 0, "/evaluation/tolerance");
}

}  // namespace

// ---------------------------------------------------------------- public API

Scenario scenario_from_json(const json& doc) {
  const Fields f(doc, "", {"robot", "plant", "initial", "reference", "disturbance", "faults", "actuators", "sensors",
                           "controller", "simulation", "evaluation"});
  Scenario s;
  s.robot = read_robot(f.object("robot"));
  const int n = s.n();
  s.plant = read_plant(f.object("plant"), n);
  s.reference = read_reference(f.object("reference"), n);
  s.initial = read_initial(f.object("initial"), n, s.reference);  // its default needs the reference
  s.disturbance = read_disturbance(f.object("disturbance"), n);
  s.faults = read_faults(f.find("faults"));
  s.actuators = read_actuators(f.object("actuators"), n);
  s.sensors = read_sensors(f.object("sensors"));
  s.controller = read_controller(f.object("controller"), n);
  s.simulation = read_simulation(f.object("simulation"));
  s.evaluation = read_evaluation(f.object("evaluation"));
  validate(s);
  return s;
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
      {"evaluation", {{"settle_time", s.evaluation.settle_time}, {"tolerance", s.evaluation.tolerance}}},
  };
}

void validate(const Scenario& s) {
  validate_robot(s.robot);
  const int n = s.n();
  const PlantScales& p = s.plant;
  check_gt(p.base_mass_scale, 0, "/plant/base_mass_scale");
  check_gt(p.base_inertia_scale, 0, "/plant/base_inertia_scale");
  check_joints(p.link_mass_scale, n, "/plant/link_mass_scale", positive);
  check_joints(p.link_inertia_scale, n, "/plant/link_inertia_scale", positive);
  check_finite(s.initial.base_angle, "/initial/base_angle");
  check_joints(s.initial.joint_angles, n, "/initial/joint_angles", finite);
  check_joints(s.initial.joint_rates, n, "/initial/joint_rates", finite);
  check_joints(s.reference.amplitude, n, "/reference/amplitude", finite);
  check_joints(s.reference.frequency, n, "/reference/frequency", non_negative);
  check_joints(s.reference.phase, n, "/reference/phase", finite);
  check_joints(s.reference.offset, n, "/reference/offset", finite);
  check_joints(s.disturbance.amplitude, n, "/disturbance/amplitude", finite);
  check_joints(s.disturbance.frequency, n, "/disturbance/frequency", non_negative);
  check_joints(s.disturbance.phase, n, "/disturbance/phase", finite);
  check_ge(s.disturbance.noise_std, 0, "/disturbance/noise_std");
  for (std::size_t i = 0; i < s.faults.size(); ++i) validate_fault(s.faults[i], n, join("/faults", i));
  if (!s.actuators.torque_limit.empty()) check_joints(s.actuators.torque_limit, n, "/actuators/torque_limit", positive);
  check_ge(s.sensors.angle_noise_std, 0, "/sensors/angle_noise_std");
  check_ge(s.sensors.rate_noise_std, 0, "/sensors/rate_noise_std");
  validate_controller(s.controller, n);
  validate_simulation(s.simulation, s.evaluation);
}

Scenario load_scenario_file(const std::string& file) {
  return scenario_from_json(read_json_file(file, "", "scenario file"));
}

void set_by_pointer(json& doc, const std::string& pointer, const json& value) {
  json::json_pointer ptr;
  try {
    ptr = json::json_pointer(pointer);
  } catch (const json::exception&) {
    throw SpecError(pointer, "invalid JSON Pointer");
  }
  bool exists = false;
  try {
    exists = doc.contains(ptr);
  } catch (const json::exception&) {  // e.g. a malformed array index such as "01"
  }
  if (!exists) throw SpecError(pointer, "no such field in the scenario");
  doc[ptr] = value;
}

}  // namespace ftclab
