// Campaigns split into shards for batch schedulers (a Slurm job array, say):
// `ftclab mc SPEC --shard i/N --out DIR_i` runs shard i and writes its
// outputs; `ftclab merge DIR_1 ... DIR_N --out DIR` checks that the shards
// belong together and writes samples.csv and summary.json equal to a
// one-process run of the spec (timing fields aside).
//
// A shard folder holds shard.bin (its samples, exact bytes: sample_codec.hpp,
// each preceded by its length as a little-endian u64), samples.csv (its rows,
// for reading) and shard.json (the normalised spec, the shard, the run facts,
// the size of shard.bin), written last: its presence means the rest is whole.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/montecarlo/runner.hpp"

namespace ftclab {

// Parses "i/N" (0 <= i < N). Throws SpecError naming `option`.
Shard parse_shard(const std::string& text, const std::string& option = "--shard");

// Writes the shard's outputs into `dir`; returns the shard.json document.
nlohmann::json write_shard_outputs(const std::string& dir, const CampaignResult& result, const Shard& shard);

// Reads and checks the shard folders (one per shard, any order) and returns
// the campaign they make up: every sample in index order, cut where the
// spec's early-stop rule stops a one-process run; wall_s is the longest
// shard's and threads the largest. Throws SpecError when a folder is not a
// shard, the shards are of different campaigns (spec or seed), a shard is
// missing, given twice or did not finish, or a file does not match its
// shard.json.
CampaignResult merge_shards(const std::vector<std::string>& dirs);

// The samples of one finished shard folder (checked as merge_shards checks it).
std::vector<SampleOutcome> read_shard_samples(const std::string& dir);

}  // namespace ftclab
