#include "core/montecarlo/sample_codec.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace ftclab {
namespace {

// Version 2 layout (host byte order, little-endian on the supported targets):
//   u32 version, i64 index, u64 noise_seed, u32 D, f64 codes[D], u32 C, then
//   per run: 11 f64 metrics, u8 diverged, u8 success, u32 E, E times (u32
//   length, name bytes, f64 estimate), u32 length, error bytes.
constexpr std::uint32_t kVersion = 2;

// A new Metrics field must be added here (and the version bumped): the size
// check fails the build when the struct changes.
static_assert(sizeof(Metrics) == 13 * sizeof(double) + sizeof(std::vector<Estimate>),
              "Metrics changed: update sample_codec.cpp");

constexpr int kDoubles = 11;
void doubles_of(const Metrics& m, double* d) {
  const double v[kDoubles] = {m.max_error_after_settle, m.rms_error_after_settle, m.final_error, m.iae, m.itae,
                              m.max_torque, m.control_energy, m.torque_variation, m.base_angle_max,
                              m.base_angle_final, m.diverged_at};
  std::memcpy(d, v, sizeof v);
}
void set_doubles(Metrics& m, const double* d) {
  double* p[kDoubles] = {&m.max_error_after_settle, &m.rms_error_after_settle, &m.final_error, &m.iae, &m.itae,
                         &m.max_torque, &m.control_energy, &m.torque_variation, &m.base_angle_max,
                         &m.base_angle_final, &m.diverged_at};
  for (int k = 0; k < kDoubles; ++k) *p[k] = d[k];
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

std::string encode_sample(const SampleOutcome& s) {
  std::string out;
  out.reserve(32 + s.codes.size() * 8 + s.runs.size() * (kDoubles * 8 + 8));
  put(out, kVersion);
  put(out, static_cast<std::int64_t>(s.index));
  put(out, static_cast<std::uint64_t>(s.noise_seed));
  put(out, static_cast<std::uint32_t>(s.codes.size()));
  for (double c : s.codes) put(out, c);
  put(out, static_cast<std::uint32_t>(s.runs.size()));
  for (const RunRecord& r : s.runs) {
    double d[kDoubles];
    doubles_of(r.metrics, d);
    for (double v : d) put(out, v);
    put(out, static_cast<std::uint8_t>(r.metrics.diverged));
    put(out, static_cast<std::uint8_t>(r.metrics.success));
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
  if (in.get<std::uint32_t>() != kVersion) throw std::runtime_error("encoded sample has an unknown version");
  SampleOutcome s;
  s.index = in.get<std::int64_t>();
  s.noise_seed = in.get<std::uint64_t>();
  const auto nd = in.get<std::uint32_t>();
  if (nd > data.size() / 8) throw std::runtime_error("encoded sample is truncated");
  s.codes.resize(nd);
  for (double& c : s.codes) c = in.get<double>();
  const auto nc = in.get<std::uint32_t>();
  if (nc > data.size() / (kDoubles * 8)) throw std::runtime_error("encoded sample is truncated");
  s.runs.resize(nc);
  for (RunRecord& r : s.runs) {
    double d[kDoubles];
    for (double& v : d) v = in.get<double>();
    set_doubles(r.metrics, d);
    r.metrics.diverged = in.get<std::uint8_t>() != 0;
    r.metrics.success = in.get<std::uint8_t>() != 0;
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

}  // namespace ftclab
