// The spatial free-floating dynamics against independent computations: the
// planar model (the paper's robot with parallel axes), a mass matrix from
// finite-difference Jacobians of forward kinematics, finite-difference
// Christoffel symbols, and recursive Newton-Euler.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/dynamics/spatial_dynamics.hpp"
#include "core/loop/spatial_plant.hpp"
#include "tests/planar_eval.hpp"
#include "core/model/robot_model.hpp"
#include "tests/spatial_robots.hpp"

namespace ftclab {
namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
constexpr int Dyn = Eigen::Dynamic;

double rel(const MatX& a, const MatX& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

// M and C of the reduced model at (q, qd).
void reduced(const SpatialModel<Dyn>& m, const VecX& q, const VecX& qd, MatX& M, MatX& C) {
  SpatialKinematics<Dyn> k;
  spatial_kinematics<Dyn>(m, q, k);
  Dims<Dyn>::MatN Mf, Cf;
  spatial_reduced_model<Dyn>(m, k, qd, Mf, Cf);
  M = Mf;
  C = Cf;
}

MatX reduced_inertia_at(const SpatialModel<Dyn>& m, const VecX& q) {
  MatX M, C;
  reduced(m, q, VecX::Zero(q.size()), M, C);
  return M;
}

// World poses of every body for a base pose (Rb, pb) and joint angles q,
// composed with Eigen's AngleAxis, independently of the kernels.
void forward_kinematics(const SpatialRobot& r, const Eigen::Matrix3d& Rb, const Eigen::Vector3d& pb, const VecX& q,
                        std::vector<Eigen::Matrix3d>& R, std::vector<Eigen::Vector3d>& p) {
  R.assign(r.bodies.size(), Rb);
  p.assign(r.bodies.size(), pb);
  for (std::size_t b = 1; b < r.bodies.size(); ++b) {
    const SpatialBody& s = r.bodies[b];
    R[b] = R[s.parent] * s.rotation * Eigen::AngleAxisd(q[s.joint], s.axis).toRotationMatrix();
    p[b] = p[s.parent] + R[s.parent] * s.translation;
  }
}

Eigen::Vector3d vee(const Eigen::Matrix3d& W) { return {W(2, 1), W(0, 2), W(1, 0)}; }

// H = sum_i J_i^T M_i J_i with each body's mass-centre velocity and angular
// velocity Jacobians by central differences of forward kinematics, the base
// moved by its body twist; then the Schur complement on the base block.
MatX reduced_inertia_by_jacobians(const SpatialRobot& r, const VecX& q) {
  const int n = r.n();
  const int nv = 6 + n;
  const double h = 1e-6;
  MatX H = MatX::Zero(nv, nv);
  std::vector<Eigen::Matrix3d> Rp, Rm;
  std::vector<Eigen::Vector3d> pp, pm;
  std::vector<MatX> Jv(r.bodies.size(), MatX::Zero(3, nv)), Jw(r.bodies.size(), MatX::Zero(3, nv));
  std::vector<Eigen::Matrix3d> R0;
  std::vector<Eigen::Vector3d> p0;
  forward_kinematics(r, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q, R0, p0);
  for (int c = 0; c < nv; ++c) {
    auto pose = [&](double s, std::vector<Eigen::Matrix3d>& R, std::vector<Eigen::Vector3d>& p) {
      Eigen::Vector3d dtheta = Eigen::Vector3d::Zero(), dr = Eigen::Vector3d::Zero();
      VecX qq = q;
      if (c < 3) dtheta[c] = s;
      else if (c < 6) dr[c - 3] = s;
      else qq[c - 6] += s;
      const Eigen::Matrix3d Rb = dtheta.isZero() ? Eigen::Matrix3d::Identity()
                                                 : Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized()).toRotationMatrix();
      forward_kinematics(r, Rb, dr, qq, R, p);
    };
    pose(h, Rp, pp);
    pose(-h, Rm, pm);
    for (std::size_t b = 0; b < r.bodies.size(); ++b) {
      const Eigen::Vector3d cp = pp[b] + Rp[b] * r.bodies[b].com, cm = pm[b] + Rm[b] * r.bodies[b].com;
      Jv[b].col(c) = (cp - cm) / (2 * h);
      Jw[b].col(c) = vee((Rp[b] - Rm[b]) / (2 * h) * R0[b].transpose());
    }
  }
  for (std::size_t b = 0; b < r.bodies.size(); ++b) {
    const Eigen::Matrix3d Iw = R0[b] * r.bodies[b].inertia * R0[b].transpose();
    H += r.bodies[b].mass * Jv[b].transpose() * Jv[b] + Jw[b].transpose() * Iw * Jw[b];
  }
  const MatX A = H.topLeftCorner(6, 6), B = H.topRightCorner(6, n);
  return H.bottomRightCorner(n, n) - B.transpose() * A.ldlt().solve(B);
}

TEST(SpatialDynamics, PaperRobotWithParallelAxesEqualsThePlanarModel) {
  const SpatialRobot spatial = planar_as_spatial(RobotParams{});
  const SpatialModel<Dyn> sm(spatial);
  const auto pm = planar_eval::model_of<2>(make_robot_model(RobotParams{}));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 20; ++trial) {
    VecX q(2), qd(2);
    q << u(rng), u(rng);
    qd << u(rng), u(rng);
    MatX M, C;
    reduced(sm, q, qd, M, C);
    const Eigen::Vector3d qp(u(rng), q[0], q[1]);  // the base angle does not matter
    const Eigen::Vector3d dqp(0.0, qd[0], qd[1]);
    const planar_eval::Eval e = planar_eval::evaluate(pm, qp, dqp);
    const MatX Mp = e.M, Cp = e.C;
    EXPECT_LT(rel(M, Mp), 1e-13) << M << "\n" << Mp;
    EXPECT_LT(rel(C, Cp), 1e-13) << C << "\n" << Cp;
  }
}

// The fixed sizes N = 1, 2, 3 (what dispatch_links runs for small robots)
// give the dynamic-size kernels' M, C and accelerations.
template <int N>
void expect_fixed_size_equals_dynamic(const SpatialRobot& r) {
  const SpatialModel<N> fm(r);
  const SpatialModel<Dyn> dm(r);
  typename Dims<N>::VecN q, qd, tau;
  q.resize(N);
  qd.resize(N);
  tau.resize(N);
  for (int i = 0; i < N; ++i) q[i] = 0.4 * i - 0.7, qd[i] = 0.3 - 0.2 * i, tau[i] = 1.0 + i;
  const VecX qx = q, qdx = qd, taux = tau;
  SpatialKinematics<N> fk;
  SpatialKinematics<Dyn> dk;
  spatial_kinematics<N>(fm, q, fk);
  spatial_kinematics<Dyn>(dm, qx, dk);
  typename Dims<N>::MatN fM, fC;
  Dims<Dyn>::MatN dM, dC;
  spatial_reduced_model<N>(fm, fk, qd, fM, fC);
  spatial_reduced_model<Dyn>(dm, dk, qdx, dM, dC);
  EXPECT_LT(rel(MatX(fM), MatX(dM)), 1e-14) << N;
  EXPECT_LT(rel(MatX(fC), MatX(dC)), 1e-14) << N;
  const Vec6 nu = zero_momentum_twist<N>(fm, fk, qd);
  SpatialScratch<N> fws;
  SpatialScratch<Dyn> dws;
  fws.kin = fk;
  dws.kin = dk;
  typename SpatialDims<N>::VecV fa;
  SpatialDims<Dyn>::VecV da;
  spatial_accelerations<N>(fm, nu, qd, tau, fws, fa);
  spatial_accelerations<Dyn>(dm, nu, qdx, taux, dws, da);
  EXPECT_LT((VecX(fa) - VecX(da)).norm(), 1e-12 * VecX(da).norm()) << N;
}

TEST(SpatialDynamics, FixedSizesEqualTheDynamicSize) {
  expect_fixed_size_equals_dynamic<1>(random_chain(1, 31));
  expect_fixed_size_equals_dynamic<2>(random_tree(2, 32));
  expect_fixed_size_equals_dynamic<3>(random_tree(3, 33));
}

class SpatialRobots : public ::testing::TestWithParam<int> {};

SpatialRobot robot_for(int which) { return which == 0 ? random_chain(7, 11) : random_tree(6, 23); }

TEST_P(SpatialRobots, ReducedInertiaMatchesJacobiansOfForwardKinematics) {
  const SpatialRobot r = robot_for(GetParam());
  const SpatialModel<Dyn> m(r);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int trial = 0; trial < 5; ++trial) {
    VecX q(r.n());
    for (int i = 0; i < r.n(); ++i) q[i] = u(rng);
    EXPECT_LT(rel(reduced_inertia_at(m, q), reduced_inertia_by_jacobians(r, q)), 1e-8);
  }
}

TEST_P(SpatialRobots, ChristoffelMatrixMatchesFiniteDifferencesAndIsConsistent) {
  const SpatialRobot r = robot_for(GetParam());
  const SpatialModel<Dyn> m(r);
  const int n = r.n();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 5; ++trial) {
    VecX q(n), qd(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng);
    MatX M, C;
    reduced(m, q, qd, M, C);
    // Christoffel symbols from central differences of M.
    const double h = 1e-6;
    std::vector<MatX> dM(n);
    for (int k = 0; k < n; ++k) {
      VecX qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      dM[k] = (reduced_inertia_at(m, qp) - reduced_inertia_at(m, qm)) / (2 * h);
    }
    MatX Cfd = MatX::Zero(n, n), Mdot = MatX::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) Cfd(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd[k];
    for (int k = 0; k < n; ++k) Mdot += dM[k] * qd[k];
    EXPECT_LT(rel(C, Cfd), 1e-7);
    // Mdot - 2C skew-symmetric, with Mdot from the differences.
    const MatX S = Mdot - 2 * C;
    EXPECT_LT((S + S.transpose()).norm(), 1e-7 * std::max(1.0, C.norm()));
    // C qd equals the reduced bias of the full equations at zero momentum.
    SpatialKinematics<Dyn> k;
    spatial_kinematics<Dyn>(m, q, k);
    const Vec6 nu_b = zero_momentum_twist<Dyn>(m, k, qd);
    SpatialDims<Dyn>::VecV c;
    spatial_bias<Dyn>(m, k, nu_b, qd, c);
    SpatialDims<Dyn>::MatV H;
    spatial_mass_matrix<Dyn>(m, k, H);
    const MatX A = H.topLeftCorner(6, 6), B = H.topRightCorner(6, n);
    const VecX cstar = c.tail(n) - B.transpose() * A.ldlt().solve(c.head<6>());
    EXPECT_LT((C * qd - cstar).norm(), 1e-10 * std::max(1.0, cstar.norm()));
    EXPECT_LT(spatial_momentum<Dyn>(m, k, nu_b, qd).norm(), 1e-12 * std::max(1.0, H.norm() * qd.norm()));
  }
}

// The plant integrated by its own RK4 (the simulator's scheme, written again
// here): x and v advance by dt under joint torques tau(t, x, v).
using Plant = SpatialPlant<Dyn>;
struct Motion {
  Plant::Pos x;
  Plant::Vel v;
};

template <class Torque>
void rk4_step(Plant& p, Motion& m, double t, double dt, Torque torque) {
  const auto rates = [&](double at, const Motion& s, Motion& d) {
    const Dims<Dyn>::VecN tau = torque(at, s);
    p.accelerations(s.x, s.v, tau, false, d.v);
    Plant::position_rate(s.x, s.v, d.x);
  };
  Motion k1, k2, k3, k4, s;
  rates(t, m, k1);
  s = {m.x + 0.5 * dt * k1.x, m.v + 0.5 * dt * k1.v};
  rates(t + 0.5 * dt, s, k2);
  s = {m.x + 0.5 * dt * k2.x, m.v + 0.5 * dt * k2.v};
  rates(t + 0.5 * dt, s, k3);
  s = {m.x + dt * k3.x, m.v + dt * k3.v};
  rates(t + dt, s, k4);
  m.x += dt / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
  m.v += dt / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
  Plant::normalize(m.x);
}

Scenario scenario_of(const SpatialRobot& r, unsigned seed) {
  Scenario s;
  const int n = r.n();
  s.robot.spatial = std::make_shared<const SpatialRobot>(r);
  s.robot.links.clear();
  s.plant.link_mass_scale.assign(n, 1.0);
  s.plant.link_inertia_scale.assign(n, 1.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  s.initial.base_angle = 0.3;
  s.initial.joint_angles.resize(n);
  s.initial.joint_rates.resize(n);
  for (int i = 0; i < n; ++i) s.initial.joint_angles[i] = 2 * u(rng), s.initial.joint_rates[i] = 0.5 * u(rng);
  return s;
}

Motion start(Plant& p, const Scenario& s) {
  Motion m;
  p.initial(s, m.x, m.v);
  return m;
}

TEST_P(SpatialRobots, MomentumIsConservedUnderJointTorques) {
  const Scenario s = scenario_of(robot_for(GetParam()), 9);
  const int n = s.n();
  Plant p(s, true);
  Motion m = start(p, s);
  EXPECT_LT(p.world_momentum(m.x, m.v).norm(), 1e-12 * (1 + m.v.norm()));  // zero at t = 0
  m.v.head<6>() << 0.05, -0.02, 0.03, 0.1, 0.0, -0.05;  // and any momentum stays what it is
  const Vec6 h0 = p.world_momentum(m.x, m.v);
  const auto torque = [&](double t, const Motion& at) {
    Dims<Dyn>::VecN tau(n);
    for (int i = 0; i < n; ++i) tau[i] = 2.0 * std::sin((0.5 + 0.3 * i) * t + i) - 3.0 * at.v[6 + i];
    return tau;
  };
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    rk4_step(p, m, k * 1e-3, 1e-3, torque);
    if (k % 100 == 99) worst = std::max(worst, (p.world_momentum(m.x, m.v) - h0).norm() / h0.norm());
  }
  EXPECT_LT(worst, 1e-10);
}

TEST_P(SpatialRobots, EnergyIsConservedWithoutTorques) {
  const Scenario s = scenario_of(robot_for(GetParam()), 4);
  Plant p(s, true);
  Motion m = start(p, s);
  const double e0 = p.energy(m.x, m.v);
  const auto none = [&](double, const Motion&) { return Dims<Dyn>::VecN::Zero(s.n()).eval(); };
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    rk4_step(p, m, k * 1e-3, 1e-3, none);
    if (k % 100 == 99) worst = std::max(worst, std::abs(p.energy(m.x, m.v) - e0) / e0);
  }
  EXPECT_LT(worst, 1e-10);
}

TEST_P(SpatialRobots, Rk4ConvergesWithOrderFour) {
  const Scenario s = scenario_of(robot_for(GetParam()), 2);
  const int n = s.n();
  const auto torque = [&](double t, const Motion&) {
    Dims<Dyn>::VecN tau(n);
    for (int i = 0; i < n; ++i) tau[i] = std::sin(t + i);
    return tau;
  };
  const auto final_state = [&](int steps) {
    Plant p(s, true);
    Motion m = start(p, s);
    const double dt = 2.0 / steps;
    for (int k = 0; k < steps; ++k) rk4_step(p, m, k * dt, dt, torque);
    Eigen::VectorXd out(m.x.size() + m.v.size());
    out << m.x, m.v;
    return out;
  };
  const Eigen::VectorXd reference = final_state(1600);
  const double e1 = (final_state(50) - reference).norm(), e2 = (final_state(100) - reference).norm(),
               e3 = (final_state(200) - reference).norm();
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.3);
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.3);
}

INSTANTIATE_TEST_SUITE_P(ChainAndTree, SpatialRobots, ::testing::Values(0, 1));

}  // namespace
}  // namespace ftclab
