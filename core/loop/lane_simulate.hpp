// The closed-loop driver of every robot: planar chains of 1 to kMaxLinks
// links and spatial (URDF) robots of 1 to kMaxLinks joints, under any
// registered law, step in batches of up to kBatchLanes samples on the kernels
// of the active instruction set — planar: kernels of a fixed link count for 1
// to 3 links (lane_kernels.hpp), of a run-time one beyond; spatial: the
// kernels of spatial_lane_block.hpp. A built-in law (built_in_laws.hpp) runs
// inside the kernels, any other (a plugin's) is called lane by lane from
// them. A lone run (simulate(), with or without a trace) is the same driver
// on the T = double kernels, a batch of one, so a sample's metrics are the
// same bits whichever way, and next to whichever samples, it ran.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/loop/lane_kernels.hpp"
#include "core/sim/simulate.hpp"

namespace ftclab {

// Whether `s` is a planar robot on the kernels of a fixed link count (1 to 3
// links) with its law inside them (a built-in law): the cheapest steps.
bool runs_on_fixed_lane_kernels(const Scenario& s);

// One run on the T = double kernels; what simulate() does. `s` must have
// passed validate().
SimResult simulate_lone(const Scenario& s, const SimOptions& options);

struct BatchRun {
  SimResult result;
  std::string error;  // the run failed (an invalid scenario, a law that threw): its result is empty
};

// Runs every scenario once: those that share a batch shape (robot, links,
// law, dt, steps, control period) together in lanes of `target`. Each result
// equals simulate(scenarios[i], options);
// options.record_trace and trace_sink are not supported here (a trace is a
// lone run). A cancel request interrupts the runs in flight.
// With Validated::yes every scenario has passed validate() (a campaign's
// samples) and is not checked again.
std::vector<BatchRun> simulate_batch(std::span<const Scenario* const> scenarios, const SimOptions& options,
                                     SimdTarget target = active_simd_target(), Validated validated = Validated::no);

}  // namespace ftclab
