// The driver's lane kernels on xsimd::batch<double, xsimd::sse2>. Built with this instruction set's flags
// (core/CMakeLists.txt) and called only when the CPU has it (lane_kernels.cpp).
#include "core/simd/lane_ops_xsimd.hpp"
#include "core/loop/driver_lane_kernels.hpp"

namespace ftclab {

const DriverLaneKernelTable& driver_lane_kernels_sse2() {
  static const DriverLaneKernelTable table = lanes::make_driver_lane_kernels<xsimd::batch<double, xsimd::sse2>>();
  return table;
}

}  // namespace ftclab
