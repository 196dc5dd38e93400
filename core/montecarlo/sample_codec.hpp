// A campaign sample as bytes (the server's job store, shard files, MPI
// messages): an exact binary image of a SampleOutcome (every double bit for
// bit, the error texts), so that a resumed, sharded or distributed campaign's
// summary equals an uninterrupted one-process run's.
#pragma once

#include <string>

#include "core/montecarlo/runner.hpp"

namespace ftclab {

std::string encode_sample(const SampleOutcome& s);
// The metrics a row of the current version holds, in its order.
std::vector<std::string> encoded_metric_names();
// Throws std::runtime_error for data that is not an encoded sample.
SampleOutcome decode_sample(const std::string& data);

}  // namespace ftclab
