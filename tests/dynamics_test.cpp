// Dynamics of the free-floating robot against reference values, invariants
// and independent computations (kinetic energy from body velocities, finite
// differences of M).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "tests/planar_eval.hpp"

namespace ftclab {
namespace {

using planar_eval::accelerations;
using planar_eval::Eval;
using planar_eval::evaluate;
using planar_eval::model_of;
using RunTimeModel = lanes::Model<double, kRuntimeLinks>;

RobotParams robot_with_links(int n) {
  RobotParams r;
  r.links.clear();
  for (int i = 0; i < n; ++i) {
    LinkParams l;
    l.length = 1.0 + 0.5 * i;
    l.mass = 2.0 + i;
    l.inertia = 0.5 + 0.25 * i;
    l.com = 0.4 * l.length;
    r.links.push_back(l);
  }
  return r;
}

Eigen::MatrixXd reduced_at(const RunTimeModel& dm, const Eigen::VectorXd& q) {
  return evaluate(dm, q, Eigen::VectorXd::Zero(q.size())).M;
}

TEST(Dynamics, PaperRobotReferenceValues) {
  const auto dm = model_of<2>(make_robot_model(RobotParams{}));
  Eval e = evaluate(dm, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::Zero());
  Eigen::MatrixXd D = e.D, M = e.M;
  Eigen::Matrix3d D_ref;
  D_ref << 132.978261, 78.108696, 23.402174, 78.108696, 62.456522, 19.489130, 23.402174, 19.489130, 7.309783;
  EXPECT_LT((D - D_ref).cwiseAbs().maxCoeff(), 1e-6);
  Eigen::Matrix2d M_ref;
  M_ref << 16.577080, 5.743175, 5.743175, 3.191352;
  EXPECT_LT((M - M_ref).cwiseAbs().maxCoeff(), 1e-6);

  M = evaluate(dm, Eigen::Vector3d(0, M_PI / 2, -M_PI / 3), Eigen::Vector3d::Zero()).M;
  M_ref << 20.361606, 4.041010, 4.041010, 4.382193;
  EXPECT_LT((M - M_ref).cwiseAbs().maxCoeff(), 1e-6);
}

// 2T computed from the body velocities about the fixed system mass centre,
// without G: positions p_i = sum_k L_ik u(phi_k) minus the mass-weighted mean.
double twice_kinetic_energy_from_bodies(const RobotParams& r, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  const int nq = r.n() + 1;
  std::vector<double> m(nq), J(nq);
  m[0] = r.base.mass;
  J[0] = r.base.inertia;
  for (int i = 1; i < nq; ++i) {
    m[i] = r.links[i - 1].mass;
    J[i] = r.links[i - 1].inertia;
  }
  Eigen::VectorXd phi(nq), dphi(nq);
  double a = 0, w = 0;
  for (int k = 0; k < nq; ++k) {
    a += q[k];
    w += dq[k];
    phi[k] = a;
    dphi[k] = w;
  }
  // Velocity of each body's mass centre in the frame of the base centre.
  std::vector<Eigen::Vector2d> v(nq, Eigen::Vector2d::Zero());
  for (int i = 1; i < nq; ++i) {
    auto du = [&](int k) -> Eigen::Vector2d { return Eigen::Vector2d(-std::cos(phi[k]), -std::sin(phi[k])) * dphi[k]; };
    v[i] += r.base.joint_offset * du(0);
    for (int k = 1; k < i; ++k) v[i] += r.links[k - 1].length * du(k);
    v[i] += r.links[i - 1].com * du(i);
  }
  Eigen::Vector2d vc = Eigen::Vector2d::Zero();
  double mt = 0;
  for (int i = 0; i < nq; ++i) {
    vc += m[i] * v[i];
    mt += m[i];
  }
  vc /= mt;
  double two_t = 0;
  for (int i = 0; i < nq; ++i) two_t += m[i] * (v[i] - vc).squaredNorm() + J[i] * dphi[i] * dphi[i];
  return two_t;
}

class DynamicsForLinks : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    robot = GetParam() == 2 ? RobotParams{} : robot_with_links(GetParam());
    dm = model_of<kRuntimeLinks>(make_robot_model(robot));
  }
  Eigen::VectorXd random_vector(double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    Eigen::VectorXd v(robot.n() + 1);
    for (int i = 0; i <= robot.n(); ++i) v[i] = u(rng);
    return v;
  }
  RobotParams robot;
  RunTimeModel dm;
  std::mt19937 rng{12345};
};

TEST_P(DynamicsForLinks, InertiaMatchesKineticEnergyOfTheBodies) {
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vector(M_PI), dq = random_vector(2.0);
    const Eval e = evaluate(dm, q, dq);
    const double expected = twice_kinetic_energy_from_bodies(robot, q, dq);
    EXPECT_NEAR(dq.dot(e.D * dq), expected, 1e-10 * expected);
  }
}

TEST_P(DynamicsForLinks, InertiaSymmetricPositiveDefiniteAndIndependentOfBaseAttitude) {
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = random_vector(M_PI);
    const Eval e = evaluate(dm, q, q * 0);
    // Rounding of the congruence's cumulative sums, which grow with the chain.
    EXPECT_LT((e.D - e.D.transpose()).cwiseAbs().maxCoeff(), 1e-15 * (robot.n() + 1) * e.D.cwiseAbs().maxCoeff());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(e.D));
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    q[0] += 1.234;
    const Eval rotated = evaluate(dm, q, q * 0);
    EXPECT_LT((rotated.D - e.D).cwiseAbs().maxCoeff(), 1e-11 * e.D.cwiseAbs().maxCoeff());
  }
}

TEST_P(DynamicsForLinks, ChristoffelMatchesFiniteDifferencesOfM) {
  const int n = robot.n();
  const double eps = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_vector(M_PI), dq = random_vector(1.5);
    const Eval e = evaluate(dm, q, dq);
    const Eigen::VectorXd dqr = dq.tail(n);
    // dM/dq_j by central differences; C_kj = 1/2 sum_i (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qdot_i.
    std::vector<Eigen::MatrixXd> dM(n);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j + 1] += eps;
      qm[j + 1] -= eps;
      dM[j] = (reduced_at(dm, qp) - reduced_at(dm, qm)) / (2 * eps);
    }
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) C(k, j) += 0.5 * (dM[i](k, j) + dM[j](k, i) - dM[k](i, j)) * dqr[i];
    EXPECT_LT((Eigen::MatrixXd(e.C) - C).cwiseAbs().maxCoeff(), 1e-6 * (1 + C.cwiseAbs().maxCoeff()));
  }
}

TEST_P(DynamicsForLinks, MdotMinusTwoCIsSkewSymmetric) {
  const int n = robot.n();
  const double eps = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_vector(M_PI), dq = random_vector(1.5);
    const Eval e = evaluate(dm, q, dq);
    Eigen::VectorXd dir = dq;
    dir[0] = 0;
    const Eigen::MatrixXd Mdot = (reduced_at(dm, q + eps * dir) - reduced_at(dm, q - eps * dir)) / (2 * eps);
    const Eigen::MatrixXd N = Mdot - 2 * Eigen::MatrixXd(e.C);
    EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-6 * (1 + Mdot.cwiseAbs().maxCoeff())) << n;
  }
}

TEST_P(DynamicsForLinks, ChristoffelTimesRatesIsReducedBiasAtZeroMomentum) {
  const int n = robot.n();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vector(M_PI);
    Eigen::VectorXd dq = random_vector(2.0);
    const Eval at_q = evaluate(dm, q, dq);
    dq[0] = -at_q.D.row(0).tail(n).dot(dq.tail(n)) / at_q.D(0, 0);  // zero angular momentum
    const Eval e = evaluate(dm, q, dq);
    EXPECT_NEAR(e.D.row(0).dot(dq), 0.0, 1e-15 * (n + 1) * e.D.cwiseAbs().maxCoeff() * dq.cwiseAbs().maxCoeff());
    const Eigen::VectorXd Cq = Eigen::MatrixXd(e.C) * dq.tail(n);
    EXPECT_LT((Cq - Eigen::VectorXd(e.cstar)).cwiseAbs().maxCoeff(), 1e-10 * (1 + Cq.cwiseAbs().maxCoeff()));
  }
}

// The accelerations eliminate the base row (Cholesky of M beyond 3 links);
// compare with a direct solve of the full (n+1) system and with the reduced
// joint equation M qdd_r + c* = tau.
TEST_P(DynamicsForLinks, ForwardDynamicsSolvesTheFullEquations) {
  const int n = robot.n();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vector(M_PI), dq = random_vector(2.0);
    const Eigen::VectorXd tau = random_vector(5.0).tail(n);
    const Eigen::VectorXd ddq = accelerations(dm, q, dq, tau);
    const Eval e = evaluate(dm, q, dq);
    Eigen::VectorXd force = Eigen::VectorXd::Zero(n + 1);
    force.tail(n) = tau;
    const Eigen::VectorXd full = Eigen::MatrixXd(e.D).ldlt().solve(force - Eigen::VectorXd(e.h));
    EXPECT_LT((full - ddq).cwiseAbs().maxCoeff(), 1e-10 * (1 + full.cwiseAbs().maxCoeff()));
    const Eigen::VectorXd reduced = Eigen::MatrixXd(e.M).ldlt().solve(Eigen::VectorXd(tau - e.cstar));
    EXPECT_LT((reduced - full.tail(n)).cwiseAbs().maxCoeff(), 1e-10 * (1 + reduced.cwiseAbs().maxCoeff()));
    EXPECT_NEAR(e.D.row(0).dot(ddq) + e.h[0], 0.0,
                1e-9 * std::max(1.0, e.D.cwiseAbs().maxCoeff() * ddq.cwiseAbs().maxCoeff() / 1e3));  // no generalised force on theta0
  }
}

INSTANTIATE_TEST_SUITE_P(Links, DynamicsForLinks, ::testing::Values(1, 2, 3, 5, 6, kMaxLinks));

// With tau = 0, RK4 conserves kinetic energy and angular momentum over 5 s at 2 ms.
TEST(Dynamics, TorqueFreeMotionConservesEnergyAndMomentum) {
  using V = Eigen::Vector3d;
  const auto dm = model_of<2>(make_robot_model(RobotParams{}));
  V q(0.1, 0.3, 1.0), dq(0.05, 0.4, -0.6);  // non-zero momentum on purpose
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2);
  auto invariants = [&](const V& qq, const V& dd) {
    const Eigen::MatrixXd D = evaluate(dm, qq, dd).D;
    return std::pair{0.5 * dd.dot(D * dd), D.row(0).dot(dd)};
  };
  auto a = [&](const V& qq, const V& dd) -> V { return accelerations(dm, qq, dd, zero); };
  const auto [E0, L0] = invariants(q, dq);
  const double h = 2e-3;
  double max_dE = 0, max_dL = 0;
  for (int k = 0; k < 2500; ++k) {
    const V a1 = a(q, dq);
    const V v1 = dq, q2 = q + 0.5 * h * v1, v2 = dq + 0.5 * h * a1;
    const V a2 = a(q2, v2);
    const V q3 = q + 0.5 * h * v2, v3 = dq + 0.5 * h * a2;
    const V a3 = a(q3, v3);
    const V q4 = q + h * v3, v4 = dq + h * a3;
    const V a4 = a(q4, v4);
    q += h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
    dq += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    const auto [E, L] = invariants(q, dq);
    max_dE = std::max(max_dE, std::abs(E - E0));
    max_dL = std::max(max_dL, std::abs(L - L0));
  }
  EXPECT_GT(E0, 1.0);  // the test moves the robot substantially
  EXPECT_LE(max_dE, 1e-9);
  EXPECT_LE(max_dL, 1e-9);
}

// The kernels of a fixed link count and those of a run-time one give the
// same D, M and C (the same sums in the same order) and accelerations within
// rounding (cofactors against Cholesky).
TEST(Dynamics, FixedAndRunTimeLinkCountsAgree) {
  const RobotModel r = make_robot_model(robot_with_links(3));
  const Eigen::Vector4d q(0.3, -0.7, 1.1, 0.4), dq(0.2, 0.5, -0.3, 0.9);
  const Eval fixed = evaluate(model_of<3>(r), q, dq), run_time = evaluate(model_of<kRuntimeLinks>(r), q, dq);
  EXPECT_EQ(fixed.D, run_time.D);
  EXPECT_EQ(fixed.M, run_time.M);
  EXPECT_EQ(fixed.C, run_time.C);
  const Eigen::Vector3d tau(1.0, -2.0, 0.5);
  const Eigen::VectorXd a3 = accelerations(model_of<3>(r), q, dq, tau);
  const Eigen::VectorXd an = accelerations(model_of<kRuntimeLinks>(r), q, dq, tau);
  EXPECT_LT((a3 - an).cwiseAbs().maxCoeff(), 1e-13 * (1 + a3.cwiseAbs().maxCoeff()));
}

}  // namespace
}  // namespace ftclab
