// The lane kernels on xsimd::batch<double, xsimd::avx2>. Built with this
// instruction set's flags (core/CMakeLists.txt) and called only when the CPU
// has it (core/simd/simd_target.cpp); everything it instantiates is on its own batch type.
#include "core/simd/lane_ops_xsimd.hpp"
#include "core/loop/planar_lanes.hpp"

namespace ftclab {

const LaneKernelTable& lane_kernels_avx2() {
  static const LaneKernelTable table = lanes::make_lane_kernels<xsimd::batch<double, xsimd::avx2>>();
  return table;
}

}  // namespace ftclab
