// Typed setters on a parsed Scenario: a field addressed by JSON Pointer set to
// a JSON value exactly as scenario_from_json reads that field of a document
// (the same type checks, the same error paths), without reading the document
// again. A Monte-Carlo sample is its campaign's scenario, parsed once, with
// each draw set through one of these (core/montecarlo/sample_builder.hpp).
// The setters hang on the scenario's field list (scenario_fields.cpp), so a
// new field is dispersible once its entry names its target. Ranges and rules
// between fields stay validate()'s.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "core/util/document_fields.hpp"

namespace ftclab {

// Sets one field of a scenario to a value (SpecError at the field's path when
// the reader would refuse the value there).
using ScenarioSetter = std::function<void(Scenario&, const nlohmann::json& value)>;

struct FieldSetter {
  ScenarioSetter set;
  // A field the URDF robot is read from (urdf, actuated_joints,
  // locked_positions): after it is set, read_robot_again before anything
  // else reads the robot.
  bool reshapes_robot = false;
  // Where the reader meets the field: the field list's position of each named
  // token, the index of each array index (faults/1/actuator after
  // faults/0/start). Setters applied in this order fail first where the
  // reader would.
  std::vector<std::size_t> order;
};

// The setter of the field at `path`, a JSON Pointer into `doc`, the document
// `base` was read from (its normalised form, scenario_to_json). SpecError at
// `path`: "no such field in the scenario" when `doc` has no such field (as
// set_by_pointer), or when the field is an object or array no value can be
// drawn for.
FieldSetter scenario_setter(const Scenario& base, const nlohmann::json& doc, const std::string& path);

// s.robot.spatial read again from s.robot.urdf and s.robot.urdf_joints, as
// the reader reads a URDF robot (SpecError at /robot/urdf or /robot/...).
void read_robot_again(Scenario& s);

// ------------------------------------------------- targets of the field list
// scenario_fields.cpp attaches one of these to each field a value can be set
// at. `at` gives the field in s for the array indices on its path ({3} for
// /faults/3/start; empty when there are none).
using FieldIndices = std::vector<std::size_t>;

class ScenarioFieldTarget : public FieldTarget {
 public:
  // The setter for `path`, whose field is this one: `indices` as above, `tail`
  // the tokens below the field (an entry's index, a gain's name, a joint's
  // name); an empty function when nothing can be set at that tail.
  virtual ScenarioSetter bind(const Scenario& base, FieldIndices indices, const std::vector<std::string>& tail,
                              const std::string& path) const = 0;
  virtual bool reshapes_robot() const { return false; }
};

std::shared_ptr<const FieldTarget> number_at(double& (*at)(Scenario&, const FieldIndices&));
std::shared_ptr<const FieldTarget> integer_at(int& (*at)(Scenario&, const FieldIndices&));
std::shared_ptr<const FieldTarget> seed_at(unsigned long long& (*at)(Scenario&, const FieldIndices&));
std::shared_ptr<const FieldTarget> boolean_at(bool& (*at)(Scenario&, const FieldIndices&));
std::shared_ptr<const FieldTarget> fault_kind_at(FaultKind& (*at)(Scenario&, const FieldIndices&));
// A per-joint array: the whole array (a value of n numbers) or one entry (.../i).
std::shared_ptr<const FieldTarget> per_joint_at(std::vector<double>& (*at)(Scenario&));
// /actuators/torque_limit: the whole (read_torque_limit) or one entry.
std::shared_ptr<const FieldTarget> torque_limit_target();
// /controller/gains: a gain of the scenario's controller type (.../kp), or
// one joint's value of a per-joint gain (.../kp/1).
std::shared_ptr<const FieldTarget> controller_gains_target();
// The URDF robot's fields: its document, an actuated joint's name
// (.../actuated_joints/i), a locked joint's position (.../locked_positions/NAME).
std::shared_ptr<const FieldTarget> urdf_target();
std::shared_ptr<const FieldTarget> actuated_joints_target();
std::shared_ptr<const FieldTarget> locked_positions_target();

}  // namespace ftclab
