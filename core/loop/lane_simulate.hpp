// The closed-loop driver of planar robots: chains of 1 to kMaxLinks links
// under any registered law step in batches of up to kBatchLanes samples on
// the kernels of the active instruction set (lane_kernels.hpp) — kernels of
// a fixed link count for 1 to 3 links, of a run-time one beyond; a built-in
// law (built_in_laws.hpp) inside the kernels, any other (a plugin's) called
// lane by lane from them. A lone run (simulate(), with or without a trace)
// is the same driver on the T = double kernels, a batch of one, so a
// sample's metrics are the same bits whichever way, and next to whichever
// samples, it ran.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/loop/lane_kernels.hpp"
#include "core/sim/simulate.hpp"

namespace ftclab {

// Whether `s` runs on the lane driver (a planar robot; else a spatial one,
// on simulate.cpp's simulator).
bool runs_in_lanes(const Scenario& s);
// Whether `s` runs on the kernels of a fixed link count (1 to 3 links) with
// its law inside them (a built-in law): the cheapest steps.
bool runs_on_fixed_lane_kernels(const Scenario& s);

// One run of a lane-capable scenario on the T = double kernels; what
// simulate() does for it. `s` must have passed validate().
SimResult simulate_lone(const Scenario& s, const SimOptions& options);

struct BatchRun {
  SimResult result;
  std::string error;  // the run failed (an invalid scenario, a law that threw): its result is empty
};

// Runs every scenario once: those that share a batch shape (links, law, dt,
// steps, control period) together in lanes of `target`, the rest (spatial
// robots) one by one through simulate(). Each result equals simulate(scenarios[i], options);
// options.record_trace and trace_sink are not supported here (a trace is a
// lone run). A cancel request interrupts the runs in flight.
// With Validated::yes every scenario has passed validate() (a campaign's
// samples) and is not checked again.
std::vector<BatchRun> simulate_batch(std::span<const Scenario* const> scenarios, const SimOptions& options,
                                     SimdTarget target = active_simd_target(), Validated validated = Validated::no);

}  // namespace ftclab
