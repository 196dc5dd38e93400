// A campaign sample as stored in the job store: an exact binary image of a
// SampleOutcome (every double bit for bit, the error texts), so that a
// resumed campaign's summary equals an uninterrupted run's.
#pragma once

#include <string>

#include "core/montecarlo/runner.hpp"

namespace ftclab::server {

std::string encode_sample(const SampleOutcome& s);
// Throws std::runtime_error for data that is not an encoded sample.
SampleOutcome decode_sample(const std::string& data);

}  // namespace ftclab::server
