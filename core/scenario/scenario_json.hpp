// Scenario <-> JSON: the one parser and validator that CLI files, HTTP bodies
// and Monte-Carlo dispersions all go through.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"

namespace ftclab {
struct ControllerDescription;  // core/controllers/registry.hpp
}

namespace ftclab {

// Parses a scenario document. Every key is optional and defaults to the source
// paper's setup; per-joint arrays must have one entry per link. Throws
// SpecError naming the JSON Pointer of an unknown key, a wrong type or length,
// a non-finite or out-of-range value.
Scenario scenario_from_json(const nlohmann::json& doc);
// The reading stage of scenario_from_json alone (shapes, types, per-joint
// lengths, the URDF): validate() is the caller's to run, once the fields it
// sets are in (core/montecarlo/sample_builder.hpp).
Scenario read_scenario(const nlohmann::json& doc);

// The normalised document: every field explicit, so that any field can be
// addressed by JSON Pointer. scenario_from_json(scenario_to_json(s)) == s.
nlohmann::json scenario_to_json(const Scenario& s);

// Range and consistency checks on a scenario built in code (scenario_from_json
// calls it). Throws SpecError with the field's JSON Pointer.
void validate(const Scenario& s);

// The gains of controller `type` for n joints from the object `gains` (absent
// gains at the type's defaults; a per-joint gain a number for every joint or
// an array of n), as a scenario's /controller/gains is read: SpecError at
// `path` for a wrong type, at `path`/<gain> for an unknown gain. The ranges are
// validate_controller_gains'.
ControllerParams read_controller_gains(const ControllerDescription& type, const nlohmann::json& gains, int n,
                                       const std::string& path);
// /actuators/torque_limit `v` (not null) for `robot`, as the reader takes it:
// a number for every actuator (within the field's range), one per actuator,
// or "urdf" (the URDF's effort limits). SpecError at `path`.
std::vector<double> read_torque_limit(const nlohmann::json& v, const RobotParams& robot, const std::string& path);
// {"gain": value, ...}: every gain of c.type (a per-joint gain as an array).
nlohmann::json controller_gains_to_json(const ControllerParams& c);
// Each gain of c within its registered range and of its size for n joints
// (what validate checks of /controller/gains); SpecError at `path`/<gain>.
void validate_controller_gains(const ControllerParams& c, int n, const std::string& path);

// Reads and parses a scenario file. Throws SpecError (path "") when the file
// cannot be read or is not JSON.
Scenario load_scenario_file(const std::string& file);
// The file's document as written, its `urdf_file` read in: not yet validated.
nlohmann::json read_scenario_document(const std::string& file);

// A valid normalised scenario document, for checking documents that differ
// from it in one field (a dispersion's support points, core/montecarlo):
// check(pointer, value) throws exactly what scenario_from_json would throw for
// the document with `pointer` set to `value` (set_by_pointer). The document is
// parsed once; a check sets the field through its typed setter
// (scenario_setters.hpp) and validates, so that a campaign of D dispersions
// on a URDF robot reads the URDF once, not 3 D times; a pointer that names no
// settable field parses the changed document.
class ScenarioProbe {
 public:
  explicit ScenarioProbe(const nlohmann::json& doc);
  void check(const std::string& pointer, const nlohmann::json& value) const;

 private:
  nlohmann::json doc_;
  Scenario parsed_;
};

// Sets the field at `pointer` of `doc` to `value`; the value is checked when
// the result is parsed. In the normalised document the pointer must exist
// (throws SpecError otherwise). In a document as written (`as_written`), where
// fields may be left to their defaults, a missing object member is added, with
// the objects above it; an array index must exist, and a name that is no field
// is refused by the parser with its path.
void set_by_pointer(nlohmann::json& doc, const std::string& pointer, const nlohmann::json& value,
                    bool as_written = false);
// What set_by_pointer checks of `pointer` in a normalised document: SpecError
// ("invalid JSON Pointer", "no such field in the scenario") when it names no field.
void check_scenario_pointer(const nlohmann::json& doc, const std::string& pointer);

}  // namespace ftclab
