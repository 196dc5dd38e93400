// decode_sample (core/montecarlo/sample_codec.hpp), the reader of the sample
// rows that shard files (ftclab merge) and the job store hold. Its contract,
// checked on every input:
//  - refused: a std::runtime_error, never a crash, a hang or another exception
//    (a damaged or hostile shard.bin is an error the merge reports);
//  - accepted: the sample encodes in the current layout and that encoding
//    decodes to a sample that encodes to the same bytes (a fixed point: no
//    value is lost or changed by a round trip), with every metric's bits kept.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core/montecarlo/sample_codec.hpp"
#include "core/sim/metrics.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace ftclab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  SampleOutcome s;
  try {
    s = decode_sample(bytes);
  } catch (const std::runtime_error&) {
    return 0;
  }
  const std::string once = encode_sample(s);
  const SampleOutcome again = decode_sample(once);
  FTCLAB_FUZZ_CHECK(encode_sample(again) == once, "a decoded sample does not round-trip");
  FTCLAB_FUZZ_CHECK(again.runs.size() == s.runs.size() && again.codes.size() == s.codes.size(), "counts changed");
  for (std::size_t c = 0; c < s.runs.size(); ++c)
    for (std::size_t m = 0; m < metric_names().size(); ++m) {
      const double a = metric_value(s.runs[c].metrics, m), b = metric_value(again.runs[c].metrics, m);
      FTCLAB_FUZZ_CHECK(std::memcmp(&a, &b, sizeof a) == 0, metric_names()[m]);
    }
  return 0;
}
