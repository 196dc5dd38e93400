// The controller interface: a law is one class with a state vector, its
// initial value, and a function giving the commanded torque and the state
// derivative. A law is made from the registry (registry.hpp), which also
// describes its gains, states and estimates.
#pragma once

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/controllers/controller_params.hpp"
#include "core/model/dims.hpp"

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

// A controller's state: its size is the law's own (state_size()); the
// simulator sizes every state vector once, before the time-step loop.
using ControllerState = Eigen::VectorXd;

// A controller that failed while it ran (a plugin's compute returned an
// error code, or its state_size one no run can hold): the run's error, told
// apart from the simulator's own (the service reports it as
// `controller_failed`, not `internal`).
class ControllerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
  // Writes the initial state (x has state_size() entries).
  virtual void initial_state(ControllerState& x) const = 0;
  // Commanded torque tau (n) [N m] and state derivative xdot (state_size()
  // entries, sized by the caller). Must not allocate: it runs inside the
  // time-step loop. A law that cannot give a torque throws (a plugin's
  // nonzero code): the run fails with that error.
  virtual void compute(const ControlInput<N>& in, const ControllerState& x, typename D::VecN& tau,
                      ControllerState& xdot) const = 0;
};

// sgn with sgn(0) = 0.
inline double sgn(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }
// sig(x)^p = |x|^p sgn(x).
inline double sig(double x, double p) { return std::pow(std::abs(x), p) * sgn(x); }

}  // namespace ftclab
