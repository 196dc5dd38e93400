// merge_shards (core/distributed/shard_files.hpp), what `ftclab merge` runs
// on folders it is given: the input is a shard folder's shard.json, next to
// the shard.bin of a real one-sample shard made at start-up. Its contract,
// checked on every input:
//  - refused: a SpecError (exit 2, naming the file and the JSON Pointer) or a
//    std::runtime_error (a file that cannot be read), never a crash, a hang,
//    another exception or an allocation beyond the fuzzer's limit;
//  - accepted: the merged campaign holds exactly the samples of shard.bin,
//    each in range of the campaign that its shard.json names.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/distributed/shard_files.hpp"
#include "core/montecarlo/campaign_spec.hpp"
#include "core/util/error.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace ftclab;
namespace fs = std::filesystem;

namespace {

// A shard folder made by a real run: shard 0 of 1 of a one-sample campaign.
const fs::path& shard_dir() {
  static const fs::path dir = [] {
    char name[] = "/tmp/ftclab-fuzz-shard-XXXXXX";
    if (!mkdtemp(name)) std::abort();
    const CampaignSpec spec = campaign_from_json(nlohmann::json::parse(R"({
      "scenario": {"simulation": {"duration": 0.01, "dt": 0.001}, "evaluation": {"settle_time": 0.005},
                   "faults": [{"actuator": 0, "start": 0.002, "effectiveness": 0.5}]},
      "controllers": ["ctc"], "samples": 1, "seed": 3,
      "dispersions": [{"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1}]})"));
    write_shard_outputs(name, run_campaign(spec, {}), Shard{0, 1});
    return fs::path(name);
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)shard_dir();
  std::atexit([] {
    std::error_code ignored;
    fs::remove_all(shard_dir(), ignored);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& dir = shard_dir();
  {
    std::ofstream out(dir / "shard.json", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  CampaignResult merged;
  try {
    merged = merge_shards({dir.string()});
  } catch (const SpecError&) {
    return 0;
  } catch (const std::runtime_error&) {
    return 0;
  }
  FTCLAB_FUZZ_CHECK(merged.samples.size() == 1, "an accepted merge without exactly the sample of shard.bin");
  FTCLAB_FUZZ_CHECK(merged.samples[0].index == 0 && merged.spec.samples >= 1, "the sample is not the campaign's first");
  return 0;
}
