#include "core/model/robot_model.hpp"

namespace ftclab {

RobotModel make_robot_model(const RobotParams& robot) {
  PlantScales ones;
  ones.link_mass_scale.assign(robot.n(), 1.0);
  ones.link_inertia_scale.assign(robot.n(), 1.0);
  return make_robot_model(robot, ones);
}

RobotModel make_robot_model(const RobotParams& robot, const PlantScales& scales) {
  const int n = robot.n();
  const int q = n + 1;
  RobotModel model;
  model.n = n;
  model.mass.resize(q);
  model.J.resize(q);
  model.mass(0) = robot.base.mass * scales.base_mass_scale;
  model.J(0) = robot.base.inertia * scales.base_inertia_scale;
  for (int i = 1; i <= n; ++i) {
    const LinkParams& link = robot.links[i - 1];
    model.mass(i) = link.mass * scales.link_mass_scale.at(i - 1);
    model.J(i) = link.inertia * scales.link_inertia_scale.at(i - 1);
  }

  // p_i = sum_k L_ik u(phi_k): the base centre is the origin of the chain,
  // joint 1 sits a0 along the base, each link adds its full length until body i.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(q, q);
  for (int i = 1; i <= n; ++i) {
    L(i, 0) = robot.base.joint_offset;
    for (int k = 1; k < i; ++k) L(i, k) = robot.links[k - 1].length;
    L(i, i) = robot.links[i - 1].com;
  }
  const Eigen::RowVectorXd mean_row = (model.mass.transpose() * L) / model.mass.sum();
  const Eigen::MatrixXd W = L.rowwise() - mean_row;
  model.G = W.transpose() * model.mass.asDiagonal() * W;
  return model;
}

}  // namespace ftclab
