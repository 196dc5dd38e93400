// The robot of a scenario as its document gives it: a planar base and links, or
// a URDF. The scenario (core/scenario/scenario.hpp) holds one; the model
// (robot_model.hpp, spatial_robot.hpp) is built from it.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/model/max_links.hpp"

namespace ftclab {

struct BaseParams {
  double mass = 40.0;         // m0 [kg]
  double inertia = 34.0;      // J0 about the base mass centre [kg m^2]
  double joint_offset = 1.0;  // a0: distance from base mass centre to joint 1 [m]
};

struct LinkParams {
  double length = 3.0;   // l_i [m]
  double mass = 3.0;     // m_i [kg]
  double inertia = 1.0;  // J_i about the link's own mass centre [kg m^2]
  double com = 1.5;      // c_i: joint to mass centre along the link [m] (JSON default l_i/2)
};

struct SpatialRobot;  // core/model/spatial_robot.hpp

// Which joints of a URDF the controller drives, and where the others stay.
struct UrdfJointChoice {
  // In the controller's order; empty: every revolute and continuous joint, in
  // document order. Any other movable joint is locked.
  std::vector<std::string> actuated;
  std::map<std::string, double> locked_positions;  // joint -> position [rad or m]; absent: 0
};

inline constexpr int kMaxLockedJoints = 1000;  // robot.locked_positions entries (a URDF's movable joints, at most)

// A planar robot (base and links), or a spatial one given as URDF: then
// `urdf` holds the document and `spatial` the robot read from it (shared by
// every copy of the scenario), and base and links are unused.
struct RobotParams {
  BaseParams base;
  std::vector<LinkParams> links{LinkParams{}, LinkParams{}};
  std::string urdf;
  UrdfJointChoice urdf_joints;
  std::shared_ptr<const SpatialRobot> spatial;
  bool is_spatial() const { return spatial != nullptr; }
  int n() const;  // joints
};

// The true plant is the nominal robot with these factors on masses and inertias.
struct PlantScales {
  double base_mass_scale = 1.0;
  double base_inertia_scale = 1.0;
  std::vector<double> link_mass_scale{1.0, 1.0};
  std::vector<double> link_inertia_scale{1.0, 1.0};
};

}  // namespace ftclab
