#include "core/sim/simulate.hpp"

#include <algorithm>

#include "core/controllers/registry.hpp"
#include "core/loop/lane_simulate.hpp"
#include "core/loop/spatial_plant.hpp"
#include "core/scenario/scenario_json.hpp"

namespace ftclab {

std::size_t trace_column_count(const Scenario& s) {
  // A planar robot's trace has no pose columns: base_angle says it all.
  const std::vector<std::string> pose =
      s.robot.is_spatial() ? SpatialPlant<Eigen::Dynamic>::pose_columns() : std::vector<std::string>{};
  const int states = make_controller<Eigen::Dynamic>(s.controller, s.n())->state_size();
  return 2 + pose.size() + 6 * static_cast<std::size_t>(s.n()) + static_cast<std::size_t>(std::max(states, 0));
}

SimResult simulate(const Scenario& scenario, const SimOptions& options) {
  // A scenario built in code gets the checks of one read from JSON (per-joint
  // arrays of length n among them): nothing below reads past an array.
  validate(scenario);
  return simulate_validated(scenario, options);
}

SimResult simulate_validated(const Scenario& scenario, const SimOptions& options) {
  // Every robot runs on the lane driver (core/loop/lane_simulate.cpp), a lone
  // run as a batch of one, so that a lone run and its lane agree.
  return simulate_lone(scenario, options);
}

}  // namespace ftclab
