// The driver's lane kernels (core/loop/driver_lane_kernels.hpp) on every
// instruction set give each lane the bits of a lone evaluation: the signals
// those of the scalar target lane by lane (each lane at a time of its own,
// with frequencies that share a sine in some lanes only, signed zeros among
// them; and the shared sines of lanes with the same frequencies), the metric
// sums those of MetricsAccumulator fed one run at a time.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/loop/driver_lane_kernels.hpp"
#include "core/signals/disturbance.hpp"
#include "core/signals/reference.hpp"
#include "core/simd/simd_target.hpp"
#include "core/sim/metrics.hpp"

namespace ftclab {
namespace {

constexpr int kJoints = 3;

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// Signals of every lane, as a LaneBlock's Signals hold them.
struct Out {
  double t[kBatchLanes], qd[kMaxLinks][kBatchLanes], dqd[kMaxLinks][kBatchLanes], ddqd[kMaxLinks][kBatchLanes],
      d[kMaxLinks][kBatchLanes];
  LaneSignalsOut rows() { return {t, qd, dqd, ddqd, d}; }
};

// Lane l's reference and disturbance: lanes differ in amplitude, frequency
// (runs of equal frequencies in some lanes, -0 and +0 in one) and phase.
ReferenceParams lane_reference(int l) {
  ReferenceParams r;
  const double w = 0.3 + 0.1 * l;
  r.amplitude = {1.0 + 0.01 * l, -0.5, 0.25 * l};
  r.frequency = l % 2 ? std::vector<double>{w, w, w} : std::vector<double>{w, 2.0 * w, 2.0 * w};
  if (l == 3) r.frequency = {0.0, -0.0, 1.0};
  r.phase = {0.1 * l, -0.0, M_PI / 2};
  r.offset = {0.0, 0.2, -0.1 * l};
  return r;
}
DisturbanceParams lane_disturbance(int l) {
  DisturbanceParams d;
  d.amplitude = {0.05 * l, 0.5, -0.0};
  d.frequency = {1.0, l == 5 ? 3.0 : 1.0, 7.0};
  d.phase = {0.0, M_PI / 2, 0.3 * l};
  return d;
}

TEST(DriverLanes, SignalsOfEveryLaneAreTheLoneBits) {
  std::vector<Reference> refs;
  std::vector<Disturbance> dists;
  for (int l = 0; l < kBatchLanes; ++l) {
    refs.emplace_back(lane_reference(l));
    dists.emplace_back(lane_disturbance(l));
  }
  LaneSignalRows rows{};
  for (int l = 0; l < kBatchLanes; ++l) rows.set(l, kJoints, refs[l], dists[l]);
  rows.share(kJoints, kBatchLanes);
  // The lone rows: one lane each, as a lone run holds them.
  std::vector<LaneSignalRows> lone(kBatchLanes);
  for (int l = 0; l < kBatchLanes; ++l) {
    lone[l] = LaneSignalRows{};
    lone[l].set(0, kJoints, refs[l], dists[l]);
    lone[l].share(kJoints, 1);
  }
  for (const SimdTarget target : available_simd_targets()) {
    SCOPED_TRACE(to_string(target));
    const DriverLaneKernelTable& k = driver_lane_kernels(target);
    for (const double t0 : {0.0, 0.0005, 1.2345, 19.9995, 2.0e5}) {
      double times[kBatchLanes];
      for (int l = 0; l < kBatchLanes; ++l) times[l] = t0 + 0.37 * l;
      Out batch{};
      k.signals(rows, kJoints, kBatchLanes, times, batch.rows());
      for (int l = 0; l < kBatchLanes; ++l) {
        Out one{};
        driver_lane_kernels(SimdTarget::scalar).signals(lone[l], kJoints, 1, &times[l], one.rows());
        for (int i = 0; i < kJoints; ++i) {
          EXPECT_TRUE(same_bits(batch.qd[i][l], one.qd[i][0])) << "lane " << l << " joint " << i << " t " << times[l];
          EXPECT_TRUE(same_bits(batch.dqd[i][l], one.dqd[i][0])) << "lane " << l << " joint " << i;
          EXPECT_TRUE(same_bits(batch.ddqd[i][l], one.ddqd[i][0])) << "lane " << l << " joint " << i;
          EXPECT_TRUE(same_bits(batch.d[i][l], one.d[i][0])) << "lane " << l << " joint " << i;
        }
        EXPECT_TRUE(same_bits(batch.t[l], times[l]));
      }
    }
  }
  // Against the formula itself (docs/model.md): q_d = offset + a sin(w t + p).
  Out one{};
  const double t = 1.5;
  driver_lane_kernels(SimdTarget::scalar).signals(lone[2], kJoints, 1, &t, one.rows());
  const ReferenceParams r = lane_reference(2);
  for (int i = 0; i < kJoints; ++i) {
    const double arg = r.frequency[i] * t + r.phase[i];
    EXPECT_NEAR(one.qd[i][0], r.offset[i] + r.amplitude[i] * std::sin(arg), 1e-15);
    EXPECT_NEAR(one.dqd[i][0], r.amplitude[i] * r.frequency[i] * std::cos(arg), 1e-15);
    EXPECT_NEAR(one.ddqd[i][0], -r.amplitude[i] * r.frequency[i] * r.frequency[i] * std::sin(arg), 1e-15);
  }
}

TEST(DriverLanes, SharedSinesGiveEveryLaneItsOwnBits) {
  // Every lane with the same frequencies (amplitudes, phases and offsets its
  // own): lane_signals_shared at two common times equals lane_signals.
  LaneSignalRows rows{};
  for (int l = 0; l < kBatchLanes; ++l) {
    ReferenceParams r = lane_reference(l);
    DisturbanceParams d = lane_disturbance(l);
    r.frequency = {0.2 * M_PI, 0.2 * M_PI, 0.5};
    d.frequency = {1.0, 1.0, 1.0};
    rows.set(l, kJoints, Reference(r), Disturbance(d));
  }
  rows.share(kJoints, kBatchLanes);
  ASSERT_TRUE(rows.uniform);
  for (const SimdTarget target : available_simd_targets()) {
    SCOPED_TRACE(to_string(target));
    const DriverLaneKernelTable& k = driver_lane_kernels(target);
    const double times[] = {7.0005, 7.001};
    Out shared[2]{}, own[2]{};
    const LaneSignalsOut outs[] = {shared[0].rows(), shared[1].rows()};
    k.shared_signals(rows, kJoints, kBatchLanes, times, 2, outs);
    for (int j = 0; j < 2; ++j) {
      double each[kBatchLanes];
      for (double& t : each) t = times[j];
      k.signals(rows, kJoints, kBatchLanes, each, own[j].rows());
      for (int l = 0; l < kBatchLanes; ++l)
        for (int i = 0; i < kJoints; ++i) {
          EXPECT_TRUE(same_bits(shared[j].qd[i][l], own[j].qd[i][l])) << "lane " << l << " joint " << i;
          EXPECT_TRUE(same_bits(shared[j].dqd[i][l], own[j].dqd[i][l])) << "lane " << l << " joint " << i;
          EXPECT_TRUE(same_bits(shared[j].ddqd[i][l], own[j].ddqd[i][l])) << "lane " << l << " joint " << i;
          EXPECT_TRUE(same_bits(shared[j].d[i][l], own[j].d[i][l])) << "lane " << l << " joint " << i;
        }
    }
  }
}

TEST(DriverLanes, MetricSumsOfEveryLaneAreTheAccumulatorsBits) {
  const double dt = 0.01;
  const int steps = 300;
  for (const SimdTarget target : available_simd_targets()) {
    SCOPED_TRACE(to_string(target));
    const DriverLaneKernelTable& k = driver_lane_kernels(target);
    LaneMetricRows rows;
    rows.reset();
    std::vector<MetricsAccumulator> lone;
    for (int l = 0; l < kBatchLanes; ++l) {
      rows.settle[l] = 0.5 * l;  // some lanes settle during the run, one at its start, one never
      lone.emplace_back(kJoints, dt, rows.settle[l], 0.1);
    }
    double q[kMaxLinks][kBatchLanes], qd[kMaxLinks][kBatchLanes], tau[kMaxLinks][kBatchLanes], base[kBatchLanes];
    for (int s = 0; s < steps; ++s) {
      const double t = (s + 1) * dt;
      for (int l = 0; l < kBatchLanes; ++l) {
        for (int i = 0; i < kJoints; ++i) {
          q[i][l] = std::sin(0.7 * t * (i + 1) + l);
          qd[i][l] = std::cos(0.3 * t + i) * 0.9;
          tau[i][l] = 10.0 * std::sin(t * (l + 2) + i);
        }
        base[l] = 0.01 * std::sin(t + l);
      }
      if (s == 100) tau[1][6] = NAN;  // a NaN torque: the peaks keep their value, the sums turn NaN
      k.metrics(rows, {kJoints, kBatchLanes, s > 0, t, dt, q, qd, tau, base});
      for (int l = 0; l < kBatchLanes; ++l) {
        double e[kJoints], torque[kJoints], rate[kJoints] = {};
        for (int i = 0; i < kJoints; ++i) {
          e[i] = q[i][l] - qd[i][l];
          torque[i] = tau[i][l];
        }
        lone[l].add(t, e, rate, torque, base[l]);
      }
    }
    for (int l = 0; l < kBatchLanes; ++l) {
      const MetricsAccumulator fresh(kJoints, dt, rows.settle[l], 0.1);
      const Metrics a = lone[l].finish(), b = fresh.finish(rows.lane(l));
      for (std::size_t m = 0; m < metric_names().size(); ++m)
        EXPECT_TRUE(same_bits(metric_value(a, m), metric_value(b, m)))
            << "lane " << l << " " << metric_names()[m] << ": " << metric_value(a, m) << " vs " << metric_value(b, m);
    }
  }
}

TEST(DriverLanes, AccumulatorKnowsTheSumsOfItsOwnSteps) {
  // finish() and finish(sums) of the same steps agree: the sums are the only state besides the peaks.
  MetricsAccumulator acc(1, 1.0, 0.0, 10.0);
  const double e[] = {0.5}, dq[] = {0.0}, tau[] = {2.0};
  acc.add(1.0, e, dq, tau, 0.0);
  MetricSums<double> sums;
  for (int k = 0; k < MetricSums<double>::kCount; ++k) sums.v[k] = MetricSums<double>::initial(k);
  for (double& x : sums.last_tau) x = 0.0;
  lanes::add_metric_step(sums, 1, false, 1.0, 1.0, 0.0, e, tau, 0.0);
  const MetricsAccumulator fresh(1, 1.0, 0.0, 10.0);
  EXPECT_EQ(metrics_to_json(acc.finish()), metrics_to_json(fresh.finish(sums)));
  EXPECT_DOUBLE_EQ(fresh.finish(sums).iae, 0.5);
}

}  // namespace
}  // namespace ftclab
