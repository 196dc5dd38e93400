// The spatial kernels of each instruction set, chosen as the planar ones are
// (core/simd/simd_target.cpp: built into this binary and supported by this CPU).
#include <stdexcept>
#include <string>

#include "core/simd/simd_target.hpp"
#include "core/loop/spatial_lane_block.hpp"

namespace ftclab {

// One per kernel file (spatial_lane_kernels_*.cpp); the x86 ones exist in x86 builds only.
const SpatialLaneKernelTable& spatial_lane_kernels_scalar();
#if defined(FTCLAB_LANES_X86)
const SpatialLaneKernelTable& spatial_lane_kernels_sse2();
const SpatialLaneKernelTable& spatial_lane_kernels_avx2();
const SpatialLaneKernelTable& spatial_lane_kernels_avx512();
#endif

const SpatialLaneKernelTable& spatial_lane_kernels(SimdTarget t) {
  if (!simd_target_available(t))
    throw std::runtime_error(std::string("SIMD target ") + to_string(t) + " is not available here");
  switch (t) {
#if defined(FTCLAB_LANES_X86)
    case SimdTarget::sse2: return spatial_lane_kernels_sse2();
    case SimdTarget::avx2: return spatial_lane_kernels_avx2();
    case SimdTarget::avx512: return spatial_lane_kernels_avx512();
#endif
    default: return spatial_lane_kernels_scalar();
  }
}

}  // namespace ftclab
