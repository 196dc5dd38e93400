// Arithmetic written once for one run (T = double) and for a batch of runs in
// SIMD lanes (T = xsimd::batch<double, Arch>, lane_ops_xsimd.hpp). Every
// function here uses only IEEE-exact operations (+ - * / sqrt, comparisons,
// selects and bit manipulation), in the same order for both types, so a lane
// gives the same bits as a lone run on any instruction set. Build flags keep
// the compiler from fusing a multiply and an add (-ffp-contract=off).
//
// Calls are unqualified: for double they find the overloads below, for a
// batch argument-dependent lookup finds xsimd's select, any, abs and sqrt.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/simd/lane_inline.hpp"

namespace ftclab::lanes {

// How a lane type is stored and seen as bits. Specialised for batches in
// lane_ops_xsimd.hpp.
template <class T>
struct Lanes;

template <>
struct Lanes<double> {
  static constexpr int width = 1;
  using Bits = std::uint64_t;
  static Bits bits(double x) { return std::bit_cast<Bits>(x); }
  static double from_bits(Bits b) { return std::bit_cast<double>(b); }
  static Bits bits_of(std::uint64_t v) { return v; }
  static double load(const double* p) { return *p; }
  static void store(double x, double* p) { *p = x; }
};

inline double select(bool m, double a, double b) { return m ? a : b; }
inline bool any(bool m) { return m; }
inline bool all(bool m) { return m; }

// Applies a scalar function lane by lane (the rare paths: huge arguments).
template <class T, class F>
T map_lanes(const T& x, F f) {
  constexpr int w = Lanes<T>::width;
  alignas(64) double v[w];
  Lanes<T>::store(x, v);
  for (int i = 0; i < w; ++i) v[i] = f(v[i]);
  return Lanes<T>::load(v);
}

// sgn with sgn(0) = 0 (and sgn(NaN) = 0).
template <class T>
T sgn(const T& x) {
  return select(x > T(0.0), T(1.0), select(x < T(0.0), T(-1.0), T(0.0)));
}

// 1.5 * 2^52: x + kRoundMagic - kRoundMagic is x rounded to the nearest
// integer (ties to even) for |x| < 2^51, and the low bits of x + kRoundMagic
// hold that integer in two's complement.
inline constexpr double kRoundMagic = 6755399441055744.0;

// sin and cos of one angle together (see core/simd/fast_sincos.hpp for the
// method and its accuracy). Arguments beyond 1e5 rad, and non-finite ones, go
// to the C library lane by lane.

template <class T>
FTCLAB_LANE_INLINE void sincos(const T& x, T& s, T& c) {
  using L = Lanes<T>;
  using B = typename L::Bits;
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  // pi/2 split so that k * kPio2_1 and k * kPio2_2 are exact for |k| < 2^20.
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624871116645580e-21;
  const T shifted = x * T(kTwoOverPi) + T(kRoundMagic);
  const T k = shifted - T(kRoundMagic);
  const B quadrant = L::bits(shifted) & L::bits_of(3);
  const T r = ((x - k * T(kPio2_1)) - k * T(kPio2_2)) - k * T(kPio2_3);
  const T r2 = r * r;
  // sin r = r (1 - r^2/3! + r^4/5! - ... - r^14/15!)
  T ps = T(-1.0 / 1307674368000.0);
  ps = ps * r2 + T(1.0 / 6227020800.0);
  ps = ps * r2 - T(1.0 / 39916800.0);
  ps = ps * r2 + T(1.0 / 362880.0);
  ps = ps * r2 - T(1.0 / 5040.0);
  ps = ps * r2 + T(1.0 / 120.0);
  ps = ps * r2 - T(1.0 / 6.0);
  const T sr = r + r * r2 * ps;
  // cos r = 1 - r^2/2! + r^4/4! - ... + r^16/16!
  T pc = T(1.0 / 20922789888000.0);
  pc = pc * r2 - T(1.0 / 87178291200.0);
  pc = pc * r2 + T(1.0 / 479001600.0);
  pc = pc * r2 - T(1.0 / 3628800.0);
  pc = pc * r2 + T(1.0 / 40320.0);
  pc = pc * r2 - T(1.0 / 720.0);
  pc = pc * r2 + T(1.0 / 24.0);
  const T cr = T(1.0) - T(0.5) * r2 + r2 * r2 * pc;
  // Quadrant k mod 4: odd quadrants swap sin and cos; the sign bits follow
  // (sin negative in quadrants 2, 3; cos in 1, 2). All of it on bits: exact.
  const B odd = B(0) - (quadrant & L::bits_of(1));  // all ones when odd
  const B sr_bits = L::bits(sr), cr_bits = L::bits(cr);
  const B s_bits = (cr_bits & odd) | (sr_bits & ~odd);
  const B c_bits = (sr_bits & odd) | (cr_bits & ~odd);
  const B sin_sign = (quadrant & L::bits_of(2)) << 62;
  const B cos_sign = ((quadrant + L::bits_of(1)) & L::bits_of(2)) << 62;
  s = L::from_bits(s_bits ^ sin_sign);
  c = L::from_bits(c_bits ^ cos_sign);
  using std::abs;
  using lanes::any;
  const auto wide = !(abs(x) <= T(1e5));
  if (any(wide)) {
    s = select(wide, map_lanes(x, [](double v) { return std::sin(v); }), s);
    c = select(wide, map_lanes(x, [](double v) { return std::cos(v); }), c);
  }
}

// e^x within about 1 ulp. Cody-Waite reduction x = k ln2 + r, |r| <= ln2/2,
// e^r = 1 + r + r^2 P(r) with P the near-minimax polynomial of degree 9 of
// scripts/fit-lane-math (relative error 0.15 ulp with these coefficients),
// then 2^k built in the exponent bits. Results below 2^-1022
// (x < -708.39) are flushed to 0: the subnormal range is not needed by any law.
template <class T>
FTCLAB_LANE_INLINE T exp_reduced(const T& x, typename Lanes<T>::Bits& k_bits) {
  using L = Lanes<T>;
  constexpr double kLog2e = 1.44269504088896338700e+00;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 bits: k kLn2Hi exact for |k| < 2^21
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const T shifted = x * T(kLog2e) + T(kRoundMagic);
  const T k = shifted - T(kRoundMagic);
  const T r = (x - k * T(kLn2Hi)) - k * T(kLn2Lo);
  k_bits = L::bits(shifted) - L::bits(T(kRoundMagic));  // k, two's complement
  // Estrin's scheme: a short dependency chain instead of Horner's 9 steps.
  const T r2 = r * r;
  const T r4 = r2 * r2;
  const T r8 = r4 * r4;
  const T q0 = T(0x1.0000000000001p-1) + T(0x1.5555555555556p-3) * r;
  const T q1 = T(0x1.5555555553d68p-5) + T(0x1.11111111109b5p-7) * r;
  const T q2 = T(0x1.6c16c17889ef1p-10) + T(0x1.a01a01a7c2efep-13) * r;
  const T q3 = T(0x1.a019b9149a41cp-16) + T(0x1.71de0db2f6b19p-19) * r;
  const T q4 = T(0x1.28917c89a43a7p-22) + T(0x1.af389ecfc4b9cp-26) * r;
  const T p = ((q0 + q1 * r2) + (q2 + q3 * r2) * r4) + q4 * r8;
  return T(1.0) + r + r2 * p;
}

template <class T>
FTCLAB_LANE_INLINE T exp(const T& x) {
  using L = Lanes<T>;
  using B = typename L::Bits;
  B kb;
  if (all((x >= T(-708.0)) & (x <= T(709.0)))) {
    // k in [-1022, 1023]: 2^k is one normal number.
    const T er = exp_reduced(x, kb);
    return er * L::from_bits((kb + L::bits_of(1023)) << 52);
  }
  // Near the ends of the range, infinities, NaN: k up to 1024 gives 2^k as
  // two factors 2^(k - k/2) 2^(k/2).
  constexpr double kMax = 7.09782712893383973096e+02;  // ln(DBL_MAX)
  constexpr double kMin = -7.08396418532264106224e+02;  // ln(2^-1022)
  const T xc = select(x > T(kMax), T(kMax), select(x < T(kMin), T(kMin), x));
  const T er = exp_reduced(xc, kb);
  const B half = (kb + L::bits_of(1u << 11)) >> 1;  // floor(k/2) + 2^10, no sign shift needed
  const B k1 = half - L::bits_of(1u << 10);
  const B k2 = kb - k1;
  const T f1 = L::from_bits((k1 + L::bits_of(1023)) << 52);
  const T f2 = L::from_bits((k2 + L::bits_of(1023)) << 52);
  T y = er * f1 * f2;
  y = select(x > T(kMax), T(INFINITY), select(x < T(kMin), T(0.0), y));
  return select(x != x, x, y);  // NaN stays NaN
}

// Natural logarithm within about 1 ulp for x > 0: x = m 2^e with m in
// [sqrt(1/2), sqrt(2)), log m = 2 atanh(s) = 2s + 2s s^2 P(s^2),
// s = (m - 1)/(m + 1), P the near-minimax polynomial of degree 6 of
// scripts/fit-lane-math (relative error 0.05 ulp with these coefficients).
// log 0 = -inf, log of a negative number or NaN is NaN, log inf = inf.
template <class T>
FTCLAB_LANE_INLINE T log_normal(const T& x, const T& exponent_offset) {
  using L = Lanes<T>;
  using B = typename L::Bits;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kSqrt2 = 1.41421356237309504880;
  const B b = L::bits(x);
  // Exponent as a double, exactly: its bits placed in the mantissa of 2^52.
  const T e_biased = L::from_bits((b >> 52) | L::bits(T(4503599627370496.0))) - T(4503599627370496.0);
  T e = e_biased - T(1023.0) - exponent_offset;
  T m = L::from_bits((b & L::bits_of(0x000FFFFFFFFFFFFFull)) | L::bits(T(1.0)));
  const auto big = m > T(kSqrt2);
  m = select(big, m * T(0.5), m);
  e = select(big, e + T(1.0), e);
  const T f = m - T(1.0);  // exact
  const T s = f / (m + T(1.0));
  const T z = s * s;
  const T z2 = z * z;
  const T z4 = z2 * z2;
  const T q0 = T(0x1.5555555555558p-2) + T(0x1.99999999952e2p-3) * z;
  const T q1 = T(0x1.2492492df148dp-3) + T(0x1.c71c62e5800a1p-4) * z;
  const T q2 = T(0x1.7462b4ab2ef6bp-4) + T(0x1.39fe606542ddep-4) * z;
  const T p = (q0 + q1 * z2) + (q2 + T(0x1.2b584aae78a57p-4) * z2) * z4;
  // 2s + 2s z P = f - (f^2/2 - s (f^2/2 + 2 z P)): the exact f leads, and
  // the rounding of s only reaches the correction terms.
  const T half_f2 = T(0.5) * f * f;
  const T log_m = f - (half_f2 - s * (half_f2 + T(2.0) * z * p));
  return e * T(kLn2Hi) + (log_m + e * T(kLn2Lo));
}

template <class T>
FTCLAB_LANE_INLINE T log(const T& x) {
  constexpr double kSmallestNormal = 2.2250738585072014e-308;
  if (all((x >= T(kSmallestNormal)) & (x < T(INFINITY)))) return log_normal(x, T(0.0));
  // Subnormal inputs are scaled into the normal range first.
  constexpr double kTwo54 = 18014398509481984.0;
  const auto tiny = x < T(kSmallestNormal);
  T y = log_normal(select(tiny, x * T(kTwo54), x), select(tiny, T(54.0), T(0.0)));
  y = select(x == T(0.0), T(-INFINITY), y);
  y = select(x == T(INFINITY), x, y);
  return select(!(x >= T(0.0)), T(NAN), y);
}

// x^p for x >= 0 and p >= 0, exact for the exponents gains usually take
// (p = 0, 1, 2, 1/2) and exp(p log x) otherwise.
template <class T>
FTCLAB_LANE_INLINE T pow_nonnegative(const T& x, const T& p) {
  using std::sqrt;
  const auto exact = (p == T(0.0)) | (p == T(0.5)) | (p == T(1.0)) | (p == T(2.0));
  T general = T(0.0);
  // Qualified: for a batch, argument-dependent lookup would find xsimd::exp and xsimd::log.
  if (!all(exact)) general = select(x == T(0.0), T(0.0), lanes::exp(p * lanes::log(x)));
  T y = general;
  // sqrt only when a lane needs it: it costs as much as a few multiplications.
  if (any(p == T(0.5))) y = select(p == T(0.5), sqrt(x), y);
  y = select(p == T(2.0), x * x, y);
  y = select(p == T(1.0), x, y);
  return select(p == T(0.0), T(1.0), y);
}

}  // namespace ftclab::lanes
