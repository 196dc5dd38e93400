// fast_sincos against the C library: within 2 ulp-of-1 absolute over the
// arguments the simulator meets, exact at special points, and the library's
// own answer for huge and non-finite arguments.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/simd/fast_sincos.hpp"

namespace ftclab {
namespace {

constexpr double kUlp = std::numeric_limits<double>::epsilon();

void expect_close(double x) {
  double s, c;
  fast_sincos(x, s, c);
  EXPECT_LE(std::abs(s - std::sin(x)), 2 * kUlp) << x;
  EXPECT_LE(std::abs(c - std::cos(x)), 2 * kUlp) << x;
}

TEST(FastSincos, MatchesTheLibraryOverModerateArguments) {
  std::mt19937_64 rng(7);
  for (double range : {1.0, 10.0, 1000.0, 1e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 200000; ++i) expect_close(u(rng));
  }
}

TEST(FastSincos, QuadrantBoundariesAndSmallArguments) {
  for (int k = -40; k <= 40; ++k)
    for (double d : {-1e-12, 0.0, 1e-12}) expect_close(k * M_PI / 4 + d);
  for (double x : {1e-300, -1e-300, 1e-9}) {  // sin x = x and cos x = 1 in double
    double s, c;
    fast_sincos(x, s, c);
    EXPECT_EQ(s, x);
    EXPECT_EQ(c, 1.0);
  }
  double s, c;
  fast_sincos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

TEST(FastSincos, HugeAndNonFiniteGoToTheLibrary) {
  double s, c;
  fast_sincos(1e17, s, c);
  EXPECT_EQ(s, std::sin(1e17));
  EXPECT_EQ(c, std::cos(1e17));
  fast_sincos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  fast_sincos(INFINITY, s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
}  // namespace ftclab
