// The source paper's 3 x 3 runs against the figures of an independent
// implementation of the same equations (docs/reproduction.md), and the
// example files against the built-in paper scenarios.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/model/spatial_robot.hpp"
#include "core/reproduce/paper.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"
#include "core/util/json_file.hpp"

namespace ftclab {
namespace {

TEST(Reproduction, MatchesTheIndependentImplementation) {
  // max_error_after_settle [rad] and the relative tolerance its quoted digits allow.
  const std::map<std::pair<std::string, std::string>, std::pair<double, double>> expected = {
      {{"healthy", "aftc"}, {5.7e-3, 0.03}}, {{"fault1", "aftc"}, {1.0e-3, 0.05}},
      {{"fault2", "aftc"}, {1.0e-3, 0.05}},  {{"healthy", "ctc"}, {0.35, 0.03}},
      {{"fault1", "ctc"}, {0.74, 0.03}},     {{"fault2", "ctc"}, {1.88, 0.03}},
      {{"healthy", "ntsmc"}, {1e-7, 0.5}},   {{"fault1", "ntsmc"}, {8e-6, 0.1}},
      {{"fault2", "ntsmc"}, {0.12, 0.03}},
  };
  const auto runs = run_paper_reproduction(false);
  ASSERT_EQ(runs.size(), 9u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const auto [value, rel] = expected.at({r.scenario, r.controller});
    EXPECT_FALSE(r.result.metrics.diverged);
    EXPECT_NEAR(r.result.metrics.max_error_after_settle, value, rel * value) << r.scenario << " " << r.controller;
    // Every source claim holds except NTSMC turning unstable under fault 1 (docs/reproduction.md).
    const bool expected_to_hold = !(r.scenario == "fault1" && r.controller == "ntsmc");
    EXPECT_EQ(paper_claim_holds(runs, i), expected_to_hold) << r.scenario << " " << r.controller;
  }
}

// ftclab's own figures as docs/reproduction.md prints them (4 significant
// digits, re-measured with exact fault onsets): max_err and rms_err of every
// run within half a unit of the last digit printed. NTSMC chatters, and its
// chattering amplifies a change of the last bit (a compiler's other rounding):
// its rows are held to 1 %. A change of the model or a law shows here first.
TEST(Reproduction, EqualsTheFiguresTheDocumentPrints) {
  struct Printed {
    double max_err, rms_err;
  };
  const std::map<std::pair<std::string, std::string>, Printed> printed = {
      {{"healthy", "aftc"}, {5.634e-03, 6.795e-04}},  {{"healthy", "ntsmc"}, {1.156e-07, 6.951e-08}},
      {{"healthy", "ctc"}, {3.493e-01, 1.188e-01}},   {{"fault1", "aftc"}, {1.016e-03, 1.025e-04}},
      {{"fault1", "ntsmc"}, {7.847e-06, 9.504e-07}},  {{"fault1", "ctc"}, {7.424e-01, 4.257e-01}},
      {{"fault2", "aftc"}, {9.987e-04, 1.039e-04}},   {{"fault2", "ntsmc"}, {1.182e-01, 1.455e-02}},
      {{"fault2", "ctc"}, {1.878e+00, 9.228e-01}},
  };
  // Half a unit of the 4th significant digit of v, or 1 % of v for NTSMC.
  const auto tolerance = [](double v, const std::string& controller) {
    if (controller == "ntsmc") return 0.01 * v;
    return 0.5e-3 * std::pow(10.0, std::floor(std::log10(v))) * (1 + 1e-9);
  };
  const auto runs = run_paper_reproduction(false);
  ASSERT_EQ(runs.size(), printed.size());
  for (const auto& r : runs) {
    const Printed p = printed.at({r.scenario, r.controller});
    const Metrics& m = r.result.metrics;
    EXPECT_NEAR(m.max_error_after_settle, p.max_err, tolerance(p.max_err, r.controller)) << r.scenario << " " << r.controller;
    EXPECT_NEAR(m.rms_error_after_settle, p.rms_err, tolerance(p.rms_err, r.controller)) << r.scenario << " " << r.controller;
  }
}

TEST(Reproduction, ExampleFilesAreThePaperScenarios) {
  for (const std::string& name : paper_scenario_names()) {
    const Scenario from_file = load_scenario_file(std::string(FTCLAB_EXAMPLES_DIR) + "/paper/" + name + ".json");
    EXPECT_EQ(scenario_to_json(from_file), scenario_to_json(paper_scenario(name))) << name;
  }
}

// The paper's robot as URDF (all axes parallel) through the spatial dynamics:
// the AFTC and CTC runs give the planar path's figures to 1e-9. NTSMC
// chatters, which amplifies rounding: on the planar path alone, a base mass
// one part in 4e15 larger moves its fault-2 iae by 2e-6 (relative). Its runs
// are held to 1e-3, its chattering index (torque_variation, the sum of every
// torque jump) and its fault-2 run, which chatters most, to 1e-2. A modelling
// error shows in the AFTC and CTC rows.
TEST(Reproduction, PaperRobotAsUrdfGivesTheSameNineRuns) {
  const std::string urdf =
      read_file_text(std::string(FTCLAB_EXAMPLES_DIR) + "/robots/paper_planar.urdf", "", "URDF file");
  const auto runs = run_paper_reproduction(false);
  ASSERT_EQ(runs.size(), 9u);
  for (const auto& r : runs) {
    Scenario s = paper_scenario(r.scenario, r.controller);
    s.robot.urdf = urdf;
    s.robot.spatial = read_urdf(urdf);
    const Metrics spatial = simulate(s).metrics;
    const auto planar = metrics_to_json(r.result.metrics), got = metrics_to_json(spatial);
    for (const auto& [key, value] : planar.items()) {
      // The URDF gives velocity and effort limits, which the planar robot has not: only the URDF run has the ratios.
      if (key.rfind("max_velocity_ratio", 0) == 0 || key.rfind("max_effort_ratio", 0) == 0) {
        EXPECT_TRUE(value.is_null()) << key;
        EXPECT_TRUE(got[key].is_number()) << key;
        continue;
      }
      if (!value.is_number_float()) {
        EXPECT_EQ(got[key], value) << r.scenario << " " << r.controller << " " << key;
        continue;
      }
      const double a = value.get<double>(), b = got[key].get<double>();
      const double tolerance = r.controller != "ntsmc"                               ? 1e-9
                               : r.scenario == "fault2" || key == "torque_variation" ? 1e-2
                                                                                     : 1e-3;
      // Relative, with figures under 1e-3 (a final base angle of 1e-4 rad) held to 1e-12 absolute.
      EXPECT_LE(std::abs(a - b), tolerance * std::max(std::abs(a), 1e-3))
          << r.scenario << " " << r.controller << " " << key;
    }
  }
}

}  // namespace
}  // namespace ftclab
