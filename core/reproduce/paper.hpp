// The source paper's three scenarios and what it claims about them, and the
// 3 scenarios x 3 controllers reproduction run.
#pragma once

#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "core/sim/simulate.hpp"

namespace ftclab {

// "healthy", "fault1", "fault2".
const std::vector<std::string>& paper_scenario_names();

// The controllers the paper compares, in its order: AFTC, NTSMC, CTC.
const std::vector<std::string>& paper_controllers();

// The paper setup (the scenario defaults) with the named fault case:
// fault1: actuator 0 -> 0.7 at 5 s, actuator 1 -> 0.8 at 8 s;
// fault2: actuator 0 -> 0.48 at 5 s, actuator 1 -> 0.32 at 8 s.
// Throws std::invalid_argument for another name.
Scenario paper_scenario(const std::string& name, const std::string& controller = paper_controllers().front());

// The source's claim for one run, in words.
std::string paper_claim(const std::string& scenario, const std::string& controller);

struct PaperRun {
  std::string scenario;
  std::string controller;
  SimResult result;
};

// Whether runs[index] bears out its source claim. Claims about NTSMC under
// faults are relative ("worse than in fault 1"), hence the whole set.
bool paper_claim_holds(const std::vector<PaperRun>& runs, std::size_t index);

// All 9 runs, scenarios in paper order, controllers AFTC, NTSMC, CTC.
std::vector<PaperRun> run_paper_reproduction(bool record_traces);

}  // namespace ftclab
