// Samplers and distributions, each by its defining property: uniform
// moments and independence (random), one point per stratum (lhs), the known
// first points and the net property after scrambling (sobol), and the
// moments of each distribution against closed forms.
#include "core/montecarlo/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "core/montecarlo/dispersion.hpp"

namespace ftclab {
namespace {

std::vector<std::vector<double>> points(SamplerKind kind, long long n, int dims, std::uint64_t seed = 11) {
  const Sampler s(kind, seed, n, dims);
  std::vector<std::vector<double>> p(n, std::vector<double>(dims));
  for (long long i = 0; i < n; ++i) s.point(i, p[i].data());
  return p;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}
double variance(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / (v.size() - 1);
}

std::vector<double> draws(const Dispersion& d, int n, SamplerKind kind = SamplerKind::random) {
  const Sampler s(kind, 5, n, 1);
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) {
    double u;
    s.point(i, &u);
    out[i] = draw_code(d, u);
  }
  return out;
}

TEST(RandomSampler, UniformMomentsAndIndependentDimensions) {
  constexpr int kN = 20000;
  const auto p = points(SamplerKind::random, kN, 3);
  std::vector<std::vector<double>> dim(3, std::vector<double>(kN));
  for (int i = 0; i < kN; ++i)
    for (int d = 0; d < 3; ++d) {
      ASSERT_GT(p[i][d], 0.0);
      ASSERT_LT(p[i][d], 1.0);
      dim[d][i] = p[i][d];
    }
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(mean(dim[d]), 0.5, 4 * std::sqrt(1.0 / 12 / kN)) << d;
    EXPECT_NEAR(variance(dim[d]), 1.0 / 12, 0.003) << d;
    int below = 0;  // a coarse histogram: each tenth holds ~10%
    for (int k = 0; k < 10; ++k) {
      below = static_cast<int>(std::count_if(dim[d].begin(), dim[d].end(),
                                             [k](double u) { return u >= k / 10.0 && u < (k + 1) / 10.0; }));
      EXPECT_NEAR(below / static_cast<double>(kN), 0.1, 0.01) << "dimension " << d << " tenth " << k;
    }
  }
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      double c = 0;
      for (int i = 0; i < kN; ++i) c += (dim[a][i] - 0.5) * (dim[b][i] - 0.5);
      EXPECT_NEAR(c / kN * 12, 0.0, 0.03) << a << "," << b;  // correlation
    }
}

TEST(RandomSampler, PointDependsOnlyOnSeedIndexAndDimension) {
  const Sampler a(SamplerKind::random, 3, 100, 4), b(SamplerKind::random, 3, 5000, 6), c(SamplerKind::random, 4, 100, 4);
  double ua[4], ub[6], uc[4];
  for (long long i = 99; i >= 0; --i) {  // any order
    a.point(i, ua);
    b.point(i, ub);
    c.point(i, uc);
    for (int d = 0; d < 4; ++d) {
      EXPECT_EQ(ua[d], ub[d]);  // neither the sample count nor extra dimensions change it
      EXPECT_NE(ua[d], uc[d]);  // the seed does
    }
  }
  EXPECT_THROW(a.point(100, ua), std::out_of_range);
  EXPECT_THROW(a.point(-1, ua), std::out_of_range);
}

TEST(LatinHypercube, OnePointPerStratumInEveryDimension) {
  for (long long n : {1LL, 7LL, 50LL, 256LL}) {
    const auto p = points(SamplerKind::lhs, n, 4);
    for (int d = 0; d < 4; ++d) {
      std::vector<int> hits(n, 0);
      for (long long i = 0; i < n; ++i) {
        ASSERT_GT(p[i][d], 0.0);
        ASSERT_LT(p[i][d], 1.0);
        ++hits[static_cast<std::size_t>(std::floor(p[i][d] * n))];
      }
      EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << "n " << n << " d " << d;
    }
  }
  // The strata orders differ between dimensions and seeds.
  const auto p = points(SamplerKind::lhs, 64, 2), q = points(SamplerKind::lhs, 64, 2, 12);
  int same_dims = 0, same_seeds = 0;
  for (int i = 0; i < 64; ++i) {
    same_dims += std::floor(p[i][0] * 64) == std::floor(p[i][1] * 64);
    same_seeds += std::floor(p[i][0] * 64) == std::floor(q[i][0] * 64);
  }
  EXPECT_LT(same_dims, 8);
  EXPECT_LT(same_seeds, 8);
}

TEST(Sobol, FirstPointsOfTheUnscrambledSequence) {
  // Joe-Kuo direction numbers, counted from the origin.
  const double d0[] = {0, 0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125};
  const double d1[] = {0, 0.5, 0.25, 0.75, 0.375, 0.875, 0.125, 0.625};
  const double d2[] = {0, 0.5, 0.25, 0.75, 0.625, 0.125, 0.875, 0.375};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(sobol_coordinate(i, 0), d0[i]) << i;
    EXPECT_EQ(sobol_coordinate(i, 1), d1[i]) << i;
    EXPECT_EQ(sobol_coordinate(i, 2), d2[i]) << i;
  }
  EXPECT_THROW(sobol_coordinate(0, 3667), std::invalid_argument);
}

TEST(Sobol, OwenScrambleIsNested) {
  // Digit k of the output depends on digits 0..k of the input only: flipping
  // a later digit leaves the leading k + 1 digits alone.
  for (std::uint32_t seed : {0u, 1u, 0xdeadbeefu})
    for (std::uint32_t x : {0u, 0x12345678u, 0xffffffffu, 0x80000000u})
      for (int k = 0; k < 31; ++k) {
        const std::uint32_t mask = ~0u << (31 - k);  // the leading k + 1 digits
        const std::uint32_t flipped = x ^ (1u << (30 - k));
        EXPECT_EQ(owen_scramble(x, seed) & mask, owen_scramble(flipped, seed) & mask) << seed << " " << x << " " << k;
      }
  // And it permutes every level: the leading 8 digits of the 256 prefixes are all distinct.
  std::set<std::uint32_t> images;
  for (std::uint32_t p = 0; p < 256; ++p) images.insert(owen_scramble(p << 24, 99) >> 24);
  EXPECT_EQ(images.size(), 256u);
}

TEST(Sobol, ScrambledFirstPointsAreANet) {
  constexpr int kM = 6, kN = 1 << kM;  // 64 points
  const auto p = points(SamplerKind::sobol, kN, 5);
  // Every dimension: exactly one point in each [k/64, (k+1)/64).
  for (int d = 0; d < 5; ++d) {
    std::vector<int> hits(kN, 0);
    for (int i = 0; i < kN; ++i) {
      ASSERT_GT(p[i][d], 0.0);
      ASSERT_LT(p[i][d], 1.0);
      ++hits[static_cast<int>(p[i][d] * kN)];
    }
    EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << d;
  }
  // Dimensions 0 and 1 form a (0, 6, 2)-net: every elementary box of area
  // 1/64 (2^a by 2^(6-a) cells) holds exactly one point.
  for (int a = 0; a <= kM; ++a) {
    const int nx = 1 << a, ny = 1 << (kM - a);
    std::vector<int> hits(kN, 0);
    for (int i = 0; i < kN; ++i) ++hits[static_cast<int>(p[i][0] * nx) * ny + static_cast<int>(p[i][1] * ny)];
    EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << "boxes " << nx << "x" << ny;
  }
  // Scrambled: not the raw sequence, and another seed gives other points.
  const auto q = points(SamplerKind::sobol, kN, 5, 12);
  int same = 0;
  for (int i = 0; i < kN; ++i) same += std::floor(p[i][0] * kN) == std::floor(sobol_coordinate(i, 0) * kN);
  EXPECT_LT(same, 16);
  EXPECT_NE(p[0][0], q[0][0]);
  EXPECT_THROW(Sampler(SamplerKind::sobol, 1, 10, 3668), std::invalid_argument);
}

TEST(Sobol, ScrambledMeanConvergesFasterThanRandom) {
  // Integrating f(u) = u0 u1 (exact 1/4) over 1024 points: a net's error is
  // far below the random sampler's ~1/sqrt(n).
  constexpr int kN = 1024;
  const auto s = points(SamplerKind::sobol, kN, 2);
  double sum = 0;
  for (const auto& u : s) sum += u[0] * u[1];
  EXPECT_NEAR(sum / kN, 0.25, 1e-3);
}

TEST(Distributions, NormalQuantileAndCdf) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 1e-12);
  // Round trip through the lower tail (where the CDF keeps its relative
  // precision; above ~3 the doubles near 1 cannot, which is why truncation
  // in the upper tail is mirrored).
  for (double x = -8; x <= 3; x += 0.25) {
    EXPECT_NEAR(normal_quantile(normal_cdf(x)), x, 1e-9 * std::max(1.0, std::abs(x))) << x;
    EXPECT_NEAR(normal_cdf(x) + normal_ccdf(x), 1.0, 1e-15);
  }
  EXPECT_NEAR(normal_ccdf(6.0), 9.865876450376946e-10, 1e-22);  // the upper tail keeps its precision
}

TEST(Distributions, UniformAndLoguniformMoments) {
  constexpr int kN = 20000;
  Dispersion u;
  u.distribution = Distribution::uniform;
  u.low = 2;
  u.high = 5;
  const auto x = draws(u, kN);
  EXPECT_NEAR(mean(x), 3.5, 0.03);
  EXPECT_NEAR(variance(x), 9.0 / 12, 0.02);
  EXPECT_GE(*std::min_element(x.begin(), x.end()), 2.0);
  EXPECT_LE(*std::max_element(x.begin(), x.end()), 5.0);

  Dispersion l;
  l.distribution = Distribution::loguniform;
  l.low = 0.01;
  l.high = 100;
  auto y = draws(l, kN);
  for (double& v : y) v = std::log10(v);  // uniform on [-2, 2]
  EXPECT_NEAR(mean(y), 0.0, 0.05);
  EXPECT_NEAR(variance(y), 16.0 / 12, 0.04);
}

TEST(Distributions, NormalAndTruncatedNormalMoments) {
  constexpr int kN = 40000;
  Dispersion n;
  n.distribution = Distribution::normal;
  n.mean = 1;
  n.std = 0.05;
  const auto x = draws(n, kN);
  EXPECT_NEAR(mean(x), 1.0, 4 * 0.05 / std::sqrt(kN));
  EXPECT_NEAR(std::sqrt(variance(x)), 0.05, 0.001);

  // Truncated to +-1 sigma: variance sigma^2 (1 - 2 phi(1) / (2 Phi(1) - 1)).
  const double phi1 = std::exp(-0.5) / std::sqrt(2 * M_PI);
  n.std = 0.2;
  n.low = 0.8;
  n.high = 1.2;
  const auto t = draws(n, kN);
  EXPECT_GE(*std::min_element(t.begin(), t.end()), 0.8);
  EXPECT_LE(*std::max_element(t.begin(), t.end()), 1.2);
  EXPECT_NEAR(mean(t), 1.0, 0.002);
  EXPECT_NEAR(variance(t), 0.04 * (1 - 2 * phi1 / (2 * normal_cdf(1) - 1)), 0.0005);

  // One-sided and far-tail truncations: mean = (phi(a) - phi(b)) / (Phi(b) - Phi(a)).
  const auto pdf = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI); };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (auto [a, b] : {std::pair{0.0, kInf}, std::pair{3.0, 4.0}, std::pair{-5.0, -4.5}, std::pair{6.0, kInf}}) {
    Dispersion s;
    s.distribution = Distribution::normal;
    s.low = a;
    s.high = b;
    const auto z = draws(s, kN);
    const double mass = a > 0 ? normal_ccdf(a) - normal_ccdf(b) : normal_cdf(b) - normal_cdf(a);
    const double expected = (pdf(a) - (std::isinf(b) ? 0.0 : pdf(b))) / mass;
    EXPECT_NEAR(mean(z), expected, 0.01) << "[" << a << ", " << b << "]";
    EXPECT_GE(*std::min_element(z.begin(), z.end()), a);
    EXPECT_LE(*std::max_element(z.begin(), z.end()), b);
  }
}

TEST(Distributions, ChoiceAndConstant) {
  Dispersion c;
  c.distribution = Distribution::choice;
  c.values = {"step", 0.5, true};
  const auto x = draws(c, 30000);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(std::count(x.begin(), x.end(), static_cast<double>(k)) / 30000.0, 1.0 / 3, 0.01) << k;
  EXPECT_EQ(draw_json(c, 0), "step");
  EXPECT_EQ(draw_number(c, 0), 0.0);  // a string reads as its index
  EXPECT_EQ(draw_number(c, 1), 0.5);
  EXPECT_EQ(draw_number(c, 2), 1.0);
  EXPECT_EQ(draw_text(c, 0), "step");
  EXPECT_EQ(draw_text(c, 2), "true");
  // LHS over a choice balances it exactly.
  const auto l = draws(c, 300, SamplerKind::lhs);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(std::count(l.begin(), l.end(), static_cast<double>(k)), 100);

  Dispersion k;
  k.distribution = Distribution::constant;
  k.values = {3};
  EXPECT_EQ(draw_code(k, 0.7), 0.0);
  EXPECT_EQ(draw_json(k, 0), 3);
  EXPECT_EQ(draw_text(k, 0), "3");
  EXPECT_FALSE(is_random(k));
}

TEST(Distributions, UniformPointsMapMonotonically) {
  Dispersion n;
  n.distribution = Distribution::normal;
  n.mean = 0;
  n.std = 1;
  n.low = -1;
  n.high = 2;
  double last = -INFINITY;
  for (double u = 0.001; u < 1; u += 0.001) {
    const double x = draw_code(n, u);
    EXPECT_GT(x, last);
    last = x;
  }
}

TEST(NoiseSeed, PerSampleSeedsAreDistinctAnd53Bit) {
  std::set<std::uint64_t> seen;
  for (long long i = 0; i < 1000; ++i) {
    const std::uint64_t s = sample_noise_seed(42, i);
    EXPECT_LT(s, 1ULL << 53);
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_NE(sample_noise_seed(42, 0), sample_noise_seed(43, 0));
}

}  // namespace
}  // namespace ftclab
