// sin and cos of one angle together (written once on the lane type in
// core/simd/lane_ops.hpp, so that SIMD lanes compute the same bits), about twice as fast as the C library for
// the moderate arguments of the time-step loop, within 2 ulp of it
// (tests/fast_sincos_test.cpp). Cody-Waite reduction by pi/2 with a three-part
// constant, then the Taylor series of sin and cos on [-pi/4, pi/4] truncated
// where the next term is below half an ulp. Arguments beyond 1e5 rad, and
// non-finite ones, go to the C library.
#pragma once

#include <cmath>

#include "core/simd/lane_ops.hpp"

namespace ftclab {

inline void fast_sincos(double x, double& s, double& c) { lanes::sincos(x, s, c); }

}  // namespace ftclab
