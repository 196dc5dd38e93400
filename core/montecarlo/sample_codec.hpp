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

// A subset or importance row (the job store's rows of such a campaign): u32
// tag, i32 level, f64 response, then the row as an encoded sample of one run
// (its index and codes), every bit kept so that a resumed estimate is exact.
std::string encode_reliability_row(const ReliabilityRow& row);
// Throws std::runtime_error for data that is not an encoded row.
ReliabilityRow decode_reliability_row(const std::string& data);

}  // namespace ftclab
