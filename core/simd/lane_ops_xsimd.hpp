// The lane type of a SIMD batch: xsimd::batch<double, Arch>, for the kernels
// that are compiled once per instruction set (lane_kernels_*.cpp). Only those
// files include this header, each with its own instruction-set flags.
#pragma once

#include <cstdint>

#include <xsimd/xsimd.hpp>

#include "core/simd/lane_ops.hpp"

namespace ftclab::lanes {

template <class A>
struct Lanes<xsimd::batch<double, A>> {
  using T = xsimd::batch<double, A>;
  static constexpr int width = static_cast<int>(T::size);
  using Bits = xsimd::batch<std::uint64_t, A>;
  static Bits bits(const T& x) { return xsimd::bitwise_cast<Bits>(x); }
  static T from_bits(const Bits& b) { return xsimd::bitwise_cast<T>(b); }
  static Bits bits_of(std::uint64_t v) { return Bits(v); }
  static T load(const double* p) { return T::load_unaligned(p); }
  static void store(const T& x, double* p) { x.store_unaligned(p); }
};

}  // namespace ftclab::lanes
