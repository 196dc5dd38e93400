// A campaign's sample scenarios without a JSON round trip: the campaign's
// scenario is read once (a URDF robot parsed once, its model shared,
// immutable, by every sample), each dispersion's JSON Pointer is resolved once
// to a typed setter through the scenario's field list
// (core/scenario/scenario_setters.hpp), and sample i is that scenario with its
// draws set, validated once. The scenario equals what scenario_from_json gives
// for the campaign document with the draws set at their pointers, and a draw
// the scenario cannot take gives the same error at the same path.
#pragma once

#include <cstdint>
#include <exception>
#include <vector>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/scenario/scenario_setters.hpp"

namespace ftclab {

class SampleBuilder {
 public:
  // Reads spec.scenario and resolves spec.dispersions. Never throws for a bad
  // spec: a scenario or path that cannot be read is every sample's error.
  explicit SampleBuilder(const CampaignSpec& spec);

  // The sample whose draw codes are `codes` (one per dispersion) and, when the
  // spec draws one, noise seed `noise_seed`: validated (validate()), so that
  // its runs need not check it again. Throws SpecError when the draws do not
  // make a valid scenario.
  Scenario build(const double* codes, std::uint64_t noise_seed) const;

 private:
  struct Draw {
    std::size_t dispersion = 0;  // index into dispersions_
    FieldSetter field;
  };
  Scenario base_;
  std::vector<Dispersion> dispersions_;
  std::vector<Draw> draws_;  // in the order the reader meets their fields
  bool draws_noise_seed_ = false;
  std::exception_ptr error_;  // the scenario or a path could not be read
};

}  // namespace ftclab
