#include "core/reproduce/paper.hpp"

#include <stdexcept>

#include "core/controllers/registry.hpp"

namespace ftclab {

const std::vector<std::string>& paper_scenario_names() {
  static const std::vector<std::string> names{"healthy", "fault1", "fault2"};
  return names;
}

const std::vector<std::string>& paper_controllers() {
  static const std::vector<std::string> names{"aftc", "ntsmc", "ctc"};
  return names;
}

Scenario paper_scenario(const std::string& name, const std::string& controller) {
  Scenario s;
  s.controller = default_controller_params(controller_description(controller), s.n());
  auto fault = [](int actuator, double start, double effectiveness) {
    FaultEvent e;
    e.actuator = actuator;
    e.start = start;
    e.effectiveness = effectiveness;
    return e;
  };
  if (name == "healthy") {
  } else if (name == "fault1") {
    s.faults = {fault(0, 5.0, 0.7), fault(1, 8.0, 0.8)};
  } else if (name == "fault2") {
    s.faults = {fault(0, 5.0, 0.48), fault(1, 8.0, 0.32)};
  } else {
    throw std::invalid_argument("unknown paper scenario '" + name + "' (healthy, fault1, fault2)");
  }
  return s;
}

std::string paper_claim(const std::string& scenario, const std::string& controller) {
  if (controller == "aftc") return "error within 0.01 rad";
  if (controller == "ctc") return "error does not converge";
  if (controller == "ntsmc") {
    if (scenario == "healthy") return "error within 0.01 rad";
    if (scenario == "fault1") return "closed loop turns unstable";
    return "worse than in fault 1";
  }
  return "";
}

bool paper_claim_holds(const std::vector<PaperRun>& runs, std::size_t index) {
  const PaperRun& run = runs.at(index);
  const Metrics& m = run.result.metrics;
  const bool within = !m.diverged && m.max_error_after_settle < 0.01;
  if (run.controller == "aftc") return within;
  if (run.controller == "ctc") return !within;
  if (run.controller == "ntsmc") {
    if (run.scenario == "healthy") return within;
    if (run.scenario == "fault1") return !within;
    for (const PaperRun& other : runs)
      if (other.scenario == "fault1" && other.controller == run.controller)
        return m.diverged || (!other.result.metrics.diverged &&
                              m.max_error_after_settle > other.result.metrics.max_error_after_settle);
  }
  return false;
}

std::vector<PaperRun> run_paper_reproduction(bool record_traces) {
  std::vector<PaperRun> runs;
  SimOptions options;
  options.record_trace = record_traces;
  for (const std::string& name : paper_scenario_names())
    for (const std::string& c : paper_controllers())
      runs.push_back({name, c, simulate(paper_scenario(name, c), options)});
  return runs;
}

}  // namespace ftclab
