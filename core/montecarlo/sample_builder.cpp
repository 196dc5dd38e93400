#include "core/montecarlo/sample_builder.hpp"

#include <algorithm>

#include "core/montecarlo/dispersion.hpp"
#include "core/scenario/scenario_json.hpp"

namespace ftclab {

SampleBuilder::SampleBuilder(const CampaignSpec& spec)
    : dispersions_(spec.dispersions), draws_noise_seed_(spec.draws_noise_seed()) {
  try {
    base_ = read_scenario(spec.scenario);
    for (std::size_t d = 0; d < dispersions_.size(); ++d)
      draws_.push_back({d, scenario_setter(base_, spec.scenario, dispersions_[d].path)});
    // The reader's order, so that of two draws it would refuse the first refused is the reader's first.
    std::stable_sort(draws_.begin(), draws_.end(),
                     [](const Draw& a, const Draw& b) { return a.field.order < b.field.order; });
  } catch (...) {
    error_ = std::current_exception();
  }
}

Scenario SampleBuilder::build(const double* codes, std::uint64_t noise_seed) const {
  if (error_) std::rethrow_exception(error_);
  Scenario s = base_;
  bool robot_changed = false;  // a URDF field was set: the robot is read again before the fields after it
  for (const Draw& draw : draws_) {
    if (robot_changed && !draw.field.reshapes_robot) {
      read_robot_again(s);
      robot_changed = false;
    }
    const Dispersion& d = dispersions_[draw.dispersion];
    const double code = codes[draw.dispersion];
    if (is_continuous(d)) draw.field.set(s, nlohmann::json(code));
    else draw.field.set(s, d.values.at(static_cast<std::size_t>(code)));
    robot_changed = robot_changed || draw.field.reshapes_robot;
  }
  if (robot_changed) read_robot_again(s);
  if (draws_noise_seed_) s.simulation.seed = noise_seed;
  validate(s);
  return s;
}

}  // namespace ftclab
