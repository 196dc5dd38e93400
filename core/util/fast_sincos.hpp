// sin and cos of one angle together, about twice as fast as the C library for
// the moderate arguments of the time-step loop, within 2 ulp of it
// (tests/fast_sincos_test.cpp). Cody-Waite reduction by pi/2 with a three-part
// constant, then the Taylor series of sin and cos on [-pi/4, pi/4] truncated
// where the next term is below half an ulp. Arguments beyond 1e5 rad, and
// non-finite ones, go to the C library.
#pragma once

#include <cmath>

namespace ftclab {

inline void fast_sincos(double x, double& s, double& c) {
  if (!(std::abs(x) <= 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  // pi/2 split so that k * kPio2_1 and k * kPio2_2 are exact for |k| < 2^20.
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624871116645580e-21;
  const double k = std::nearbyint(x * kTwoOverPi);
  const double r = ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
  const double r2 = r * r;
  // sin r = r (1 - r^2/3! + r^4/5! - ... - r^14/15!)
  double ps = -1.0 / 1307674368000.0;
  ps = ps * r2 + 1.0 / 6227020800.0;
  ps = ps * r2 - 1.0 / 39916800.0;
  ps = ps * r2 + 1.0 / 362880.0;
  ps = ps * r2 - 1.0 / 5040.0;
  ps = ps * r2 + 1.0 / 120.0;
  ps = ps * r2 - 1.0 / 6.0;
  const double sr = r + r * r2 * ps;
  // cos r = 1 - r^2/2! + r^4/4! - ... + r^16/16!
  double pc = 1.0 / 20922789888000.0;
  pc = pc * r2 - 1.0 / 87178291200.0;
  pc = pc * r2 + 1.0 / 479001600.0;
  pc = pc * r2 - 1.0 / 3628800.0;
  pc = pc * r2 + 1.0 / 40320.0;
  pc = pc * r2 - 1.0 / 720.0;
  pc = pc * r2 + 1.0 / 24.0;
  const double cr = 1.0 - 0.5 * r2 + r2 * r2 * pc;
  switch (static_cast<long long>(k) & 3) {
    case 0: s = sr; c = cr; return;
    case 1: s = cr; c = -sr; return;
    case 2: s = -sr; c = -cr; return;
    default: s = -cr; c = sr; return;
  }
}

}  // namespace ftclab
