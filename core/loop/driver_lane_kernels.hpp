// The driver's own work per step on the lane type (lane_simulate.cpp): the
// signals and the metric sums of every lane of a batch, one kernel per
// instruction set (driver_lane_kernels_*.cpp), picked as the closed loop's
// kernels are (lane_kernels.cpp). Kept apart from the closed loop's kernel
// files so that they compile on their own.
#pragma once

#include "core/loop/lane_block.hpp"
#include "core/loop/lane_signals.hpp"
#include "core/sim/metric_sums.hpp"

namespace ftclab {

using LaneMetricRows = MetricSumRows<kBatchLanes>;

// One step end of every lane, for the metric sums: rows of kBatchLanes doubles.
struct LaneMetricStep {
  int n;                               // joints
  int lanes;                           // lanes 0 .. lanes - 1, a multiple of the kernel's width
  bool after_first;                    // not the run's first step end
  double t, dt;                        // the step end and the step [s]
  const double (*q)[kBatchLanes];      // joint angles
  const double (*qd)[kBatchLanes];     // their reference at t
  const double (*tau)[kBatchLanes];    // the step's commanded torques
  const double* base_angle;            // theta0
};

struct DriverLaneKernelTable {
  // No default member initialisers (lane_block.hpp, LaneKernelTable).
  int width;  // lanes of one SIMD register
  // lanes::lane_signals: the signals of lanes 0 .. lanes - 1 (a multiple of width), each at its t[lane].
  void (*signals)(const LaneSignalRows& rows, int n, int lanes, const double* t, const LaneSignalsOut& out);
  // lanes::lane_signals_shared: every lane at the same times t[0 .. count - 1]
  // (count <= kSharedSignalTimes) into out[k], for rows that are uniform.
  void (*shared_signals)(const LaneSignalRows& rows, int n, int lanes, const double* t, int count,
                         const LaneSignalsOut* out);
  // lanes::lane_metrics: every lane's sums after one more step end.
  void (*metrics)(LaneMetricRows& rows, const LaneMetricStep& step);
};

enum class SimdTarget;
// The driver kernels of a target; throws std::runtime_error when it is not available.
const DriverLaneKernelTable& driver_lane_kernels(SimdTarget t);

namespace lanes {

// add_metric_step for every lane: e = q - q_d.
template <class T>
void lane_metrics(LaneMetricRows& rows, const LaneMetricStep& step) {
  using L = Lanes<T>;
  using S = MetricSums<T>;
  const int n = step.n;
  const T t = T(step.t), dt = T(step.dt);
  for (int lane = 0; lane < step.lanes; lane += L::width) {
    S sums;
    for (int k = 0; k < S::kCount; ++k) sums.v[k] = L::load(rows.v[k] + lane);
    T e[kMaxLinks], tau[kMaxLinks];
    for (int i = 0; i < n; ++i) {
      sums.last_tau[i] = L::load(rows.last_tau[i] + lane);
      e[i] = L::load(step.q[i] + lane) - L::load(step.qd[i] + lane);
      tau[i] = L::load(step.tau[i] + lane);
    }
    add_metric_step(sums, n, step.after_first, t, dt, L::load(rows.settle + lane), e, tau,
                    L::load(step.base_angle + lane));
    for (int k = 0; k < S::kCount; ++k) L::store(sums.v[k], rows.v[k] + lane);
    for (int i = 0; i < n; ++i) L::store(sums.last_tau[i], rows.last_tau[i] + lane);
  }
}

template <class T>
DriverLaneKernelTable make_driver_lane_kernels() {
  DriverLaneKernelTable t{};
  t.width = Lanes<T>::width;
  t.signals = &lane_signals<T>;
  t.shared_signals = &lane_signals_shared<T>;
  t.metrics = &lane_metrics<T>;
  return t;
}

}  // namespace lanes
}  // namespace ftclab
