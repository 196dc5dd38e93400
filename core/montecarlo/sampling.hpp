// Samplers: sample i's point in the open unit cube (0, 1)^D, one coordinate per
// dispersion, as a pure function of (seed, i, d) (and, for lhs, the number of
// samples, which fixes the strata). Thread-safe after construction, so any
// sample can be drawn alone, in any order, on any thread.
//
//   random: u = random_uniform(seed, stream of d, i) (counter-based).
//   lhs:    u = (pi_d(i) + v) / N, pi_d a permutation of 0..N-1 (Fisher-Yates
//           on the stream of (seed, d)), v uniform: one point per stratum
//           [k/N, (k+1)/N) in every dimension.
//   sobol:  point i of the Sobol sequence (Joe-Kuo direction numbers, from
//           Boost.Random) counted from the origin, Owen-scrambled per dimension
//           (Burley's hash-based nested uniform scramble of the leading 32
//           bits, seeded from (seed, d)); the bits below those 32 are uniform
//           random. The scramble keeps the first 2^m points a (t, m, D)-net.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/montecarlo/campaign_spec.hpp"

namespace ftclab {

class Sampler {
 public:
  // samples: N >= 1; dimensions: D >= 0 (sobol: at most 3667).
  // Throws std::invalid_argument when out of range.
  Sampler(SamplerKind kind, std::uint64_t seed, long long samples, int dimensions);
  ~Sampler();
  Sampler(Sampler&&) noexcept;
  Sampler& operator=(Sampler&&) noexcept;

  // Writes u[0..D) in (0, 1) for sample i, 0 <= i < N.
  void point(long long i, double* u) const;

  SamplerKind kind() const { return kind_; }
  long long samples() const { return samples_; }
  int dimensions() const { return dims_; }

 private:
  struct SobolEngine;
  SamplerKind kind_;
  std::uint64_t seed_;
  long long samples_;
  int dims_;
  std::vector<std::uint32_t> lhs_stratum_;    // lhs: D x N, stratum of sample i in dimension d at d*N + i
  std::vector<std::uint32_t> sobol_scramble_;  // sobol: per-dimension scramble seed
  std::unique_ptr<SobolEngine> sobol_;
};

// The unscrambled Sobol sequence counted from the origin: coordinate d of
// point `index` (index 0 is the origin), exact multiples of 2^-64.
double sobol_coordinate(long long index, int d);

// Burley's nested uniform scramble of a 32-bit fraction (bit 31 the first
// binary digit): digit k of the result depends on digits 0..k of x only.
std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed);

// The sampler a campaign draws from: spec.samples points of one coordinate
// per dispersion; for a sobol sensitivity, base_samples points of twice that
// (point k: row k of A, then row k of B).
Sampler campaign_sampler(const CampaignSpec& spec);

// A sobol design's sample i: block i % (D + 2) of base row i / (D + 2), D the
// varying dispersions (blocks as in sobol.hpp: A, B, then A_B^(m) for the
// m-th varying dispersion), so that every base row's blocks are neighbours.
struct SobolDesignRow {
  long long base_row = 0;
  int block = 0;
};
SobolDesignRow sobol_design_row(const CampaignSpec& spec, long long i);
// The indices in spec.dispersions of the varying dispersions (the design's columns).
std::vector<int> sobol_columns(const CampaignSpec& spec);
// "A", "B", or "AB" and the dispersion's index in /dispersions ("AB3").
std::string sobol_block_name(const CampaignSpec& spec, int block);

// The draw codes (see dispersion.hpp) of sample i, one per dispersion;
// `sampler` is campaign_sampler(spec).
void draw_sample(const CampaignSpec& spec, const Sampler& sampler, long long i, double* codes);

// Sample i's /simulation/seed when the campaign draws one (53 bits, so that
// JSON readers with doubles read it exactly).
std::uint64_t sample_noise_seed(std::uint64_t campaign_seed, long long i);

}  // namespace ftclab
