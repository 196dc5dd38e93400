#include "core/montecarlo/sampling.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <boost/random/sobol.hpp>

#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/sobol.hpp"
#include "core/util/random.hpp"

namespace ftclab {
namespace {

// Stream tags: the high 32 bits name the use, the low bits the dimension.
constexpr std::uint64_t stream(std::uint64_t tag, std::uint64_t d) { return (tag << 32) | d; }
constexpr std::uint64_t kRandomTag = 1, kLhsPermutationTag = 2, kLhsJitterTag = 3, kSobolScrambleTag = 4,
                        kSobolLowBitsTag = 5, kNoiseSeedTag = 6;

constexpr double kBelowOne = 1.0 - 0x1p-53;  // largest double below 1

std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

}  // namespace

struct Sampler::SobolEngine {
  explicit SobolEngine(int dims) : engine(static_cast<std::size_t>(dims)) {}
  boost::random::sobol engine;
};

std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  // Laine-Karras style permutation on the bit-reversed value (Burley 2020,
  // "Practical Hash-based Owen Scrambling"): adding and multiplying by even
  // constants only carries information from low to high bits.
  x = reverse_bits(x);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverse_bits(x);
}

double sobol_coordinate(long long index, int d) {
  if (index < 0 || d < 0 || d >= static_cast<int>(boost::random::default_sobol_table::max_dimension))
    throw std::invalid_argument("sobol_coordinate: index or dimension out of range");
  if (index == 0) return 0.0;
  boost::random::sobol engine(static_cast<std::size_t>(d) + 1);
  engine.seed(static_cast<std::uint64_t>(index - 1));  // Boost's sequence starts after the origin
  std::uint64_t x = 0;
  for (int k = 0; k <= d; ++k) x = engine();
  return static_cast<double>(x) * 0x1p-64;
}

Sampler::Sampler(SamplerKind kind, std::uint64_t seed, long long samples, int dimensions)
    : kind_(kind), seed_(seed), samples_(samples), dims_(dimensions) {
  if (samples < 1 || samples > kMaxSamples) throw std::invalid_argument("Sampler: samples out of range");
  if (dimensions < 0) throw std::invalid_argument("Sampler: negative dimension");
  if (kind == SamplerKind::lhs) {
    // Fisher-Yates with counter-based draws: permutation d depends on (seed, d, N) only.
    const auto n = static_cast<std::size_t>(samples);
    lhs_stratum_.resize(n * static_cast<std::size_t>(dimensions));
    for (int d = 0; d < dimensions; ++d) {
      std::uint32_t* perm = lhs_stratum_.data() + static_cast<std::size_t>(d) * n;
      for (std::size_t k = 0; k < n; ++k) perm[k] = static_cast<std::uint32_t>(k);
      for (std::size_t k = n - 1; k > 0; --k) {
        const double u = random_uniform(seed, stream(kLhsPermutationTag, d), k);
        const auto j = std::min(k, static_cast<std::size_t>(u * static_cast<double>(k + 1)));
        std::swap(perm[k], perm[j]);
      }
    }
  } else if (kind == SamplerKind::sobol && dimensions > 0) {
    if (dimensions > static_cast<int>(boost::random::default_sobol_table::max_dimension))
      throw std::invalid_argument("Sampler: sobol supports at most " +
                                  std::to_string(boost::random::default_sobol_table::max_dimension) + " dimensions");
    sobol_ = std::make_unique<SobolEngine>(dimensions);
    sobol_scramble_.resize(dimensions);
    for (int d = 0; d < dimensions; ++d)
      sobol_scramble_[d] = static_cast<std::uint32_t>(random_bits(seed, stream(kSobolScrambleTag, d), 0) >> 32);
  }
}

Sampler::~Sampler() = default;
Sampler::Sampler(Sampler&&) noexcept = default;
Sampler& Sampler::operator=(Sampler&&) noexcept = default;

void Sampler::point(long long i, double* u) const {
  if (i < 0 || i >= samples_) throw std::out_of_range("Sampler::point: sample " + std::to_string(i) + " out of range");
  const auto counter = static_cast<std::uint64_t>(i);
  switch (kind_) {
    case SamplerKind::random:
      for (int d = 0; d < dims_; ++d) u[d] = random_uniform(seed_, stream(kRandomTag, d), counter);
      break;
    case SamplerKind::lhs: {
      const auto n = static_cast<std::size_t>(samples_);
      for (int d = 0; d < dims_; ++d) {
        const double stratum = lhs_stratum_[static_cast<std::size_t>(d) * n + static_cast<std::size_t>(i)];
        const double v = random_uniform(seed_, stream(kLhsJitterTag, d), counter);
        u[d] = std::min((stratum + v) / static_cast<double>(samples_), kBelowOne);
      }
      break;
    }
    case SamplerKind::sobol: {
      if (dims_ == 0) break;
      boost::random::sobol engine = sobol_->engine;  // a private copy: seeding mutates it
      if (i > 0) engine.seed(static_cast<std::uint64_t>(i - 1));
      for (int d = 0; d < dims_; ++d) {
        const std::uint64_t x = i > 0 ? engine() : 0;
        const std::uint32_t lead = owen_scramble(static_cast<std::uint32_t>(x >> 32), sobol_scramble_[d]);
        const double low = random_uniform(seed_, stream(kSobolLowBitsTag, d), counter);
        u[d] = std::min((static_cast<double>(lead) + low) * 0x1p-32, kBelowOne);
      }
      break;
    }
  }
}

Sampler campaign_sampler(const CampaignSpec& spec) {
  const int dims = static_cast<int>(spec.dispersions.size());
  if (spec.sensitivity.sobol()) return Sampler(spec.sampler, spec.seed, spec.sensitivity.base_samples, 2 * dims);
  return Sampler(spec.sampler, spec.seed, spec.samples, dims);
}

std::vector<int> sobol_columns(const CampaignSpec& spec) {
  std::vector<int> columns;
  for (std::size_t d = 0; d < spec.dispersions.size(); ++d)
    if (is_random(spec.dispersions[d])) columns.push_back(static_cast<int>(d));
  return columns;
}

SobolDesignRow sobol_design_row(const CampaignSpec& spec, long long i) {
  const long long blocks = sobol_blocks(static_cast<int>(sobol_columns(spec).size()));
  return {i / blocks, static_cast<int>(i % blocks)};
}

std::string sobol_block_name(const CampaignSpec& spec, int block) {
  if (block == kSobolBlockA) return "A";
  if (block == kSobolBlockB) return "B";
  return "AB" + std::to_string(sobol_columns(spec).at(static_cast<std::size_t>(block - 2)));
}

void draw_sample(const CampaignSpec& spec, const Sampler& sampler, long long i, double* codes) {
  const auto dims = spec.dispersions.size();
  std::vector<double> u(dims);
  if (spec.sensitivity.sobol()) {
    const SobolDesignRow row = sobol_design_row(spec, i);
    std::vector<double> ab(2 * dims);
    sampler.point(row.base_row, ab.data());
    saltelli_point(ab.data(), ab.data() + dims, static_cast<int>(dims), row.block, sobol_columns(spec), u.data());
  } else {
    sampler.point(i, u.data());
  }
  for (std::size_t d = 0; d < dims; ++d) codes[d] = draw_code(spec.dispersions[d], u[d]);
}

std::uint64_t sample_noise_seed(std::uint64_t campaign_seed, long long i) {
  return random_bits(campaign_seed, stream(kNoiseSeedTag, 0), static_cast<std::uint64_t>(i)) >> 11;
}

}  // namespace ftclab
