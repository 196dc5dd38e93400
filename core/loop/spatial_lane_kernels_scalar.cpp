// The spatial lane kernels on T = double: a lone run's arithmetic, and the "scalar" target.
#include "core/loop/spatial_lane_kernels.hpp"

namespace ftclab {

const SpatialLaneKernelTable& spatial_lane_kernels_scalar() {
  static const SpatialLaneKernelTable table = lanes::make_spatial_lane_kernels<double>();
  return table;
}

}  // namespace ftclab
