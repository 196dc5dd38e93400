// The driver's lane kernels on T = double: a lone run's arithmetic, and the "scalar" target.
#include "core/loop/driver_lane_kernels.hpp"

namespace ftclab {

const DriverLaneKernelTable& driver_lane_kernels_scalar() {
  static const DriverLaneKernelTable table = lanes::make_driver_lane_kernels<double>();
  return table;
}

}  // namespace ftclab
