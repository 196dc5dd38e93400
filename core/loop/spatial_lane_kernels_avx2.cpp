// The spatial lane kernels on xsimd::batch<double, xsimd::avx2>. Built with this
// instruction set's flags (core/CMakeLists.txt) and called only when the CPU
// has it (lane_kernels.cpp); everything it instantiates is on its own batch type.
#include "core/simd/lane_ops_xsimd.hpp"
#include "core/loop/spatial_lane_kernels.hpp"

namespace ftclab {

const SpatialLaneKernelTable& spatial_lane_kernels_avx2() {
  static const SpatialLaneKernelTable table = lanes::make_spatial_lane_kernels<xsimd::batch<double, xsimd::avx2>>();
  return table;
}

}  // namespace ftclab
