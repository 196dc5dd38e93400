// falsify_from_json (optimizer/falsify_spec.hpp): a falsify document is
// refused with a SpecError whose path is a JSON Pointer, or its normalised
// document (falsify_to_json) is accepted and normalises to itself; every box
// dimension of an accepted spec addresses a number of the normalised
// scenario, with low <= high.
#include <cstdint>

#include "optimizer/falsify_spec.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace ftclab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json doc;
  if (!fuzz::read_document(data, size, doc)) return 0;
  FalsifySpec spec;
  try {
    spec = falsify_from_json(doc);
  } catch (const SpecError& e) {
    fuzz::check_spec_error(e);
    return 0;
  }
  FTCLAB_FUZZ_CHECK(!spec.box.empty(), doc.dump());
  for (const BoxDimension& b : spec.box) {
    bool number = false;
    try {
      number = fuzz::is_json_pointer(b.path) && spec.scenario.contains(nlohmann::json::json_pointer(b.path)) &&
               spec.scenario.at(nlohmann::json::json_pointer(b.path)).is_number();
    } catch (const nlohmann::json::exception&) {
    }
    FTCLAB_FUZZ_CHECK(number, b.path);
    FTCLAB_FUZZ_CHECK(b.low <= b.high, b.path);
  }
  fuzz::check_spec_round_trip(doc, falsify_from_json, falsify_to_json);
  return 0;
}
