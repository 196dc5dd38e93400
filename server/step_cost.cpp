#include "server/step_cost.hpp"

#include <algorithm>

#include "core/loop/lane_simulate.hpp"

namespace ftclab::server {
namespace {

// Microseconds per step, fitted to `bench/step_cost.py` on a 2-vCPU AMD EPYC
// (table in docs/server.md): planar robots in lanes grow with the links,
// longer chains and plugin laws (measured off the fixed kernels; an upper
// envelope of the run-time link count's kernels too) with the dense n x n solve, spatial ones
// (a lone run on the lane driver) with the passes over their bodies; every fault event adds a look-up.
constexpr double kLaneMicrosPerLink = 0.42;
constexpr double kPlanarMicrosPerLink = 0.58, kPlanarMicrosPerLinkCubed = 0.0104;
constexpr double kSpatialMicros = 2.5, kSpatialMicrosPerJoint = 2.1;
constexpr double kMicrosPerFault = 0.001;
constexpr int kFaultsWithinReference = 10;  // a few events cost nothing measurable (the reference's margin)
constexpr double kReferenceMicros = 2 * kLaneMicrosPerLink;  // the paper's 2-link robot in lanes, its dearest law

double micros_per_step(const Scenario& s) {
  const double n = s.n();
  double plant = 0;
  if (s.robot.is_spatial()) plant = kSpatialMicros + kSpatialMicrosPerJoint * n;
  else if (runs_on_fixed_lane_kernels(s)) plant = kLaneMicrosPerLink * n;
  else plant = kPlanarMicrosPerLink * n + kPlanarMicrosPerLinkCubed * n * n * n;
  const auto faults = static_cast<double>(std::max<std::size_t>(s.faults.size(), kFaultsWithinReference));
  return plant + kMicrosPerFault * (faults - kFaultsWithinReference);
}

}  // namespace

double step_cost(const Scenario& s) { return std::max(1.0, micros_per_step(s) / kReferenceMicros); }

}  // namespace ftclab::server
