#include "core/loop/lane_kernels.hpp"

#include <exception>
#include <stdexcept>

#include "core/loop/driver_lane_kernels.hpp"
#include "core/loop/spatial_lane_block.hpp"

namespace ftclab {

// One per kernel file (lane_kernels_*.cpp, spatial_lane_kernels_*.cpp,
// driver_lane_kernels_*.cpp); the
// x86 ones exist in x86 builds only.
const LaneKernelTable& lane_kernels_scalar();
const SpatialLaneKernelTable& spatial_lane_kernels_scalar();
const DriverLaneKernelTable& driver_lane_kernels_scalar();
#if defined(FTCLAB_LANES_X86)
const LaneKernelTable& lane_kernels_sse2();
const LaneKernelTable& lane_kernels_avx2();
const LaneKernelTable& lane_kernels_avx512();
const SpatialLaneKernelTable& spatial_lane_kernels_sse2();
const SpatialLaneKernelTable& spatial_lane_kernels_avx2();
const SpatialLaneKernelTable& spatial_lane_kernels_avx512();
const DriverLaneKernelTable& driver_lane_kernels_sse2();
const DriverLaneKernelTable& driver_lane_kernels_avx2();
const DriverLaneKernelTable& driver_lane_kernels_avx512();
#endif

namespace {

// The table of target t among one getter per instruction set: built into
// this binary and supported by this CPU (core/simd/simd_target.cpp).
template <class Table>
struct TablesByTarget {
  const Table& (*scalar)();
  const Table& (*sse2)();
  const Table& (*avx2)();
  const Table& (*avx512)();

  const Table& operator()(SimdTarget t) const {
    if (!simd_target_available(t))
      throw std::runtime_error(std::string("SIMD target ") + to_string(t) + " is not available here");
    switch (t) {
      case SimdTarget::sse2: return sse2();
      case SimdTarget::avx2: return avx2();
      case SimdTarget::avx512: return avx512();
      default: return scalar();
    }
  }
};

#if defined(FTCLAB_LANES_X86)
constexpr TablesByTarget<LaneKernelTable> kPlanar{&lane_kernels_scalar, &lane_kernels_sse2, &lane_kernels_avx2,
                                                  &lane_kernels_avx512};
constexpr TablesByTarget<SpatialLaneKernelTable> kSpatial{&spatial_lane_kernels_scalar, &spatial_lane_kernels_sse2,
                                                          &spatial_lane_kernels_avx2, &spatial_lane_kernels_avx512};
constexpr TablesByTarget<DriverLaneKernelTable> kDriver{&driver_lane_kernels_scalar, &driver_lane_kernels_sse2,
                                                        &driver_lane_kernels_avx2, &driver_lane_kernels_avx512};
#else
// Only the scalar target is available off x86.
constexpr TablesByTarget<LaneKernelTable> kPlanar{&lane_kernels_scalar, &lane_kernels_scalar, &lane_kernels_scalar,
                                                  &lane_kernels_scalar};
constexpr TablesByTarget<SpatialLaneKernelTable> kSpatial{&spatial_lane_kernels_scalar, &spatial_lane_kernels_scalar,
                                                          &spatial_lane_kernels_scalar, &spatial_lane_kernels_scalar};
constexpr TablesByTarget<DriverLaneKernelTable> kDriver{&driver_lane_kernels_scalar, &driver_lane_kernels_scalar,
                                                        &driver_lane_kernels_scalar, &driver_lane_kernels_scalar};
#endif

}  // namespace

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

const LaneKernelTable& lane_kernels(SimdTarget t) { return kPlanar(t); }

const SpatialLaneKernelTable& spatial_lane_kernels(SimdTarget t) { return kSpatial(t); }

const DriverLaneKernelTable& driver_lane_kernels(SimdTarget t) { return kDriver(t); }

}  // namespace ftclab
