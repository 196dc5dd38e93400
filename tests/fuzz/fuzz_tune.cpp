// tune_from_json (optimizer/tune_spec.hpp): a tune document is refused with a
// SpecError whose path is a JSON Pointer, or its normalised document
// (tune_to_json) is accepted and normalises to itself; an accepted spec's
// parameters are gains of its controller, each inside its range.
#include <cstdint>

#include "optimizer/tune_spec.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace ftclab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json doc;
  if (!fuzz::read_document(data, size, doc)) return 0;
  TuneSpec spec;
  try {
    spec = tune_from_json(doc);
  } catch (const SpecError& e) {
    fuzz::check_spec_error(e);
    return 0;
  }
  FTCLAB_FUZZ_CHECK(spec.campaign.controllers.size() == 1 && spec.campaign.controllers[0].name == spec.controller, doc.dump());
  FTCLAB_FUZZ_CHECK(spec.search.constraints == static_cast<int>(spec.constraints.size()), doc.dump());
  for (const TuneParameter& p : spec.parameters)
    FTCLAB_FUZZ_CHECK(p.low <= p.high && p.initial >= p.low && p.initial <= p.high, doc.dump());
  fuzz::check_spec_round_trip(doc, tune_from_json, tune_to_json);
  return 0;
}
