#include "core/model/robot_params.hpp"

#include "core/model/spatial_robot.hpp"

namespace ftclab {

int RobotParams::n() const { return spatial ? spatial->n() : static_cast<int>(links.size()); }

}  // namespace ftclab
