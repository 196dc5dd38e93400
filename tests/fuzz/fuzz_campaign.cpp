// campaign_from_json (core/montecarlo/campaign_spec.hpp): a campaign
// document is refused with a SpecError whose path is a JSON Pointer, or its
// normalised document (campaign_to_json) is accepted and normalises to
// itself; every dispersion of an accepted campaign addresses a field of the
// normalised scenario; contender names are unique and their gains valid.
#include <cstdint>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/scenario/scenario_json.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace ftclab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json doc;
  if (!fuzz::read_document(data, size, doc)) return 0;
  CampaignSpec spec;
  try {
    spec = campaign_from_json(doc);
  } catch (const SpecError& e) {
    fuzz::check_spec_error(e);
    return 0;
  }
  FTCLAB_FUZZ_CHECK(!spec.controllers.empty(), doc.dump());
  // Contenders: unique names; an object's gains fit the scenario's robot.
  for (std::size_t k = 0; k < spec.controllers.size(); ++k) {
    const Contender& c = spec.controllers[k];
    FTCLAB_FUZZ_CHECK(spec.find_contender(c.name) == k, c.name);
    if (c.gains) {
      try {
        validate_controller_gains(*c.gains, scenario_from_json(spec.scenario).n(), "/controllers");
      } catch (const SpecError& e) {
        fuzz::contract_broken("an accepted contender's gains are refused", e.what());
      }
    }
  }
  FTCLAB_FUZZ_CHECK(spec.samples >= 1 && spec.samples <= kMaxSamples, doc.dump());
  for (const Dispersion& d : spec.dispersions) {
    bool exists = false;
    try {
      exists = fuzz::is_json_pointer(d.path) && spec.scenario.contains(nlohmann::json::json_pointer(d.path));
    } catch (const nlohmann::json::exception&) {
    }
    FTCLAB_FUZZ_CHECK(exists, d.path);
  }
  try {
    (void)scenario_from_json(spec.scenario);
  } catch (const SpecError& e) {
    fuzz::contract_broken("an accepted campaign's scenario is refused", e.what());
  }
  fuzz::check_spec_round_trip(doc, campaign_from_json, campaign_to_json);
  return 0;
}
