// Sobol' indices from the Saltelli design against closed forms: the Ishigami
// function (Ishigami & Homma 1990) and Sobol's G-function, their convergence
// with N, and the bootstrap interval's coverage over independent repetitions.
// The design's points come from ftclab's own samplers (2D dimensions: the
// first D are row k of A, the last D row k of B), as a campaign draws them.
#include "core/montecarlo/sobol.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/montecarlo/sampling.hpp"

namespace ftclab {
namespace {

using Model = std::function<double(const std::vector<double>&)>;  // f on the unit cube

// Ishigami with a = 7, b = 0.1 on x in (-pi, pi)^3, written on the unit cube.
double ishigami(const std::vector<double>& u) {
  const double a = 7, b = 0.1;
  const double x1 = M_PI * (2 * u[0] - 1), x2 = M_PI * (2 * u[1] - 1), x3 = M_PI * (2 * u[2] - 1);
  return std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1);
}

// Closed forms: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2 / 2,
// V2 = a^2/8, V3 = 0, V13 = 8 b^2 pi^8 / 225 (the only interaction).
struct Truth {
  std::vector<double> first, total;
};
Truth ishigami_truth() {
  const double a = 7, b = 0.1, p4 = std::pow(M_PI, 4), p8 = std::pow(M_PI, 8);
  const double v = a * a / 8 + b * p4 / 5 + b * b * p8 / 18 + 0.5;
  const double v1 = 0.5 * std::pow(1 + b * p4 / 5, 2), v2 = a * a / 8, v13 = 8 * b * b * p8 / 225;
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

// G(u) = prod (|4 u_i - 2| + a_i) / (1 + a_i): V_i = 1 / (3 (1 + a_i)^2),
// V = prod (1 + V_i) - 1, S_i = V_i / V, ST_i = V_i prod_{j != i} (1 + V_j) / V.
Model g_function(const std::vector<double>& a) {
  return [a](const std::vector<double>& u) {
    double g = 1;
    for (std::size_t i = 0; i < a.size(); ++i) g *= (std::abs(4 * u[i] - 2) + a[i]) / (1 + a[i]);
    return g;
  };
}
Truth g_truth(const std::vector<double>& a) {
  std::vector<double> vi;
  double prod = 1;
  for (double ai : a) {
    vi.push_back(1 / (3 * (1 + ai) * (1 + ai)));
    prod *= 1 + vi.back();
  }
  const double v = prod - 1;
  Truth t;
  for (double x : vi) {
    t.first.push_back(x / v);
    t.total.push_back(x * prod / (1 + x) / v);
  }
  return t;
}

struct Design {
  std::vector<std::vector<double>> a, b;  // N rows of D
  std::vector<double> fa, fb;
  std::vector<std::vector<double>> fab;  // D columns of N
};

Design evaluate(const Model& f, int dims, long long n, SamplerKind kind, std::uint64_t seed) {
  const Sampler sampler(kind, seed, n, 2 * dims);
  std::vector<int> columns(static_cast<std::size_t>(dims));
  std::iota(columns.begin(), columns.end(), 0);
  Design d;
  d.fab.assign(static_cast<std::size_t>(dims), std::vector<double>(static_cast<std::size_t>(n)));
  std::vector<double> ab(2 * static_cast<std::size_t>(dims)), u(static_cast<std::size_t>(dims));
  for (long long k = 0; k < n; ++k) {
    sampler.point(k, ab.data());
    d.a.emplace_back(ab.begin(), ab.begin() + dims);
    d.b.emplace_back(ab.begin() + dims, ab.end());
    for (int block = 0; block < sobol_blocks(dims); ++block) {
      saltelli_point(ab.data(), ab.data() + dims, dims, block, columns, u.data());
      const double y = f(u);
      if (block == kSobolBlockA) d.fa.push_back(y);
      else if (block == kSobolBlockB) d.fb.push_back(y);
      else d.fab[static_cast<std::size_t>(block - 2)][static_cast<std::size_t>(k)] = y;
    }
  }
  return d;
}

SobolIndices indices(const Model& f, int dims, long long n, SamplerKind kind, std::uint64_t seed, int bootstrap = 0) {
  const Design d = evaluate(f, dims, n, kind, seed);
  return sobol_indices(d.fa, d.fb, d.fab, bootstrap, seed);
}

TEST(SaltelliPoint, TakesOnlyItsColumnFromB) {
  const double a[4] = {0.1, 0.2, 0.3, 0.4}, b[4] = {0.5, 0.6, 0.7, 0.8};
  const std::vector<int> columns = {0, 2, 3};  // column 1 not varied
  double u[4];
  saltelli_point(a, b, 4, kSobolBlockA, columns, u);
  EXPECT_EQ(std::vector<double>(u, u + 4), std::vector<double>(a, a + 4));
  saltelli_point(a, b, 4, kSobolBlockB, columns, u);
  EXPECT_EQ(std::vector<double>(u, u + 4), std::vector<double>(b, b + 4));
  saltelli_point(a, b, 4, 2 + 1, columns, u);  // A_B^(2)
  EXPECT_EQ(std::vector<double>(u, u + 4), (std::vector<double>{0.1, 0.2, 0.7, 0.4}));
  EXPECT_THROW(saltelli_point(a, b, 4, 5, columns, u), std::invalid_argument);
}

TEST(SobolIndices, IshigamiClosedForms) {
  const Truth t = ishigami_truth();
  EXPECT_NEAR(t.first[0], 0.3139, 1e-4);
  EXPECT_NEAR(t.first[1], 0.4424, 1e-4);
  EXPECT_NEAR(t.total[0], 0.5576, 1e-4);
  EXPECT_NEAR(t.total[2], 0.2437, 1e-4);
  // 2^16 base rows of a scrambled Sobol' sequence (327680 evaluations): errors ~1e-4.
  const SobolIndices s = indices(ishigami, 3, 1 << 16, SamplerKind::sobol, 7);
  EXPECT_NEAR(s.variance, 13.8446, 0.05);
  for (int i = 0; i < 3; ++i) {
    std::printf("Ishigami N=65536: S%d %.4f (truth %.4f), ST%d %.4f (truth %.4f)\n", i + 1, s.index[i].first,
                t.first[i], i + 1, s.index[i].total, t.total[i]);
    EXPECT_NEAR(s.index[i].first, t.first[i], 0.002) << "S" << i + 1;
    EXPECT_NEAR(s.index[i].total, t.total[i], 0.002) << "ST" << i + 1;
  }
  EXPECT_NEAR(s.sum_first, t.first[0] + t.first[1], 0.004);
}

TEST(SobolIndices, GFunctionClosedForms) {
  const std::vector<double> a = {0, 1, 4.5, 9, 99, 99};
  const Truth t = g_truth(a);
  const SobolIndices s = indices(g_function(a), 6, 1 << 15, SamplerKind::sobol, 3);
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::printf("G N=32768 a=%g: S %.4f (truth %.4f), ST %.4f (truth %.4f)\n", a[i], s.index[i].first, t.first[i],
                s.index[i].total, t.total[i]);
    EXPECT_NEAR(s.index[i].first, t.first[i], 0.002) << "S" << i + 1;
    EXPECT_NEAR(s.index[i].total, t.total[i], 0.002) << "ST" << i + 1;
  }
}

// Root-mean-square error over 20 independent random designs of N rows:
// Monte Carlo's N^(-1/2), so a 16-fold N divides it by about 4.
TEST(SobolIndices, ErrorFallsAsOneOverRootN) {
  const Truth t = ishigami_truth();
  const auto rms_error = [&](long long n) {
    double sq = 0;
    int terms = 0;
    for (std::uint64_t rep = 1; rep <= 20; ++rep) {
      const SobolIndices s = indices(ishigami, 3, n, SamplerKind::random, 1000 + rep);
      for (int i = 0; i < 3; ++i) {
        sq += std::pow(s.index[i].first - t.first[i], 2) + std::pow(s.index[i].total - t.total[i], 2);
        terms += 2;
      }
    }
    return std::sqrt(sq / terms);
  };
  const double e256 = rms_error(256), e4096 = rms_error(4096);
  std::printf("Ishigami rms error over 6 indices, 20 random designs: N=256 %.4f, N=4096 %.4f (ratio %.2f)\n", e256,
              e4096, e256 / e4096);
  EXPECT_GT(e256 / e4096, 2.5);
  EXPECT_LT(e256 / e4096, 6.5);
  EXPECT_LT(e4096, 0.03);
}

// The 95 % percentile interval of 200 resamples covers each closed-form index
// in roughly 95 % of 200 independent designs of N = 500 rows.
TEST(SobolIndices, BootstrapIntervalCoversTheTruth) {
  const Truth t = ishigami_truth();
  constexpr int kRepetitions = 200;
  std::vector<int> first_hits(3, 0), total_hits(3, 0);
  for (std::uint64_t rep = 1; rep <= kRepetitions; ++rep) {
    const SobolIndices s = indices(ishigami, 3, 500, SamplerKind::random, 5000 + rep, 200);
    for (int i = 0; i < 3; ++i) {
      first_hits[i] += s.index[i].first_ci95.lo <= t.first[i] && t.first[i] <= s.index[i].first_ci95.hi;
      total_hits[i] += s.index[i].total_ci95.lo <= t.total[i] && t.total[i] <= s.index[i].total_ci95.hi;
    }
  }
  for (int i = 0; i < 3; ++i) {
    const double first = first_hits[i] / double(kRepetitions), total = total_hits[i] / double(kRepetitions);
    std::printf("coverage of S%d %.3f, ST%d %.3f\n", i + 1, first, i + 1, total);
    EXPECT_GE(first, 0.88) << "S" << i + 1;
    EXPECT_LE(first, 0.99) << "S" << i + 1;
    EXPECT_GE(total, 0.88) << "ST" << i + 1;
    EXPECT_LE(total, 0.99) << "ST" << i + 1;
  }
}

TEST(SobolIndices, IntervalsArePureFunctionsOfTheSeed) {
  const Design d = evaluate(ishigami, 3, 300, SamplerKind::random, 11);
  const SobolIndices x = sobol_indices(d.fa, d.fb, d.fab, 100, 5), y = sobol_indices(d.fa, d.fb, d.fab, 100, 5);
  const SobolIndices z = sobol_indices(d.fa, d.fb, d.fab, 100, 6);
  EXPECT_EQ(x.index[0].first_ci95.lo, y.index[0].first_ci95.lo);
  EXPECT_EQ(x.index[2].total_ci95.hi, y.index[2].total_ci95.hi);
  EXPECT_NE(x.index[0].first_ci95.lo, z.index[0].first_ci95.lo);
  EXPECT_EQ(x.index[0].first, z.index[0].first);  // the point estimate does not depend on the seed
  EXPECT_LE(x.index[1].first_ci95.lo, x.index[1].first);
  EXPECT_GE(x.index[1].first_ci95.hi, x.index[1].first);
}

// The estimators are computed on f minus its mean over A and B: adding a
// constant (a metric far from zero) leaves every index as it was.
TEST(SobolIndices, AConstantOffsetChangesNothing) {
  Design d = evaluate(ishigami, 3, 400, SamplerKind::random, 2);
  const SobolIndices plain = sobol_indices(d.fa, d.fb, d.fab, 50, 1);
  for (double& y : d.fa) y += 1e4;
  for (double& y : d.fb) y += 1e4;
  for (auto& column : d.fab)
    for (double& y : column) y += 1e4;
  const SobolIndices shifted = sobol_indices(d.fa, d.fb, d.fab, 50, 1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(shifted.index[i].first, plain.index[i].first, 1e-9);
    EXPECT_NEAR(shifted.index[i].total, plain.index[i].total, 1e-9);
    EXPECT_NEAR(shifted.index[i].first_ci95.hi, plain.index[i].first_ci95.hi, 1e-9);
  }
}

TEST(SobolIndices, ConstantOutputAndBadSizes) {
  const std::vector<double> c(10, 2.0);
  const SobolIndices s = sobol_indices(c, c, {c, c}, 20, 1);
  EXPECT_EQ(s.variance, 0.0);
  EXPECT_TRUE(std::isnan(s.index[0].first));
  EXPECT_TRUE(std::isnan(s.index[1].total_ci95.lo));
  EXPECT_THROW(sobol_indices(c, std::vector<double>(9, 1.0), {c}, 0, 1), std::invalid_argument);
  EXPECT_THROW(sobol_indices(c, c, {std::vector<double>(3, 1.0)}, 0, 1), std::invalid_argument);
  EXPECT_THROW(sobol_indices({1.0}, {1.0}, {}, 0, 1), std::invalid_argument);
}

// tests/reference/sobol_reference_test.sh: writes a design, its model values
// and ftclab's indices to $FTCLAB_SOBOL_EXPORT for OpenTURNS to recompute.
TEST(SobolReferenceExport, WritesDesignAndIndices) {
  const char* path = std::getenv("FTCLAB_SOBOL_EXPORT");
  if (!path) GTEST_SKIP() << "run by sobol_reference_test.sh";
  nlohmann::json cases = nlohmann::json::array();
  const auto add = [&](const char* name, const Model& f, int dims) {
    const Design d = evaluate(f, dims, 1000, SamplerKind::random, 42);
    const SobolIndices s = sobol_indices(d.fa, d.fb, d.fab, 0, 42);
    nlohmann::json first = nlohmann::json::array(), total = nlohmann::json::array();
    for (const SobolIndex& i : s.index) {
      first.push_back(i.first);
      total.push_back(i.total);
    }
    cases.push_back({{"name", name}, {"a", d.a}, {"b", d.b}, {"fa", d.fa}, {"fb", d.fb}, {"fab", d.fab},
                     {"variance", s.variance}, {"first", first}, {"total", total}});
  };
  add("ishigami", ishigami, 3);
  add("g_function", g_function({0, 1, 4.5, 9, 99, 99}), 6);
  std::ofstream(path) << cases.dump(-1, ' ', false, nlohmann::json::error_handler_t::strict) << "\n";
}

}  // namespace
}  // namespace ftclab
