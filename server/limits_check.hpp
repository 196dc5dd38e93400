// The service's limits (Limits, jobs.hpp) on scenarios, campaigns, tuning
// and falsification runs, checked at the worst case a job can reach; each
// violation a SpecError at the JSON Pointer of the field that breaks it.
//
// A job's work is counted in reference steps: the steps of its longest
// simulation (duration / dt at the corner of its dispersions or box that
// maximises it) times what one of its steps costs (step_cost.hpp, the
// dearest of the job's controllers) times the simulations it may run.
#pragma once

#include <string>
#include <vector>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/scenario/scenario.hpp"
#include "server/jobs.hpp"

namespace ftclab::server {

// Links, dt and steps of one scenario; paths under `prefix` ("" or "/scenario").
void check_scenario_limits(const Scenario& s, const std::string& prefix, const Limits& limits);

// A value that some simulation of a job gives a scenario field, and the
// JSON Pointer of the spec's field that gives it (a dispersion's "high", a
// box's "low"). Where a field has such values they replace its nominal one.
struct ReachableValue {
  std::string field;  // "/simulation/duration", "/simulation/dt"; other fields do not change the steps
  double value;
  std::string at;
};

// The longest simulation of a job: duration / dt at the worst corner, with
// the pointer to blame when it is too long, and the reference steps that
// each of its steps costs.
struct WorstSimulation {
  double steps;
  std::string at;
  double step_cost = 1;
};

// The worst corner over `reachable` (nominal values where a field has none;
// the nominal scenario is checked by check_scenario_limits at `scenario_at`
// first). dt below min_dt is refused at the value that reaches it; steps
// above max_steps at the value that moves them most from the nominal. The
// step cost is the dearest of the nominal's controller and `controllers`
// (the other controllers the job runs on the same robot).
WorstSimulation check_worst_simulation(const Scenario& nominal, const std::string& scenario_at,
                                       const std::vector<ReachableValue>& reachable, const Limits& limits,
                                       const std::vector<std::string>& controllers = {});

// The values that a campaign's dispersions reach (every support point of
// the dispersions of duration and dt); pointers under `prefix`.
std::vector<ReachableValue> reachable_values(const CampaignSpec& spec, const std::string& prefix);

// Samples, the nominal scenario and the worst simulation of a campaign;
// paths under `prefix` ("" for a campaign document, "/campaign" inside a tune spec).
WorstSimulation check_campaign_limits(const CampaignSpec& spec, const Limits& limits, const std::string& prefix = "");

// One factor of a job's simulation count, for the message and the blame.
struct WorkFactor {
  double count;
  std::string what;  // "samples", "controllers", "evaluations"
  std::string at;    // its pointer ("" for one the spec does not name)
};

// The job's total work: `worst` steps times their cost times the sum over `terms`, each the
// product of its factors (a tune: evaluations x training samples +
// 2 x validation samples), against max_total_steps. The error is at the
// factor with the largest count in the largest term.
void check_total_work(const WorstSimulation& worst, const std::vector<std::vector<WorkFactor>>& terms,
                      const Limits& limits);

}  // namespace ftclab::server
