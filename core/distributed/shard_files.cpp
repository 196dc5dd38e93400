#include "core/distributed/shard_files.hpp"
#include "core/util/json_text.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/montecarlo/results.hpp"
#include "core/montecarlo/sample_codec.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/error.hpp"
#include "core/util/fnv1a.hpp"
#include "core/util/json_file.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "ftclab-shard";
// 2: samples_fnv1a64, the checksum of the samples file (version 1 is still read).
constexpr int kVersion = 2;

// The checksum of a samples file as shard.json writes it: 16 hex digits.
std::string checksum_text(const std::string& data) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(data)));
  return buf;
}

std::string shard_text(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

std::string encode_samples(const std::vector<SampleOutcome>& samples) {
  std::string out;
  for (const SampleOutcome& s : samples) {
    const std::string bytes = encode_sample(s);
    const std::uint64_t n = bytes.size();
    unsigned char len[8];
    for (int k = 0; k < 8; ++k) len[k] = static_cast<unsigned char>(n >> (8 * k));
    out.append(reinterpret_cast<const char*>(len), sizeof len);
    out += bytes;
  }
  return out;
}

std::vector<SampleOutcome> decode_samples(const std::string& data, const std::string& file) {
  std::vector<SampleOutcome> out;
  std::size_t pos = 0;
  while (pos < data.size()) {
    if (data.size() - pos < 8) throw SpecError("", "'" + file + "' is truncated");
    std::uint64_t n = 0;
    for (int k = 0; k < 8; ++k) n |= std::uint64_t(static_cast<unsigned char>(data[pos + k])) << (8 * k);
    pos += 8;
    if (n > data.size() - pos) throw SpecError("", "'" + file + "' is truncated");
    try {
      out.push_back(decode_sample(data.substr(pos, n)));
    } catch (const std::runtime_error& e) {
      throw SpecError("", "'" + file + "': " + e.what());
    }
    pos += n;
  }
  return out;
}

// One shard folder, read and checked against its own shard.json.
struct ShardFolder {
  std::string dir;
  json spec;  // normalised, without "threads"
  Shard shard;
  CampaignResult result;
};

ShardFolder read_shard(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string meta_file = (fs::path(dir) / "shard.json").string();
  const json meta = read_json_file(meta_file, "", "shard description");
  const auto bad = [&](const std::string& why) { return SpecError("", "'" + meta_file + "' " + why); };
  if (!meta.is_object() || !meta.contains("format") || meta["format"] != kFormat)
    throw bad("is not a shard description (a folder written by ftclab mc --shard)");
  ShardFolder f;
  f.dir = dir;
  try {  // typed reads: an error names the file and the JSON Pointer of the field
    const spec::Object o(meta, "", {"format", "version", "shard", "termination", "samples_planned", "samples_run",
                                    "samples_file", "samples_bytes", "samples_fnv1a64", "threads", "wall_time_s", "spec"});
    const long long version = spec::integer(o.required("version"), "/version", 1, kVersion);
    const spec::Object shard(o.required("shard"), "/shard", {"index", "count"});
    constexpr long long kMaxShards = 1LL << 40;
    f.shard.count = spec::integer(shard.required("count"), "/shard/count", 1, kMaxShards);
    f.shard.index = spec::integer(shard.required("index"), "/shard/index", 0, f.shard.count - 1);
    f.spec = o.required("spec");
    if (f.spec.is_object()) f.spec.erase("threads");  // a run fact: shards may run with different thread counts
    f.result.spec = campaign_from_json(o.required("spec"));
    f.result.samples_planned = f.result.spec.samples;
    f.result.threads = static_cast<int>(spec::integer(o.required("threads"), "/threads", 0, 1 << 20));
    f.result.wall_s = spec::number(o.required("wall_time_s"), "/wall_time_s");
    const std::string& termination = spec::string(o.required("termination"), "/termination");
    const long long samples_run = spec::integer(o.required("samples_run"), "/samples_run", 0, f.result.spec.samples);
    if (termination != to_string(Termination::completed))
      throw bad("is of a shard that did not finish (" + termination.substr(0, 40) + ", " + std::to_string(samples_run) +
                " of " + std::to_string(spec::integer(o.required("samples_planned"), "/samples_planned", 0, f.result.spec.samples)) +
                " samples): run shard " + shard_text(f.shard) + " again");
    const std::string& samples_file = spec::string(o.required("samples_file"), "/samples_file");
    if (samples_file.empty() || samples_file.find('/') != std::string::npos || samples_file == "..")
      throw SpecError("/samples_file", "must name a file in the shard's folder, got \"" + samples_file + "\"");
    const std::string bin_file = (fs::path(dir) / samples_file).string();
    const auto bytes = static_cast<std::uint64_t>(spec::integer(o.required("samples_bytes"), "/samples_bytes", 0, 1LL << 50));
    // No more than the metadata declares (a shard holds any number of samples).
    const std::string data = read_file_text(bin_file, "", "shard samples", bytes);
    if (data.size() != bytes)
      throw bad("does not match '" + bin_file + "' (" + std::to_string(data.size()) + " bytes, expected " +
                std::to_string(bytes) + ")");
    if (version >= 2) {  // version 1 shards carry no checksum
      const std::string& sum = spec::string(o.required("samples_fnv1a64"), "/samples_fnv1a64");
      if (sum != checksum_text(data))
        throw bad("does not match '" + bin_file + "': its checksum is " + checksum_text(data) + ", the description says " +
                  sum.substr(0, 40) + " (the file was changed or damaged after the shard wrote it)");
    }
    f.result.samples = decode_samples(data, bin_file);
    if (static_cast<long long>(f.result.samples.size()) != samples_run)
      throw bad("does not match the number of samples in '" + bin_file + "'");
  } catch (const SpecError& e) {
    if (e.path().empty()) throw;
    throw SpecError(e.path(), "in '" + meta_file + "': " + e.message());
  } catch (const json::exception& e) {
    throw bad(std::string("is damaged: ") + e.what());
  }
  if (f.shard.count < 1 || f.shard.index < 0 || f.shard.index >= f.shard.count) throw bad("has an invalid shard");
  // Written in index order: then every held index exactly once means the
  // count of held indices, each strictly after the last.
  const CampaignSpec& spec = f.result.spec;
  long long held = 0, last = -1;
  for (long long i = 0; i < spec.samples; ++i) held += f.shard.holds(i) ? 1 : 0;
  for (const SampleOutcome& s : f.result.samples) {
    if (s.index <= last || s.index >= spec.samples || !f.shard.holds(s.index) ||
        s.runs.size() != spec.controllers.size() || s.codes.size() != spec.dispersions.size())
      throw bad("lists sample " + std::to_string(s.index) + " out of place for shard " + shard_text(f.shard));
    last = s.index;
  }
  if (static_cast<long long>(f.result.samples.size()) != held)
    throw bad("holds " + std::to_string(f.result.samples.size()) + " samples, shard " + shard_text(f.shard) + " has " +
              std::to_string(held));
  return f;
}

// "seed: 42 here, 43 in the first shard": where two normalised specs first differ.
std::string first_difference(const json& a, const json& b) {
  const json patch = json::diff(b, a);
  if (patch.empty()) return "";
  const std::string path = patch[0].at("path").get<std::string>();
  const json::json_pointer ptr(path);
  const auto at = [&](const json& doc) { return doc.contains(ptr) ? json_text(doc.at(ptr)) : std::string("absent"); };
  return path + " is " + at(b) + " here and " + at(a) + " in the first shard";
}

}  // namespace

Shard parse_shard(const std::string& text, const std::string& option) {
  const auto fail = [&] { return SpecError("", option + " expects i/N with 0 <= i < N, got '" + text + "'"); };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw fail();
  Shard s;
  const char* b = text.data();
  const char* e = b + text.size();
  auto r1 = std::from_chars(b, b + slash, s.index);
  auto r2 = std::from_chars(b + slash + 1, e, s.count);
  if (r1.ec != std::errc() || r1.ptr != b + slash || r2.ec != std::errc() || r2.ptr != e) throw fail();
  if (s.count < 1 || s.index < 0 || s.index >= s.count) throw fail();
  return s;
}

json write_shard_outputs(const std::string& dir, const CampaignResult& result, const Shard& shard) {
  namespace fs = std::filesystem;
  const std::string data = encode_samples(result.samples);
  write_file_atomic((fs::path(dir) / "shard.bin").string(), data);
  write_samples_csv_file((fs::path(dir) / "samples.csv").string(), result);
  long long planned = 0;
  for (long long i = 0; i < result.samples_planned; ++i) planned += shard.holds(i) ? 1 : 0;
  const json meta = {{"format", kFormat},
                     {"version", kVersion},
                     {"shard", {{"index", shard.index}, {"count", shard.count}}},
                     {"termination", to_string(result.termination)},
                     {"samples_planned", planned},
                     {"samples_run", result.samples.size()},
                     {"samples_file", "shard.bin"},
                     {"samples_bytes", data.size()},
                     {"samples_fnv1a64", checksum_text(data)},
                     {"threads", result.threads},
                     {"wall_time_s", result.wall_s},
                     {"spec", campaign_to_json(result.spec)}};
  write_file_atomic((fs::path(dir) / "shard.json").string(), json_text(meta, 2) + "\n");
  return meta;
}

CampaignResult merge_shards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw SpecError("", "merge needs the shard folders");
  std::vector<ShardFolder> shards;
  std::map<long long, std::string> seen;  // shard index -> its folder
  for (const std::string& dir : dirs) {
    ShardFolder f = read_shard(dir);
    if (!shards.empty()) {
      const ShardFolder& first = shards.front();
      if (f.spec != first.spec)
        throw SpecError("", "'" + dir + "' is a shard of a different campaign than '" + first.dir +
                                "': " + first_difference(first.spec, f.spec));
      if (f.shard.count != first.shard.count)
        throw SpecError("", "'" + dir + "' is shard " + shard_text(f.shard) + " but '" + first.dir + "' is shard " +
                                shard_text(first.shard) + ": the campaign was split differently");
    }
    if (const auto it = seen.find(f.shard.index); it != seen.end())
      throw SpecError("", "shard " + shard_text(f.shard) + " is given twice: '" + it->second + "' and '" + dir + "'");
    seen[f.shard.index] = dir;
    shards.push_back(std::move(f));
  }
  const long long count = shards.front().shard.count;
  for (long long i = 0; i < count; ++i)
    if (!seen.count(i)) throw SpecError("", "shard " + std::to_string(i) + "/" + std::to_string(count) + " is missing");

  CampaignResult merged;
  merged.spec = shards.front().result.spec;
  merged.samples_planned = merged.spec.samples;
  merged.processes = static_cast<int>(count);
  std::vector<SampleOutcome> by_index(static_cast<std::size_t>(merged.spec.samples));
  for (ShardFolder& f : shards) {
    merged.wall_s = std::max(merged.wall_s, f.result.wall_s);
    merged.threads = std::max(merged.threads, f.result.threads);
    for (SampleOutcome& s : f.result.samples) by_index[s.index] = std::move(s);
  }
  // Each shard holds its own indices only, all of them: together every index once.
  const long long end = early_stop_end(merged.spec, by_index);
  by_index.resize(static_cast<std::size_t>(end));
  merged.samples = std::move(by_index);
  merged.termination = end < merged.spec.samples ? Termination::stopped_early : Termination::completed;
  return merged;
}

std::vector<SampleOutcome> read_shard_samples(const std::string& dir) { return read_shard(dir).result.samples; }

}  // namespace ftclab
