// Spatial robots for the tests, built in code: random chains and trees with
// rotated joint frames (the planar robot: planar_as_spatial).
#pragma once

#include <Eigen/Geometry>
#include <random>

#include "core/model/robot_geometry.hpp"  // planar_as_spatial
#include "core/model/spatial_robot.hpp"

namespace ftclab {

// A random physical body: mass in [1, 10], a rotated diagonal inertia whose
// principal moments satisfy the triangle inequality.
inline void random_mass(SpatialBody& b, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.2, 1.0), s(-1, 1);
  b.mass = 1 + 9 * u(rng);
  const double a = u(rng), c = u(rng);
  const Eigen::Vector3d moments(a, c, 0.5 * (a + c) + 0.4 * std::abs(a - c) * s(rng));
  const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  b.inertia = R * moments.asDiagonal() * R.transpose();
  b.com = Eigen::Vector3d(s(rng), s(rng), s(rng)) * 0.3;
}

// n bodies; parent(b) = b - 1 for a chain, a random earlier body for a tree.
inline SpatialRobot random_robot(int n, unsigned seed, bool tree) {
  std::mt19937_64 rng(seed);
  std::srand(seed);  // Quaterniond::UnitRandom draws from rand()
  std::uniform_real_distribution<double> s(-1, 1);
  SpatialRobot r;
  SpatialBody base;
  base.name = "base";
  random_mass(base, rng);
  base.mass *= 30;
  base.inertia *= 30;
  r.bodies.push_back(base);
  for (int i = 0; i < n; ++i) {
    SpatialBody b;
    b.name = "body" + std::to_string(i + 1);
    b.parent = tree && i > 0 ? static_cast<int>(rng() % (i + 1)) : i;
    b.joint = tree ? n - 1 - i : i;  // a tree's joints listed in another order than its bodies
    b.rotation = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    b.translation = Eigen::Vector3d(s(rng), s(rng), s(rng));
    b.axis = Eigen::Vector3d(s(rng), s(rng), s(rng)).normalized();
    random_mass(b, rng);
    r.bodies.push_back(b);
  }
  r.body_of_joint.assign(n, -1);
  for (int b = 1; b <= n; ++b) r.body_of_joint[r.bodies[b].joint] = b;
  for (int j = 0; j < n; ++j) r.joint_names.push_back("joint" + std::to_string(j + 1));
  r.effort_limit.assign(n, NAN);
  return r;
}

inline SpatialRobot random_chain(int n, unsigned seed) { return random_robot(n, seed, false); }
inline SpatialRobot random_tree(int n, unsigned seed) { return random_robot(n, seed, true); }

}  // namespace ftclab
