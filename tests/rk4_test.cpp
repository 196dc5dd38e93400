// The one RK4 stepper (core/loop/rk4.hpp) against closed forms: the tableau
// (a linear system's step is the Taylor polynomial of degree 4, a quadrature
// is Simpson's rule), the order (4), and a held component left alone.
#include "core/loop/rk4.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace ftclab {
namespace {

// y' = A y + g(t) on R^2, with the stage's time from the interval [t0, t0 + h].
struct Linear {
  using Scalar = double;
  using State = std::array<double, 2>;
  using Rates = std::array<double, 2>;
  double a[2][2] = {{0.0, 1.0}, {-1.0, 0.0}};
  double t0 = 0.0, h = 0.0;
  double (*g)(double) = nullptr;  // added to both components
  bool hold_second = false;       // the second component is held: no rate, no update
  int calls[3] = {0, 0, 0};

  void rates(Rk4Stage at, const State& x, Rates& k) {
    ++calls[static_cast<int>(at)];
    const double t = t0 + 0.5 * h * static_cast<int>(at);
    for (int i = 0; i < 2; ++i) k[i] = a[i][0] * x[0] + a[i][1] * x[1] + (g ? g(t) : 0.0);
  }
  template <int... W, class... K>
  void update(const State& x, double step, State& out, const K&... k) const {
    out[0] = rk4_sum<W...>(x[0], step, k[0]...);
    if (!hold_second) out[1] = rk4_sum<W...>(x[1], step, k[1]...);
  }
};

TEST(Rk4, ALinearStepIsTheTaylorPolynomialOfDegreeFour) {
  // y' = lambda y: y1 = (1 + z + z^2/2 + z^3/6 + z^4/24) y0, z = lambda h.
  Linear sys;
  sys.a[0][0] = -0.7;
  sys.a[0][1] = sys.a[1][0] = sys.a[1][1] = 0.0;
  for (double h : {0.01, 0.1, 0.5, 1.3}) {
    Linear::State y{2.0, 0.0};
    Rk4Scratch<Linear> s;
    rk4_step(sys, y, h, s);
    const double z = -0.7 * h;
    const double expected = 2.0 * (1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24);
    EXPECT_NEAR(y[0], expected, 1e-15 * std::abs(expected)) << "h = " << h;
  }
}

TEST(Rk4, AQuadratureIsSimpsonsRuleWithTheStagesAtStartMiddleAndEnd) {
  // y' = g(t): RK4 is Simpson's rule, exact for cubics; the middle is evaluated twice.
  Linear sys;
  sys.a[0][1] = sys.a[1][0] = 0.0;
  sys.g = [](double t) { return 4.0 * t * t * t - 3.0 * t + 1.0; };
  sys.t0 = 0.5;
  sys.h = 0.75;
  Linear::State y{1.0, -1.0};
  Rk4Scratch<Linear> s;
  rk4_step(sys, y, sys.h, s);
  const auto integral = [](double t) { return t * t * t * t - 1.5 * t * t + t; };
  const double exact = integral(1.25) - integral(0.5);
  EXPECT_NEAR(y[0], 1.0 + exact, 1e-15);
  EXPECT_NEAR(y[1], -1.0 + exact, 1e-15);
  EXPECT_EQ(sys.calls[0], 1);
  EXPECT_EQ(sys.calls[1], 2);
  EXPECT_EQ(sys.calls[2], 1);
}

TEST(Rk4, ConvergesWithOrderFour) {
  // The harmonic oscillator over [0, 2]: halving h divides the error by 16.
  const auto error = [](int steps) {
    Linear sys;
    Linear::State y{1.0, 0.0};
    Rk4Scratch<Linear> s;
    const double h = 2.0 / steps;
    for (int k = 0; k < steps; ++k) rk4_step(sys, y, h, s);
    return std::hypot(y[0] - std::cos(2.0), y[1] + std::sin(2.0));
  };
  for (int steps : {10, 20, 40}) {
    const double order = std::log2(error(steps) / error(2 * steps));
    EXPECT_NEAR(order, 4.0, 0.05) << steps << " steps";
  }
}

TEST(Rk4, AHeldComponentIsLeftAsItIs) {
  Linear sys;
  sys.hold_second = true;
  Linear::State y{1.0, -0.25};
  Rk4Scratch<Linear> s;
  s.stage = y;
  rk4_step(sys, y, 0.1, s);
  EXPECT_EQ(y[1], -0.25);
  // The first component sees the held one as a constant: y0' = y1 = -0.25.
  EXPECT_NEAR(y[0], 1.0 - 0.025, 1e-15);
}

}  // namespace
}  // namespace ftclab
