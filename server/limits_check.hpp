// The service's limits (Limits, jobs.hpp) on scenarios and campaigns, each
// violation a SpecError at the JSON Pointer of the field that breaks it.
#pragma once

#include <string>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/scenario/scenario.hpp"
#include "server/jobs.hpp"

namespace ftclab::server {

// Links, dt and steps of one scenario; paths under `prefix` ("" or "/scenario").
void check_scenario_limits(const Scenario& s, const std::string& prefix, const Limits& limits);

// Samples, the nominal scenario, and the ends of the dispersions of
// /simulation/duration and /simulation/dt (a sample may reach them); paths
// under `prefix` ("" for a campaign document, "/campaign" inside a tune spec).
void check_campaign_limits(const CampaignSpec& spec, const Limits& limits, const std::string& prefix = "");

}  // namespace ftclab::server
