// The sums and peaks behind a run's metrics (metrics.hpp), one step end at a
// time, written once on the lane type T: double for MetricsAccumulator (one
// run), a SIMD batch for the lanes of a batch (driver_lane_kernels.hpp). The
// same operations in the same order either way, so a lane's metrics are the
// bits of a lone run's.
#pragma once

#include <limits>

#include "core/model/max_links.hpp"
#include "core/simd/lane_ops.hpp"

namespace ftclab {

template <class T>
struct MetricSums {
  // The sums' places in `v`.
  enum : int {
    iae, itae, max_torque, control_energy, torque_variation, base_angle_max, base_angle_final, final_error,
    max_error_after_settle, sum_sq_after_settle, samples_after_settle, kCount
  };
  T v[kCount];
  T last_tau[kMaxLinks];  // the previous step's torques (torque_variation)

  // Before the first step: zero sums, undefined finals.
  static double initial(int k) {
    return k == base_angle_final || k == final_error || k == max_error_after_settle
               ? std::numeric_limits<double>::quiet_NaN()
               : 0.0;
  }
};

// The sums of every lane of a batch in rows (kBatchLanes doubles, the width
// of core/loop/lane_block.hpp), as the lane kernels load them.
template <int Lanes>
struct MetricSumRows {
  using S = MetricSums<double>;
  alignas(64) double v[S::kCount][Lanes];
  alignas(64) double last_tau[kMaxLinks][Lanes];
  alignas(64) double settle[Lanes];  // each lane's settle time [s]

  void reset() {
    for (int k = 0; k < S::kCount; ++k)
      for (double& x : v[k]) x = S::initial(k);
    for (auto& row : last_tau)
      for (double& x : row) x = 0.0;
  }
  S lane(int l) const {
    S s;
    for (int k = 0; k < S::kCount; ++k) s.v[k] = v[k][l];
    for (int i = 0; i < kMaxLinks; ++i) s.last_tau[i] = last_tau[i][l];
    return s;
  }
};

namespace lanes {

// std::max(a, b), NaN and all.
template <class T>
FTCLAB_LANE_INLINE T max_of(const T& a, const T& b) {
  return select(a < b, b, a);
}

// One step end t of n joints: tracking errors e, commanded torques tau, base
// angle theta0; dt the step; settle the settle time; after_first: not the
// first step (the torque variation has a previous torque).
template <class T>
FTCLAB_LANE_INLINE void add_metric_step(MetricSums<T>& m, int n, bool after_first, const T& t, const T& dt,
                                        const T& settle, const T* e, const T* tau, const T& base_angle) {
  using S = MetricSums<T>;
  using std::abs;
  T sum_abs = T(0.0), sum_sq = T(0.0), max_abs = T(0.0);
  T tau_sq = T(0.0), tau_max = T(0.0), tau_change = T(0.0);
  for (int i = 0; i < n; ++i) {
    const T a = abs(e[i]);
    sum_abs = sum_abs + a;
    sum_sq = sum_sq + e[i] * e[i];
    max_abs = max_of(max_abs, a);
    tau_sq = tau_sq + tau[i] * tau[i];
    tau_max = max_of(tau_max, abs(tau[i]));
    tau_change = tau_change + abs(tau[i] - m.last_tau[i]);
    m.last_tau[i] = tau[i];
  }
  T* v = m.v;
  v[S::iae] = v[S::iae] + sum_abs * dt;
  v[S::itae] = v[S::itae] + t * sum_abs * dt;
  v[S::max_torque] = max_of(v[S::max_torque], tau_max);
  v[S::control_energy] = v[S::control_energy] + tau_sq * dt;
  if (after_first) v[S::torque_variation] = v[S::torque_variation] + tau_change;
  v[S::base_angle_max] = max_of(v[S::base_angle_max], abs(base_angle));
  v[S::base_angle_final] = base_angle;
  v[S::final_error] = max_abs;
  const auto settled = t >= settle;
  if (any(settled)) {
    const T peak = select(v[S::samples_after_settle] == T(0.0), max_abs, max_of(v[S::max_error_after_settle], max_abs));
    v[S::max_error_after_settle] = select(settled, peak, v[S::max_error_after_settle]);
    v[S::sum_sq_after_settle] =
        select(settled, v[S::sum_sq_after_settle] + sum_sq / T(static_cast<double>(n)), v[S::sum_sq_after_settle]);
    v[S::samples_after_settle] = select(settled, v[S::samples_after_settle] + T(1.0), v[S::samples_after_settle]);
  }
}

}  // namespace lanes
}  // namespace ftclab
