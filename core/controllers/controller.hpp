// The controller interface: a law is one class with a state vector, its
// initial value, and a function giving the commanded torque and the state
// derivative. A new law is one new file plus a line in factory.cpp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/model/dims.hpp"
#include "core/scenario/scenario.hpp"

namespace ftclab {

// What a controller sees at one evaluation, all of size n.
template <int N>
struct ControlInput {
  using D = Dims<N>;
  double t = 0.0;                // [s]
  typename D::VecN qr, dqr;      // measured joint angles [rad] and rates [rad/s]
  typename D::VecN qd, dqd, ddqd;  // reference and its derivatives
  typename D::MatN M;            // nominal reduced inertia M_hat(q_r)
  typename D::MatN C;            // nominal Christoffel matrix C_hat(q_r, qdot_r)
};

template <int N>
class Controller {
 public:
  using D = Dims<N>;
  virtual ~Controller() = default;

  // Number of internal states (0 for static laws).
  virtual int state_size() const = 0;
  // Names of the states, in order, for traces.
  virtual std::vector<std::string> state_names() const = 0;
  // Writes the initial state (size state_size()).
  virtual void initial_state(typename D::VecX& x) const = 0;
  // Commanded torque tau (n) [N m] and state derivative xdot (state_size()).
  // Must not allocate: it runs inside the time-step loop.
  virtual void compute(const ControlInput<N>& in, const typename D::VecX& x, typename D::VecN& tau,
                       typename D::VecX& xdot) const = 0;
};

// The controller of type params.type for a robot of n links.
template <int N>
std::unique_ptr<Controller<N>> make_controller(const ControllerParams& params, int n);

// sgn with sgn(0) = 0.
inline double sgn(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }
// sig(x)^p = |x|^p sgn(x).
inline double sig(double x, double p) { return std::pow(std::abs(x), p) * sgn(x); }

}  // namespace ftclab
