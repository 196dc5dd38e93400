// The robot's geometry for the results page's robot view (docs/web.md): the
// bodies, their joints and where to draw them, planar or spatial alike.
#pragma once

#include <nlohmann/json.hpp>

#include "core/model/robot_params.hpp"
#include "core/model/spatial_robot.hpp"

namespace ftclab {

// The planar robot as a spatial one: all axes along z, the base frame at the
// base's mass centre, joint 1 at a0 along x, each link along its x axis.
SpatialRobot planar_as_spatial(const RobotParams& planar);

// {"kind": "planar"|"spatial", "joints": [names], "effort_limit": [N m or
// null, per joint], "bodies": [{name, parent,
// joint, mass, com, origin {xyz, quat [w,x,y,z]}, axis, ends}]}: body 0 is the
// base; a body's frame is its parent's, then origin, then a rotation about
// axis by its joint's angle. A planar robot is the same with every axis z.
nlohmann::json robot_geometry(const RobotParams& robot);

}  // namespace ftclab
