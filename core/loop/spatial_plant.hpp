// The spatial free-floating plant on Eigen: the initial state, pose and
// invariants of a spatial run (the lane driver, core/loop/lane_simulate.cpp)
// and the reference the lane plant (spatial_lane_plant.hpp) is tested against.
// Positions (r, Q, q): the base origin in the world [m], the base attitude as a
// unit quaternion (w, x, y, z), the joint angles. Velocities (nu_b, qdot): the
// base twist in base axes (omega; velocity of the base origin) and the joint
// rates. rdot = R(Q) v_b, Qdot = 1/2 Q (0, omega_b); the accelerations from
// spatial_dynamics.hpp. The controller sees the nominal reduced model.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/dynamics/spatial_dynamics.hpp"
#include "core/model/spatial_robot.hpp"
#include "core/scenario/scenario.hpp"

namespace ftclab {

// The base's rotation angle from the world axes, in [-pi, pi], from its
// quaternion (w, x, y, z): negative when the rotation axis points below the
// x-y plane, so that a rotation about z is theta0 of the planar model.
inline double spatial_base_angle(const double* quat) {
  const double w = quat[0];
  const double angle = 2.0 * std::atan2(std::sqrt(quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]), std::abs(w));
  return (w < 0 ? -quat[3] : quat[3]) < 0 ? -angle : angle;
}

// The pose columns' values (SpatialPlant::pose_columns) from positions (r, Q, q).
inline void spatial_pose_values(const double* x, double* out) {
  for (int i = 0; i < 4; ++i) out[i] = x[3 + i];
  for (int i = 0; i < 3; ++i) out[4 + i] = x[i];
}

template <int N>
class SpatialPlant {
 public:
  using D = Dims<N>;
  using SD = SpatialDims<N>;
  using Pos = typename SD::VecP;
  using Vel = typename SD::VecV;
  static constexpr int kQuat = 3;    // Pos: r (0..2), Q (3..6), q (7..)
  static constexpr int kJoints = 7;

  SpatialPlant(const Scenario& s, bool exact_measurement)
      : n_(s.n()), plant_(scaled(*s.robot.spatial, s.plant)), nominal_(*s.robot.spatial) {
    auto all_one = [](const std::vector<double>& v) { return std::all_of(v.begin(), v.end(), [](double x) { return x == 1.0; }); };
    // Exact sensors on the nominal plant: the controller's kinematics are the plant's.
    share_kinematics_ = exact_measurement && s.plant.base_mass_scale == 1.0 && s.plant.base_inertia_scale == 1.0 &&
                        all_one(s.plant.link_mass_scale) && all_one(s.plant.link_inertia_scale);
  }

  // The base turned by base_angle about its z axis, the system's mass centre
  // at the world origin, joint rates as given and the base twist that makes
  // the total momentum zero.
  void initial(const Scenario& s, Pos& x, Vel& v) {
    x.resize(n() + 7);
    v.resize(n() + 6);
    for (int i = 0; i < n(); ++i) {
      x[kJoints + i] = s.initial.joint_angles[i];
      v[6 + i] = s.initial.joint_rates[i];
    }
    const double h = 0.5 * s.initial.base_angle;
    x.template segment<4>(kQuat) << std::cos(h), 0.0, 0.0, std::sin(h);
    spatial_kinematics<N>(plant_, x.tail(n()), ws_.kin);
    x.template head<3>() = -(rotation(x) * mass_centre(ws_.kin));
    v.template head<6>() = zero_momentum_twist<N>(plant_, ws_.kin, v.tail(n()));
  }

  void controller_model(const Pos&, const typename D::VecN& qr, const typename D::VecN& dqr, typename D::MatN& M,
                        typename D::MatN& C) {
    SpatialKinematics<N>& k = share_kinematics_ ? ws_.kin : nominal_kin_;
    spatial_kinematics<N>(nominal_, qr, k);
    spatial_reduced_model<N>(nominal_, k, dqr, M, C);
  }

  // `after_control`: controller_model ran at this state just before.
  void accelerations(const Pos& x, const Vel& v, const typename D::VecN& joint_torque, bool after_control, Vel& a) {
    if (!(after_control && share_kinematics_)) spatial_kinematics<N>(plant_, x.tail(n()), ws_.kin);
    spatial_accelerations<N>(plant_, v.template head<6>(), v.tail(n()), joint_torque, ws_, a);
  }

  static void position_rate(const Pos& x, const Vel& v, Pos& rate) {
    rate.resize(x.size());
    const Eigen::Vector3d w = v.template head<3>();
    const double qw = x[kQuat];
    const Eigen::Vector3d qv = x.template segment<3>(kQuat + 1);
    rate.template head<3>() = rotation(x) * v.template segment<3>(3);
    rate[kQuat] = -0.5 * qv.dot(w);
    rate.template segment<3>(kQuat + 1) = 0.5 * (qw * w + qv.cross(w));
    rate.tail(x.size() - kJoints) = v.tail(v.size() - 6);
  }

  // RK4 keeps |Q| = 1 only to its order: renormalised after each step.
  static void normalize(Pos& x) { x.template segment<4>(kQuat).normalize(); }

  static std::vector<std::string> pose_columns() {
    return {"base_qw", "base_qx", "base_qy", "base_qz", "base_x", "base_y", "base_z"};
  }
  // Kinetic energy and the total momentum in world axes about the world
  // origin (angular; linear), for the invariant tests.
  double energy(const Pos& x, const Vel& v) {
    spatial_kinematics<N>(plant_, x.tail(n()), ws_.kin);
    spatial_mass_matrix<N>(plant_, ws_.kin, ws_.H);
    return 0.5 * v.dot(ws_.H * v);
  }
  Vec6 world_momentum(const Pos& x, const Vel& v) {
    spatial_kinematics<N>(plant_, x.tail(n()), ws_.kin);
    const Vec6 h = spatial_momentum<N>(plant_, ws_.kin, v.template head<6>(), v.tail(n()));
    const Eigen::Matrix3d R = rotation(x);
    Vec6 out;
    out.template tail<3>() = R * h.template tail<3>();
    out.template head<3>() = R * h.template head<3>() + x.template head<3>().cross(out.template tail<3>());
    return out;
  }

 private:
  static Eigen::Matrix3d rotation(const Pos& x) {
    return Eigen::Quaterniond(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]).normalized().toRotationMatrix();
  }
  // The system's mass centre in base coordinates, from the composite
  // inertia's upper-right block m [c]x.
  Eigen::Vector3d mass_centre(const SpatialKinematics<N>& k) const {
    const Mat6& I = k.Ic[0];
    const double m = I(3, 3);
    return Eigen::Vector3d(I(2, 4), I(0, 5), I(1, 3)) / m;
  }
  int n() const {
    if constexpr (D::kDynamic) return n_;
    else return N;
  }

  int n_;
  SpatialModel<N> plant_, nominal_;
  bool share_kinematics_ = false;
  SpatialScratch<N> ws_;
  SpatialKinematics<N> nominal_kin_;
};

}  // namespace ftclab
