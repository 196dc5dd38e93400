// scenario_from_json (core/scenario/scenario_json.hpp) on documents read by
// parse_json_text. Its contract: a document is either refused with a
// SpecError whose path is a JSON Pointer, or gives a scenario that validates
// and whose normalised document (scenario_to_json) parses to the same
// scenario (the same normalised document again).
#include <cstdint>

#include "core/scenario/scenario_json.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace ftclab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json doc;
  if (!fuzz::read_document(data, size, doc)) return 0;
  Scenario scenario;
  try {
    scenario = scenario_from_json(doc);
  } catch (const SpecError& e) {
    fuzz::check_spec_error(e);
    return 0;
  }
  try {
    validate(scenario);
  } catch (const SpecError& e) {
    fuzz::contract_broken("an accepted scenario does not validate", e.what());
  }
  fuzz::check_spec_round_trip(doc, scenario_from_json, scenario_to_json);
  return 0;
}
