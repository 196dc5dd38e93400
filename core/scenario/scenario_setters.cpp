#include "core/scenario/scenario_setters.hpp"

#include <algorithm>
#include <climits>

#include "core/controllers/registry.hpp"
#include "core/model/spatial_robot.hpp"
#include "core/scenario/scenario_fields.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

bool is_index(const std::string& token) {
  return !token.empty() && token.size() <= 9 && std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// An entry of `size` named by `token` (checked to exist by check_scenario_pointer).
bool entry_index(const std::vector<std::string>& tail, std::size_t size, std::size_t& index) {
  if (tail.size() != 1 || !is_index(tail[0])) return false;
  index = std::stoul(tail[0]);
  return index < size;
}

// A leaf field: `assign` reads the value into the scenario as the reader does.
class LeafTarget : public ScenarioFieldTarget {
 public:
  using Assign = std::function<void(Scenario&, const FieldIndices&, const json&, const std::string&)>;
  LeafTarget(Assign assign, bool reshapes) : assign_(std::move(assign)), reshapes_(reshapes) {}
  ScenarioSetter bind(const Scenario&, FieldIndices indices, const std::vector<std::string>& tail,
                      const std::string& path) const override {
    if (!tail.empty()) return {};
    return [assign = assign_, indices = std::move(indices), path](Scenario& s, const json& v) { assign(s, indices, v, path); };
  }
  bool reshapes_robot() const override { return reshapes_; }

 private:
  Assign assign_;
  bool reshapes_;
};

template <class Assign>
std::shared_ptr<const FieldTarget> leaf(Assign assign, bool reshapes = false) {
  return std::make_shared<LeafTarget>(LeafTarget::Assign(std::move(assign)), reshapes);
}

class PerJointTarget : public ScenarioFieldTarget {
 public:
  explicit PerJointTarget(std::vector<double>& (*at)(Scenario&)) : at_(at) {}
  ScenarioSetter bind(const Scenario& base, FieldIndices, const std::vector<std::string>& tail,
                      const std::string& path) const override {
    const auto at = at_;
    if (tail.empty()) return [at, path](Scenario& s, const json& v) { at(s) = spec::per_joint(v, path, s.n()); };
    std::size_t i = 0;
    // `at` only locates the array (it takes a mutable scenario to serve the setter too).
    if (!entry_index(tail, at(const_cast<Scenario&>(base)).size(), i)) return {};
    return [at, i, path](Scenario& s, const json& v) { at(s)[i] = spec::number(v, path); };
  }

 private:
  std::vector<double>& (*at_)(Scenario&);
};

class TorqueLimitTarget : public ScenarioFieldTarget {
 public:
  ScenarioSetter bind(const Scenario& base, FieldIndices, const std::vector<std::string>& tail,
                      const std::string& path) const override {
    if (tail.empty())
      return [path](Scenario& s, const json& v) {
        // null is no draw (a choice's values are numbers, strings or booleans).
        s.actuators.torque_limit = v.is_null() ? std::vector<double>{} : read_torque_limit(v, s.robot, path);
      };
    std::size_t i = 0;
    if (!entry_index(tail, base.actuators.torque_limit.size(), i)) return {};
    return [i, path](Scenario& s, const json& v) { s.actuators.torque_limit[i] = spec::number(v, path); };
  }
};

// read_controller_gains' reading of one gain of the scenario's controller type.
class ControllerGainsTarget : public ScenarioFieldTarget {
 public:
  ScenarioSetter bind(const Scenario& base, FieldIndices, const std::vector<std::string>& tail,
                      const std::string& path) const override {
    if (tail.empty() || tail.size() > 2) return {};
    const ControllerDescription& type = controller_description(base.controller.type);
    const GainDescription* gain = type.find_gain(tail[0]);
    if (!gain) return {};
    const std::size_t k = type.gain_index(tail[0]);
    const bool per_joint = gain->kind == GainKind::per_joint;
    if (tail.size() == 1) {
      if (per_joint) return [k, path](Scenario& s, const json& v) { s.controller.gains[k] = spec::per_joint(v, path, s.n()); };
      return [k, path](Scenario& s, const json& v) { s.controller.gains[k][0] = spec::number(v, path); };
    }
    std::size_t i = 0;
    if (!per_joint || !entry_index({tail[1]}, base.controller.gains.at(k).size(), i)) return {};
    return [k, i, path](Scenario& s, const json& v) { s.controller.gains[k][i] = spec::number(v, path); };
  }
};

class ActuatedJointsTarget : public ScenarioFieldTarget {
 public:
  ScenarioSetter bind(const Scenario& base, FieldIndices, const std::vector<std::string>& tail,
                      const std::string& path) const override {
    std::size_t i = 0;
    if (!entry_index(tail, base.robot.urdf_joints.actuated.size(), i)) return {};
    return [i, path](Scenario& s, const json& v) { s.robot.urdf_joints.actuated[i] = spec::string(v, path); };
  }
  bool reshapes_robot() const override { return true; }
};

class LockedPositionsTarget : public ScenarioFieldTarget {
 public:
  ScenarioSetter bind(const Scenario&, FieldIndices, const std::vector<std::string>& tail,
                      const std::string& path) const override {
    if (tail.size() != 1) return {};
    return [name = tail[0], path](Scenario& s, const json& v) {
      s.robot.urdf_joints.locked_positions[name] = spec::number(v, path);
    };
  }
  bool reshapes_robot() const override { return true; }
};

}  // namespace

std::shared_ptr<const FieldTarget> number_at(double& (*at)(Scenario&, const FieldIndices&)) {
  return leaf([at](Scenario& s, const FieldIndices& i, const json& v, const std::string& p) { at(s, i) = spec::number(v, p); });
}

std::shared_ptr<const FieldTarget> integer_at(int& (*at)(Scenario&, const FieldIndices&)) {
  // The reader takes any int here; the field's own range is validate()'s.
  return leaf([at](Scenario& s, const FieldIndices& i, const json& v, const std::string& p) {
    at(s, i) = static_cast<int>(spec::integer(v, p, INT_MIN, INT_MAX));
  });
}

std::shared_ptr<const FieldTarget> seed_at(unsigned long long& (*at)(Scenario&, const FieldIndices&)) {
  return leaf([at](Scenario& s, const FieldIndices& i, const json& v, const std::string& p) { at(s, i) = spec::seed(v, p); });
}

std::shared_ptr<const FieldTarget> boolean_at(bool& (*at)(Scenario&, const FieldIndices&)) {
  return leaf([at](Scenario& s, const FieldIndices& i, const json& v, const std::string& p) { at(s, i) = spec::boolean(v, p); });
}

std::shared_ptr<const FieldTarget> fault_kind_at(FaultKind& (*at)(Scenario&, const FieldIndices&)) {
  return leaf([at](Scenario& s, const FieldIndices& i, const json& v, const std::string& p) {
    at(s, i) = spec::enum_value<FaultKind>(v, p, kFaultKinds);
  });
}

std::shared_ptr<const FieldTarget> per_joint_at(std::vector<double>& (*at)(Scenario&)) {
  return std::make_shared<PerJointTarget>(at);
}

std::shared_ptr<const FieldTarget> torque_limit_target() { return std::make_shared<TorqueLimitTarget>(); }
std::shared_ptr<const FieldTarget> controller_gains_target() { return std::make_shared<ControllerGainsTarget>(); }
std::shared_ptr<const FieldTarget> actuated_joints_target() { return std::make_shared<ActuatedJointsTarget>(); }
std::shared_ptr<const FieldTarget> locked_positions_target() { return std::make_shared<LockedPositionsTarget>(); }

std::shared_ptr<const FieldTarget> urdf_target() {
  return leaf([](Scenario& s, const FieldIndices&, const json& v, const std::string& p) { s.robot.urdf = spec::string(v, p); },
              true);
}

void read_robot_again(Scenario& s) {
  // read_robot's order: the document, then the joints chosen in it.
  s.robot.spatial = read_urdf(s.robot.urdf, "/robot/urdf", s.robot.urdf_joints, "/robot");
}

FieldSetter scenario_setter(const Scenario& base, const json& doc, const std::string& path) {
  check_scenario_pointer(doc, path);
  const json::json_pointer pointer(path);
  std::vector<std::string> tokens;
  for (json::json_pointer p = pointer; !p.empty(); p = p.parent_pointer()) tokens.insert(tokens.begin(), p.back());
  const DocumentFields& fields = scenario_fields();
  FieldSetter out;
  // The longest prefix of the path that is a field (array indices as "*");
  // the rest of the path is its target's to interpret.
  std::string pattern;
  FieldIndices indices;
  const ScenarioFieldTarget* target = nullptr;
  std::size_t below = 0;  // tokens[below, end) are the target's tail
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const bool index = is_index(tokens[k]);
    const std::string next = spec::join(pattern, index ? std::string_view("*") : std::string_view(tokens[k]));
    const FieldDoc* f = fields.find(next);
    if (!f) {
      if (!target) break;  // no field of the list
      out.order.push_back(index ? std::stoul(tokens[k]) : 0);
      continue;
    }
    if (target) break;  // below a field with a target: its tail
    pattern = next;
    if (index) indices.push_back(std::stoul(tokens[k]));
    out.order.push_back(index ? std::stoul(tokens[k]) : static_cast<std::size_t>(f - fields.all().data()));
    if (f->target) {
      target = dynamic_cast<const ScenarioFieldTarget*>(f->target.get());
      below = k + 1;
    }
  }
  if (target) {
    const std::vector<std::string> tail(tokens.begin() + static_cast<std::ptrdiff_t>(below), tokens.end());
    out.set = target->bind(base, std::move(indices), tail, path);
    out.reshapes_robot = target->reshapes_robot();
  }
  if (!out.set) throw SpecError(path, "no value can be drawn for this field (an object or an array: draw its entries)");
  return out;
}

}  // namespace ftclab
