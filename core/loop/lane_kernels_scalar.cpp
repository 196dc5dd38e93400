// The lane kernels on T = double: a lone run's arithmetic, and the "scalar" target.
#include "core/loop/planar_lanes.hpp"

namespace ftclab {

const LaneKernelTable& lane_kernels_scalar() {
  static const LaneKernelTable table = lanes::make_lane_kernels<double>();
  return table;
}

}  // namespace ftclab
