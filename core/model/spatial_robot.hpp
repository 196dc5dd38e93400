// A spatial free-floating robot: a base body (6 DoF) and a kinematic tree of
// bodies on revolute joints, read from URDF (urdf_robot.cpp). Immutable once
// built and shared by every copy of a scenario and every thread.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/model/robot_params.hpp"

namespace ftclab {

// One rigid body after fixed joints are merged. Body 0 is the base; a parent
// always comes before its children.
struct SpatialBody {
  std::string name;  // the URDF link that moves with the joint
  int parent = -1;   // body index, -1 for the base
  int joint = -1;    // actuated joint, in robot.actuated_joints order; -1 for the base
  // The joint frame in the parent body's frame at q = 0; the body frame is the
  // joint frame rotated by q about `axis` (a unit vector in that frame).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double mass = 0.0;                                    // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        // mass centre in the body frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    // about the mass centre, body axes [kg m^2]
  std::vector<Eigen::Vector3d> ends;                    // points drawn from the frame origin (the robot view)
};

struct SpatialRobot {
  std::vector<SpatialBody> bodies;       // base first, topological order
  std::vector<std::string> joint_names;  // the actuated joints, in robot.actuated_joints order
  std::vector<int> body_of_joint;        // joint -> body
  std::vector<double> effort_limit;      // per joint [N m]; NaN where the URDF gives none
  std::vector<double> velocity_limit;    // per joint [rad/s]; NaN where the URDF gives none
  std::map<std::string, double> locked_positions;  // every movable joint not actuated -> where it is held
  // What was accepted but looks wrong (a raw link's unphysical inertia merged
  // into a physical body), one sentence each naming the link.
  std::vector<std::string> warnings;
  int n() const { return static_cast<int>(joint_names.size()); }
};

// The plant's robot: masses and inertias of the base and of each joint's body
// times the scale factors (link scales indexed by joint, as planar links are).
SpatialRobot scaled(const SpatialRobot& robot, const PlantScales& scales);

// Reads a URDF document. The root link is the base; the joints of
// `choice.actuated` (by default every revolute and continuous joint, in
// document order) are actuated; fixed joints, and movable joints that are not
// actuated (locked at their `choice.locked_positions`), merge their child into
// its parent. A floating or planar joint, an actuated prismatic one, a loop, a
// body the dynamics cannot use (no mass, an unphysical inertia), more than
// kMaxLinks actuated joints or a malformed or oversized document is a
// SpecError at `path` naming the joint or link; a mistake in `choice` is one
// at `choice_path` + "/actuated_joints" or "/locked_positions".
std::shared_ptr<const SpatialRobot> read_urdf(const std::string& xml, const std::string& path = "/robot/urdf",
                                              const UrdfJointChoice& choice = {},
                                              const std::string& choice_path = "/robot");

// Whether any joint has a limit (per joint, NaN where none).
inline bool has_limit(const std::vector<double>& per_joint) {
  for (double v : per_joint)
    if (v > 0) return true;
  return false;
}

inline constexpr std::size_t kMaxUrdfBytes = 4u << 20;  // a URDF document, at most
inline constexpr int kMaxUrdfLinks = 1000;              // links, fixed ones included

}  // namespace ftclab
