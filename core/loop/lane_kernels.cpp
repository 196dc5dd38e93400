#include "core/loop/lane_kernels.hpp"

#include <exception>
#include <stdexcept>

namespace ftclab {

// One per kernel file (lane_kernels_*.cpp); the x86 ones exist in x86 builds only.
const LaneKernelTable& lane_kernels_scalar();
#if defined(FTCLAB_LANES_X86)
const LaneKernelTable& lane_kernels_sse2();
const LaneKernelTable& lane_kernels_avx2();
const LaneKernelTable& lane_kernels_avx512();
#endif

std::string simd_summary() {
  std::string active;
  try {
    const SimdTarget t = active_simd_target();
    active = std::string(to_string(t)) + " (" + std::to_string(lane_kernels(t).width) + " lanes per register; ";
  } catch (const std::exception& e) {
    active = std::string("invalid: ") + e.what() + " (";
  }
  return active + "available: " + available_simd_targets_text() + ")";
}

const LaneKernelTable& lane_kernels(SimdTarget t) {
  if (!simd_target_available(t))
    throw std::runtime_error(std::string("SIMD target ") + to_string(t) + " is not available here");
  switch (t) {
#if defined(FTCLAB_LANES_X86)
    case SimdTarget::sse2: return lane_kernels_sse2();
    case SimdTarget::avx2: return lane_kernels_avx2();
    case SimdTarget::avx512: return lane_kernels_avx512();
#endif
    default: return lane_kernels_scalar();
  }
}

}  // namespace ftclab
