// Each control law, made from the registry with its default gains, against the
// equations written out independently here, plus the adaptive law's
// projection, sgn(0) = 0 and the registry's own rules.
#include <gtest/gtest.h>

#include <cmath>

#include <stdexcept>

#include "core/controllers/registry.hpp"
#include "core/sim/simulate.hpp"

namespace ftclab {
namespace {

using D2 = Dims<2>;

// The law `name` with its default gains for the 2-link robot.
std::unique_ptr<Controller<2>> law(const char* name) { return make_controller<2>(default_controller_params(name, 2), 2); }

ControlInput<2> sample_input() {
  ControlInput<2> in;
  in.t = 1.3;
  in.qr << 0.31, 0.92;
  in.dqr << -0.4, 0.25;
  in.qd << 0.30, 0.95;
  in.dqd << -0.38, 0.2;
  in.ddqd << 0.1, -0.7;
  in.M << 16.5, 5.7, 5.7, 3.2;
  in.C << 0.3, -1.1, 0.8, 0.05;
  return in;
}

TEST(Controllers, ComputedTorque) {
  const ControlInput<2> in = sample_input();
  const auto ctc = law("ctc");
  ASSERT_EQ(ctc->state_size(), 0);
  ControllerState x, dx;
  ctc->initial_state(x);
  D2::VecN tau;
  ctc->compute(in, x, tau, dx);
  for (int i = 0; i < 2; ++i) {
    double expected = 0;
    for (int j = 0; j < 2; ++j) {
      const double e = in.qr[j] - in.qd[j], de = in.dqr[j] - in.dqd[j];
      expected += in.M(i, j) * (in.ddqd[j] - 0.28 * de - 0.4 * e) + in.C(i, j) * in.dqr[j];
    }
    EXPECT_NEAR(tau[i], expected, 1e-12);
  }
  EXPECT_EQ(dx.size(), 0);
}

TEST(Controllers, TerminalSlidingMode) {
  const ControlInput<2> in = sample_input();
  const auto ntsmc = law("ntsmc");
  ControllerState x, dx;
  D2::VecN tau;
  ntsmc->compute(in, x, tau, dx);
  const double alpha = 1.8, phi = 3, s1 = 2, s2 = 3, a = 2, b = 5.0 / 3.0, c1 = 1.1, c2 = 0.1;
  auto sig = [](double v, double p) { return v == 0 ? 0.0 : std::copysign(std::pow(std::fabs(v), p), v); };
  double v[2];
  for (int j = 0; j < 2; ++j) {
    const double e = in.qr[j] - in.qd[j], de = in.dqr[j] - in.dqd[j];
    const double s = e + sig(e, a) / alpha + sig(de, b) / phi;
    v[j] = in.ddqd[j] - phi / b * sig(de, 2 - b) * (1 + a / alpha * std::pow(std::fabs(e), a - 1)) - s1 * sig(s, c1) -
           s2 * sig(s, c2);
  }
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(tau[i], in.M(i, 0) * v[0] + in.M(i, 1) * v[1] + in.C.row(i).dot(in.dqr), 1e-12);
}

TEST(Controllers, TerminalSlidingModeOnTheReferenceOnlyCompensatesModel) {
  ControlInput<2> in = sample_input();
  in.qr = in.qd;
  in.dqr = in.dqd;
  const auto ntsmc = law("ntsmc");
  ControllerState x, dx;
  D2::VecN tau;
  ntsmc->compute(in, x, tau, dx);
  const D2::VecN expected = in.M * in.ddqd + in.C * in.dqr;
  EXPECT_LT((tau - expected).cwiseAbs().maxCoeff(), 1e-12);
}

struct AftcExpected {
  double tau[2], b_dot, k_dot, chi_dot[2];
};

// The paper's AFTC gains, written out here.
struct AftcGains {
  double k1 = 0.15, k2 = 0.2, mu = 0.5, beta = 0.001, epsilon = 1.0, lambda = 3.0, b_max = 0.95;
};

AftcExpected aftc_by_hand(const ControlInput<2>& in, const double x[4], const AftcGains& g) {
  AftcExpected out;
  double S[2], J[2], v[2], w[2], u[2];
  for (int i = 0; i < 2; ++i) {
    S[i] = (in.dqr[i] - in.dqd[i]) + g.lambda * (in.qr[i] - in.qd[i]);
    J[i] = S[i] + x[2 + i];
    out.chi_dot[i] = g.k1 * (S[i] > 0 ? 1 : (S[i] < 0 ? -1 : 0)) + g.k2 * S[i];
  }
  for (int i = 0; i < 2; ++i) {
    v[i] = in.ddqd[i] - g.lambda * (in.dqr[i] - in.dqd[i]) - out.chi_dot[i];
    w[i] = in.dqr[i] - J[i];
  }
  double Ju = 0;
  for (int i = 0; i < 2; ++i) {
    const double phi_i = in.M(i, 0) * v[0] + in.M(i, 1) * v[1] + in.C(i, 0) * w[0] + in.C(i, 1) * w[1];
    u[i] = phi_i - g.mu * J[i] - x[1] * J[i] / (std::fabs(J[i]) + g.beta);
    out.tau[i] = u[i] / (1 - x[0]);
    Ju += J[i] * u[i];
  }
  out.b_dot = -g.epsilon * (1 - x[0]) * (1 - x[0]) * Ju;
  out.k_dot = g.epsilon * (std::fabs(J[0]) + std::fabs(J[1]));
  return out;
}

TEST(Controllers, AdaptiveFaultTolerant) {
  const ControlInput<2> in = sample_input();
  AftcGains g;
  const auto aftc = law("aftc");
  ASSERT_EQ(aftc->state_size(), 4);
  ControllerState x(4), dx(4);
  aftc->initial_state(x);
  EXPECT_EQ(x[0], 0.0);  // b_hat(0)
  EXPECT_EQ(x[1], 0.0);  // K_hat(0)
  EXPECT_EQ(x[2], 0.1);  // chi0
  x << 0.3, 1.7, 0.05, -0.02;
  D2::VecN tau;
  aftc->compute(in, x, tau, dx);
  const double xs[4] = {x[0], x[1], x[2], x[3]};
  const AftcExpected e = aftc_by_hand(in, xs, g);
  EXPECT_NEAR(tau[0], e.tau[0], 1e-12);
  EXPECT_NEAR(tau[1], e.tau[1], 1e-12);
  EXPECT_NE(e.b_dot, 0.0);
  EXPECT_NEAR(dx[0], e.b_dot, 1e-12);
  EXPECT_NEAR(dx[1], e.k_dot, 1e-12);
  EXPECT_NEAR(dx[2], e.chi_dot[0], 1e-12);
  EXPECT_NEAR(dx[3], e.chi_dot[1], 1e-12);
  EXPECT_EQ(aftc->state_names(), (std::vector<std::string>{"b_hat", "k_hat", "chi1", "chi2"}));
}

TEST(Controllers, AdaptiveLawProjectionKeepsBHatInRange) {
  const ControlInput<2> in = sample_input();
  AftcGains g;
  const auto aftc = law("aftc");
  ControllerState x(4), dx(4);
  D2::VecN tau;
  x << 0.3, 1.7, 0.05, -0.02;
  const double xs[4] = {x[0], x[1], x[2], x[3]};
  const double b_dot = aftc_by_hand(in, xs, g).b_dot;
  // Put b_hat on the boundary that b_dot points out of: the derivative is held at 0.
  x[0] = b_dot > 0 ? g.b_max : 0.0;
  aftc->compute(in, x, tau, dx);
  EXPECT_EQ(dx[0], 0.0);
  // On the other boundary the same sign of b_dot is allowed.
  x[0] = b_dot > 0 ? 0.0 : g.b_max;
  aftc->compute(in, x, tau, dx);
  EXPECT_NE(dx[0], 0.0);
}

TEST(Controllers, SignOfZeroIsZero) {
  EXPECT_EQ(sgn(0.0), 0.0);
  EXPECT_EQ(sgn(-0.0), 0.0);
  EXPECT_EQ(sgn(2.0), 1.0);
  EXPECT_EQ(sgn(-1e-300), -1.0);
  EXPECT_EQ(sig(0.0, 0.1), 0.0);
  EXPECT_NEAR(sig(-8.0, 1.0 / 3.0), -2.0, 1e-15);
  // On the reference with chi = 0, S = 0 exactly and chi does not move.
  ControlInput<2> in = sample_input();
  in.qr = in.qd;
  in.dqr = in.dqd;
  const auto aftc = law("aftc");
  ControllerState x(4), dx(4);
  x << 0.0, 0.0, 0.0, 0.0;
  D2::VecN tau;
  aftc->compute(in, x, tau, dx);
  EXPECT_EQ(dx[2], 0.0);
  EXPECT_EQ(dx[3], 0.0);
  EXPECT_EQ(dx[1], 0.0);
}

TEST(Controllers, ProportionalDerivative) {
  ControlInput<2> in = sample_input();
  ControllerParams p = default_controller_params("pd", 2);
  p.gain("kp") = {120.0, 45.0};
  p.gain("kd") = {9.0, 3.5};
  const auto pd = make_controller<2>(p, 2);
  ASSERT_EQ(pd->state_size(), 0);
  ControllerState x, dx;
  D2::VecN tau;
  pd->compute(in, x, tau, dx);
  const double kp[2] = {120.0, 45.0}, kd[2] = {9.0, 3.5};
  for (int i = 0; i < 2; ++i)  // no model: M and C do not enter
    EXPECT_DOUBLE_EQ(tau[i], -kp[i] * (in.qr[i] - in.qd[i]) - kd[i] * (in.dqr[i] - in.dqd[i]));
}

TEST(Controllers, ProportionalDerivativeDefaultsTrackTheHealthyPaperRobot) {
  Scenario s;
  s.controller = default_controller_params("pd", s.n());
  const SimResult r = simulate(s);
  EXPECT_FALSE(r.metrics.diverged);
  EXPECT_TRUE(r.metrics.success);  // max error after 5 s within 0.01 rad
  EXPECT_LT(r.metrics.final_error, 0.005);
  EXPECT_TRUE(r.metrics.estimates.empty());
}

TEST(Registry, DescribesEveryBuiltInLawOnce) {
  std::vector<std::string> names;
  for (const ControllerDescription* c : registered_controllers()) {
    names.push_back(c->name);
    EXPECT_EQ(c->source, "built-in");
    EXPECT_FALSE(c->description.empty());
    for (const GainDescription& g : c->gains) EXPECT_TRUE(g.range.contains(g.default_value)) << c->name << " " << g.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"aftc", "ntsmc", "ctc", "pd"}));
  EXPECT_EQ(default_controller().name, "aftc");
  EXPECT_EQ(controller_description("aftc").state_names(3),
            (std::vector<std::string>{"b_hat", "k_hat", "chi1", "chi2", "chi3"}));
  EXPECT_THROW(controller_description("pid"), std::invalid_argument);
}

TEST(Registry, AdaptiveEstimatesComeFromTheFinalState) {
  const auto& estimates = controller_description("aftc").estimates;
  ASSERT_EQ(estimates.size(), 3u);
  const double x[4] = {0.25, 1.5, 0.0, 0.0};
  EXPECT_EQ(estimates[0].metric, "b_hat_final");
  EXPECT_EQ(estimates[0].value(x), 0.25);
  EXPECT_EQ(estimates[1].metric, "k_hat_final");
  EXPECT_EQ(estimates[1].value(x), 1.5);
  EXPECT_EQ(estimates[2].metric, "effectiveness_estimate_final");
  EXPECT_EQ(estimates[2].value(x), 0.75);
}

TEST(Registry, RangesSayWhatTheValidatorSays) {
  EXPECT_EQ((GainRange{0.0, INFINITY, true, false}).requirement(), "must be > 0");
  EXPECT_EQ((GainRange{0.0, INFINITY, false, false}).requirement(), "must be >= 0");
  EXPECT_EQ((GainRange{1.0, 2.0, true, true}).requirement(), "must be in (1, 2)");
  EXPECT_EQ((GainRange{0.0, 1.0, false, true}).requirement(), "must be in [0, 1)");
  EXPECT_EQ(GainRange{}.requirement(), "");
  EXPECT_TRUE(GainRange{}.contains(-1e300));
  EXPECT_FALSE(GainRange{}.contains(INFINITY));
  EXPECT_FALSE((GainRange{0.0, 1.0, true, true}).contains(1.0));
}

TEST(Registry, RefusesAClashAndAnInvalidDefault) {
  ControllerDescription clash = controller_description("ctc");
  EXPECT_THROW(register_controller(clash), std::invalid_argument);
  ControllerDescription bad = controller_description("ctc");
  bad.name = "ctc_with_a_bad_default";
  bad.gains[0].default_value = -1.0;  // kv must be >= 0
  EXPECT_THROW(register_controller(bad), std::invalid_argument);
  bad.gains[0].default_value = 0.0;
  bad.gains[0].range = {2.0, 1.0};  // low > high
  EXPECT_THROW(register_controller(bad), std::invalid_argument);
  EXPECT_EQ(find_controller("ctc_with_a_bad_default"), nullptr);
}

}  // namespace
}  // namespace ftclab
