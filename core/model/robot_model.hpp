// Immutable mass properties of a planar free-floating robot, precomputed for
// the dynamics kernels and shared by all threads (model vs workspace).
#pragma once

#include <Eigen/Core>

#include "core/model/robot_params.hpp"

namespace ftclab {

struct RobotModel {
  int n = 0;  // links; bodies are 0 (base) .. n
  // G = W^T diag(m) W, (n+1) x (n+1): W is the body-position matrix L with the
  // mass-weighted mean row removed (system mass centre fixed).
  Eigen::MatrixXd G;
  Eigen::VectorXd J;     // body inertias about their mass centres, n+1
  Eigen::VectorXd mass;  // body masses, n+1
};

// The nominal model of `robot`, with optional scale factors on masses and
// inertias (the true plant uses plant.*_scale; controllers use the nominal).
// The scale vectors must have one entry per link.
RobotModel make_robot_model(const RobotParams& robot);
RobotModel make_robot_model(const RobotParams& robot, const PlantScales& scales);

}  // namespace ftclab
