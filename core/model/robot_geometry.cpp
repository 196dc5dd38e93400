#include "core/model/robot_geometry.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "core/model/spatial_robot.hpp"

namespace ftclab {
namespace {

using json = nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json body_json(const SpatialBody& b) {
  const Eigen::Quaterniond q(b.rotation);
  json ends = json::array();
  for (const Eigen::Vector3d& e : b.ends) ends.push_back(vec(e));
  const bool base = b.parent < 0;
  return {{"name", b.name},
          {"parent", base ? json(nullptr) : json(b.parent)},
          {"joint", base ? json(nullptr) : json(b.joint)},
          {"mass", b.mass},
          {"com", vec(b.com)},
          {"origin", {{"xyz", vec(b.translation)}, {"quat", {q.w(), q.x(), q.y(), q.z()}}}},
          {"axis", base ? json(nullptr) : vec(b.axis)},
          {"ends", ends}};
}

}  // namespace

SpatialRobot planar_as_spatial(const RobotParams& p) {
  SpatialRobot r;
  SpatialBody base;
  base.name = "base";
  base.mass = p.base.mass;
  base.inertia = p.base.inertia * Eigen::Matrix3d::Identity();
  base.ends = {Eigen::Vector3d(p.base.joint_offset, 0, 0)};
  r.bodies.push_back(base);
  for (int i = 0; i < p.n(); ++i) {
    const LinkParams& l = p.links[i];
    SpatialBody b;
    b.name = "link" + std::to_string(i + 1);
    b.parent = i;
    b.joint = i;
    b.translation = Eigen::Vector3d(i == 0 ? p.base.joint_offset : p.links[i - 1].length, 0, 0);
    b.mass = l.mass;
    b.com = Eigen::Vector3d(l.com, 0, 0);
    b.inertia = l.inertia * Eigen::Matrix3d::Identity();
    b.ends = {Eigen::Vector3d(l.length, 0, 0)};
    r.bodies.push_back(b);
    r.joint_names.push_back("joint" + std::to_string(i + 1));
    r.body_of_joint.push_back(i + 1);
    r.effort_limit.push_back(NAN);
    r.velocity_limit.push_back(NAN);
  }
  return r;
}

json robot_geometry(const RobotParams& robot) {
  const SpatialRobot planar = robot.is_spatial() ? SpatialRobot{} : planar_as_spatial(robot);
  const SpatialRobot& r = robot.is_spatial() ? *robot.spatial : planar;
  json bodies = json::array();
  for (const SpatialBody& b : r.bodies) bodies.push_back(body_json(b));
  const auto limits = [&](const std::vector<double>& v) {  // a URDF's limits, null where none
    json out = json::array();
    for (int j = 0; j < robot.n(); ++j) out.push_back(std::isnan(v[j]) ? json(nullptr) : json(v[j]));
    return out;
  };
  return {{"kind", robot.is_spatial() ? "spatial" : "planar"},
          {"joints", r.joint_names},
          {"effort_limit", limits(r.effort_limit)},
          {"velocity_limit", limits(r.velocity_limit)},
          {"locked_positions", r.locked_positions},
          {"warnings", r.warnings},
          {"bodies", bodies}};
}

}  // namespace ftclab
