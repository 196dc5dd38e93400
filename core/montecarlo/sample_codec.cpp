#include "core/montecarlo/sample_codec.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace ftclab {
namespace {

// Version 3 layout (host byte order, little-endian on the supported targets):
//   u32 version, i64 index, u64 noise_seed, u32 D, f64 codes[D], u32 C, then
//   per run: the metrics of kVersion3Metrics in that order (f64, or u8 for a
//   boolean), u32 E, E times (u32 length, name bytes, f64 estimate), u32
//   length, error bytes. Version 2 (before the limit ratios) is still read: a
//   store written by an older server keeps its finished work.
constexpr std::uint32_t kVersion = 3;

// Frozen: a new metric makes a version 4 with its own list (the test
// SampleCodec.TheLayoutListsEveryMetric fails until it does).
constexpr const char* kVersion3Metrics[] = {
    "max_error_after_settle", "rms_error_after_settle", "final_error", "iae", "itae", "max_torque",
    "control_energy", "torque_variation", "base_angle_max", "base_angle_final", "max_velocity_ratio",
    "max_velocity_ratio_joint", "max_effort_ratio", "max_effort_ratio_joint", "diverged", "diverged_at", "success"};

// Version 2: 11 f64 metrics in this order, then u8 diverged, u8 success.
constexpr const char* kVersion2Doubles[] = {
    "max_error_after_settle", "rms_error_after_settle", "final_error", "iae", "itae", "max_torque",
    "control_energy", "torque_variation", "base_angle_max", "base_angle_final", "diverged_at"};

// A layout's metric names as indices into metric_names(), looked up once.
template <std::size_t N>
std::vector<std::size_t> indices_of(const char* const (&names)[N]) {
  const auto& all = metric_names();
  std::vector<std::size_t> out;
  for (const char* name : names) {
    const auto it = std::find(all.begin(), all.end(), name);
    if (it == all.end()) throw std::logic_error("sample_codec: no metric " + std::string(name));
    out.push_back(static_cast<std::size_t>(it - all.begin()));
  }
  return out;
}
const std::vector<std::size_t>& version2_doubles() {
  static const std::vector<std::size_t> v = indices_of(kVersion2Doubles);
  return v;
}
const std::vector<std::size_t>& version3_metrics() {
  static const std::vector<std::size_t> v = indices_of(kVersion3Metrics);
  return v;
}

// The smallest encoding of one run of a version: its metrics, no estimate
// (u32 count), no error (u32 length).
std::size_t min_run_bytes(std::uint32_t version) {
  if (version == 2) return version2_doubles().size() * 8 + 2 + 8;
  std::size_t bytes = 8;
  for (std::size_t k : version3_metrics()) bytes += is_boolean_metric(k) ? 1 : 8;
  return bytes;
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, s_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string bytes(std::size_t n) {
    need(n);
    std::string v = s_.substr(pos_, n);
    pos_ += n;
    return v;
  }
  bool at_end() const { return pos_ == s_.size(); }

 private:
  void need(std::size_t n) const {
    if (s_.size() - pos_ < n) throw std::runtime_error("encoded sample is truncated");
  }
  const std::string& s_;
  std::size_t pos_ = 0;
};

}  // namespace

std::vector<std::string> encoded_metric_names() { return {std::begin(kVersion3Metrics), std::end(kVersion3Metrics)}; }

std::string encode_sample(const SampleOutcome& s) {
  std::string out;
  out.reserve(32 + s.codes.size() * 8 + s.runs.size() * (min_run_bytes(kVersion) + 8));
  put(out, kVersion);
  put(out, static_cast<std::int64_t>(s.index));
  put(out, static_cast<std::uint64_t>(s.noise_seed));
  put(out, static_cast<std::uint32_t>(s.codes.size()));
  for (double c : s.codes) put(out, c);
  put(out, static_cast<std::uint32_t>(s.runs.size()));
  for (const RunRecord& r : s.runs) {
    for (std::size_t k : version3_metrics()) {
      const double v = metric_value(r.metrics, k);
      if (is_boolean_metric(k)) put(out, static_cast<std::uint8_t>(v != 0.0));
      else put(out, v);
    }
    put(out, static_cast<std::uint32_t>(r.metrics.estimates.size()));
    for (const Estimate& e : r.metrics.estimates) {
      put(out, static_cast<std::uint32_t>(e.metric.size()));
      out += e.metric;
      put(out, e.value);
    }
    put(out, static_cast<std::uint32_t>(r.error.size()));
    out += r.error;
  }
  return out;
}

SampleOutcome decode_sample(const std::string& data) {
  Reader in(data);
  const auto version = in.get<std::uint32_t>();
  if (version != kVersion && version != 2) throw std::runtime_error("encoded sample has an unknown version");
  SampleOutcome s;
  s.index = in.get<std::int64_t>();
  s.noise_seed = in.get<std::uint64_t>();
  const auto nd = in.get<std::uint32_t>();
  if (nd > data.size() / 8) throw std::runtime_error("encoded sample is truncated");
  s.codes.resize(nd);
  for (double& c : s.codes) c = in.get<double>();
  const auto nc = in.get<std::uint32_t>();
  if (nc > data.size() / min_run_bytes(version)) throw std::runtime_error("encoded sample is truncated");
  s.runs.resize(nc);
  for (RunRecord& r : s.runs) {
    if (version == 2) {
      for (std::size_t k : version2_doubles()) set_metric_value(r.metrics, k, in.get<double>());
      r.metrics.diverged = in.get<std::uint8_t>() != 0;
      r.metrics.success = in.get<std::uint8_t>() != 0;
    } else {
      for (std::size_t k : version3_metrics())
        set_metric_value(r.metrics, k, is_boolean_metric(k) ? in.get<std::uint8_t>() : in.get<double>());
    }
    const auto ne = in.get<std::uint32_t>();
    if (ne > data.size() / 12) throw std::runtime_error("encoded sample is truncated");
    r.metrics.estimates.resize(ne);
    for (Estimate& e : r.metrics.estimates) {
      e.metric = in.bytes(in.get<std::uint32_t>());
      e.value = in.get<double>();
    }
    r.error = in.bytes(in.get<std::uint32_t>());
  }
  if (!in.at_end()) throw std::runtime_error("encoded sample has trailing bytes");
  return s;
}

namespace {
constexpr std::uint32_t kReliabilityRowTag = 0x31524C52;  // "RLR1"
}  // namespace

std::string encode_reliability_row(const ReliabilityRow& row) {
  std::string out;
  put(out, kReliabilityRowTag);
  put(out, static_cast<std::int32_t>(row.level));
  put(out, row.response);
  SampleOutcome s;
  s.index = row.index;
  s.codes = row.codes;
  s.runs = {row.run};
  return out + encode_sample(s);
}

ReliabilityRow decode_reliability_row(const std::string& data) {
  Reader in(data);
  if (in.get<std::uint32_t>() != kReliabilityRowTag) throw std::runtime_error("encoded row is not an estimator's row");
  ReliabilityRow row;
  row.level = in.get<std::int32_t>();
  row.response = in.get<double>();
  constexpr std::size_t head = sizeof(std::uint32_t) + sizeof(std::int32_t) + sizeof(double);
  SampleOutcome s = decode_sample(data.substr(head));
  if (s.runs.size() != 1) throw std::runtime_error("encoded row does not hold one run");
  row.index = s.index;
  row.codes = std::move(s.codes);
  row.run = std::move(s.runs[0]);
  return row;
}

}  // namespace ftclab
