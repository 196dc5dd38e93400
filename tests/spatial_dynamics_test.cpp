// The spatial free-floating dynamics against independent computations: the
// planar model (the paper's robot with parallel axes), a mass matrix from
// finite-difference Jacobians of forward kinematics, finite-difference
// Christoffel symbols, and recursive Newton-Euler.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/dynamics/dynamics.hpp"
#include "core/dynamics/spatial_dynamics.hpp"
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
  const DynamicsModel<2> pm(make_robot_model(RobotParams{}));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 20; ++trial) {
    VecX q(2), qd(2);
    q << u(rng), u(rng);
    qd << u(rng), u(rng);
    MatX M, C;
    reduced(sm, q, qd, M, C);
    Dims<2>::VecQ qp(3);
    qp << u(rng), q[0], q[1];  // the base angle does not matter
    BodyTrig<2> trig;
    body_trig<2>(qp, trig);
    Dims<2>::MatQ D;
    inertia_matrix<2>(pm, trig, D);
    Dims<2>::MatN Mp, Cp;
    reduced_inertia<2>(D, Mp);
    christoffel<2>(pm, trig, D, qd, Cp);
    EXPECT_LT(rel(M, Mp), 1e-13) << M << "\n" << Mp;
    EXPECT_LT(rel(C, Cp), 1e-13) << C << "\n" << Cp;
  }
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

INSTANTIATE_TEST_SUITE_P(ChainAndTree, SpatialRobots, ::testing::Values(0, 1));

}  // namespace
}  // namespace ftclab
