// The lane kernels of each instruction set (lane_kernels_*.cpp; the spatial
// ones: spatial_lane_block.hpp), picked by the target core/simd/simd_target.hpp chooses.
#pragma once

#include <string>

#include "core/loop/lane_block.hpp"
#include "core/simd/simd_target.hpp"

namespace ftclab {

// The kernels of a target; throws std::runtime_error when it is not available.
const LaneKernelTable& lane_kernels(SimdTarget t);

// "avx512 (8 lanes per register; available: scalar, sse2, avx2, avx512)"
std::string simd_summary();

}  // namespace ftclab
