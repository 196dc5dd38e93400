// What a built-in control law sees at one evaluation, for one run (T =
// double) or a batch of runs in SIMD lanes (core/simd/lane_ops.hpp). The laws
// (aftc_law.hpp, ...) are written once on T: the controllers of the registry
// call them with double, the lane kernels with a batch, so a lane's torque is
// the lone run's to the last bit.
#pragma once

#include "core/controllers/controller_params.hpp"
#include "core/model/max_links.hpp"
#include "core/simd/lane_ops.hpp"

namespace ftclab {

// Joints: N fixed (1, 2, 3) or N < 0 with n joints at run time (n <= kMaxLinks).
template <int N>
constexpr int kLawMaxN = N > 0 ? N : kMaxLinks;

template <class T, int N>
struct LawInput {
  int n = N > 0 ? N : 0;
  const T *qr, *dqr;         // measured joint angles [rad] and rates [rad/s]
  const T *qd, *dqd, *ddqd;  // reference and its derivatives
  const T* M;                // nominal reduced inertia, column-major: M(i, j) = M[i + j n]
  const T* C;                // nominal Christoffel matrix, same layout
  int size() const {
    if constexpr (N > 0) return N;
    else return n;
  }
};

// y_i = sum_j A(i, j) x_j, left to right (A column-major, n x n).
template <class T>
inline T row_dot(const T* A, const T* x, int i, int n) {
  T acc = A[i] * x[0];
  for (int j = 1; j < n; ++j) acc = acc + A[i + j * n] * x[j];
  return acc;
}

// A law's gains: scalar gains by their index in the law's kScalarGains, per-joint
// gains by their index in kJointGains.
template <class T, int N, int Scalars, int Joints>
struct LawGains {
  T scalar[Scalars > 0 ? Scalars : 1];
  T joint[Joints > 0 ? Joints : 1][kLawMaxN<N>];
};

// The gains of `Law` from a scenario's controller parameters (one run).
template <class Law>
void law_gains_from(const ControllerParams& p, int n, typename Law::Gains& g) {
  for (int k = 0; k < static_cast<int>(Law::kScalarGains.size()); ++k) g.scalar[k] = p.gain(Law::kScalarGains[k])[0];
  for (int k = 0; k < static_cast<int>(Law::kJointGains.size()); ++k)
    for (int i = 0; i < n; ++i) g.joint[k][i] = p.gain(Law::kJointGains[k])[i];
}

}  // namespace ftclab
