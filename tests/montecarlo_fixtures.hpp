// Small campaigns for the Monte-Carlo tests: short runs (2 s at 1 ms, settle
// at 1 s) so that the suite stays fast, also under the sanitizers.
#pragma once

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/util/error.hpp"

namespace ftclab::testing {

using nlohmann::json;

// The paper robot, both actuators faulty, short horizon, a little sensor
// noise so that the per-sample noise seed matters.
inline json short_scenario() {
  return json::parse(R"({
    "simulation": {"duration": 2.0, "dt": 0.001},
    "evaluation": {"settle_time": 1.0},
    "sensors": {"angle_noise_std": 1e-5},
    "faults": [
      {"actuator": 0, "start": 0.5, "effectiveness": 0.7},
      {"actuator": 1, "start": 0.8, "effectiveness": 0.8}
    ]
  })");
}

inline json short_campaign(int samples = 24) {
  json doc = {{"scenario", short_scenario()}, {"controllers", {"aftc", "ctc"}}, {"samples", samples}, {"seed", 7}};
  doc["dispersions"] = json::parse(R"([
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/faults/1/start", "distribution": "uniform", "low": 0.2, "high": 1.5},
    {"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5},
    {"path": "/plant/base_mass_scale", "distribution": "normal", "mean": 1, "std": 0.05, "low": 0.8, "high": 1.2}
  ])");
  return doc;
}

// The SpecError that parsing `doc` throws (fails the test if none).
inline SpecError spec_error(const json& doc) {
  try {
    campaign_from_json(doc);
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "no SpecError for " << doc.dump();
  return SpecError("<none>", "<none>");
}

}  // namespace ftclab::testing
