// The robot's geometry for the results page's robot view (docs/web.md): the
// bodies, their joints and where to draw them, planar or spatial alike.
#pragma once

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"

namespace ftclab {

// {"kind": "planar"|"spatial", "joints": [names], "effort_limit": [N m or
// null, per joint], "bodies": [{name, parent,
// joint, mass, com, origin {xyz, quat [w,x,y,z]}, axis, ends}]}: body 0 is the
// base; a body's frame is its parent's, then origin, then a rotation about
// axis by its joint's angle. A planar robot is the same with every axis z.
nlohmann::json robot_geometry(const RobotParams& robot);

}  // namespace ftclab
