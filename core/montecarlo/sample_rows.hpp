// Reading a row back from a campaign's samples.csv (RFC 4180 as
// results.cpp writes it): the draws of a subset or importance campaign's
// sample come from its Markov chain, so a replay takes them from the row.
#pragma once

#include <string>
#include <vector>

#include "core/montecarlo/campaign_spec.hpp"

namespace ftclab {

struct SampleRow {
  long long index = 0;
  int level = 0;
  std::vector<double> codes;  // one per dispersion (dispersion.hpp)
};

// The draws of row (sample `index`, controller `controller`) of `csv_text`,
// the samples.csv of a subset or importance campaign of `spec`. Throws
// SpecError("") when the text does not fit the spec (header, a value a
// dispersion cannot have) or has no such row.
SampleRow find_sample_row(const CampaignSpec& spec, const std::string& csv_text, long long index,
                          const std::string& controller);

}  // namespace ftclab
