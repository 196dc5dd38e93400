// ftclab simulate FILE [--controller C] [--set /pointer=JSON ...] [--trace out.csv] [--describe]
#include <cstdio>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/set_overrides.hpp"
#include "cli/stop_signals.hpp"
#include "cli/csv_trace_file.hpp"
#include "core/controllers/registry.hpp"
#include "core/model/robot_geometry.hpp"
#include "core/model/spatial_robot.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/error.hpp"
#include "core/util/json_parse.hpp"
#include "core/util/json_text.hpp"

namespace ftclab::cli {
namespace {

struct SimulateArgs {
  std::string file;
  std::string controller;
  std::vector<std::string> sets;
  std::string trace;
  bool describe = false;
};

// The robot's actuated joints in the order every per-joint array follows.
void describe_robot(const Scenario& s) {
  const nlohmann::json g = robot_geometry(s.robot);
  const auto& bodies = g["bodies"];
  double mass = 0;
  for (const auto& b : bodies) mass += b["mass"].get<double>();
  std::printf("%s robot: %d actuated joints, %zu bodies, total mass %g kg\n", g["kind"].get<std::string>().c_str(),
              s.n(), bodies.size(), mass);
  std::printf("%-3s %-20s %-20s %-20s %-26s %-19s %s\n", "#", "joint", "moves", "parent body", "axis (joint frame)",
              "effort limit [N m]", "velocity limit [rad/s]");
  for (int j = 0; j < s.n(); ++j) {
    for (const auto& b : bodies) {
      if (b["joint"] != j) continue;
      const auto& a = b["axis"];
      char axis[64];
      std::snprintf(axis, sizeof axis, "(%.4g, %.4g, %.4g)", a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
      const auto limit = [](const nlohmann::json& v) {
        char text[32] = "-";
        if (!v.is_null()) std::snprintf(text, sizeof text, "%g", v.get<double>());
        return std::string(text);
      };
      std::printf("%-3d %-20s %-20s %-20s %-26s %-19s %s\n", j, g["joints"][j].get<std::string>().c_str(),
                  b["name"].get<std::string>().c_str(),
                  bodies[b["parent"].get<int>()]["name"].get<std::string>().c_str(), axis,
                  limit(g["effort_limit"][j]).c_str(), limit(g["velocity_limit"][j]).c_str());
    }
  }
  for (const auto& [name, position] : g["locked_positions"].items())
    std::printf("locked: %s at %g\n", name.c_str(), position.get<double>());
}

// What the URDF reader accepted but found suspicious, on stderr.
void print_robot_warnings(const Scenario& s) {
  if (!s.robot.is_spatial()) return;
  for (const std::string& w : s.robot.spatial->warnings) std::cerr << "warning: " << w << "\n";
}

// The file's scenario with --controller and the --set overrides (with_sets).
Scenario scenario_with_overrides(const SimulateArgs& args) {
  nlohmann::json doc = read_scenario_document(args.file);
  if (!args.controller.empty() && doc.is_object())  // that controller with its default gains
    doc["controller"] = {{"type", controller_named(args.controller, "/controller/type").name}};
  return scenario_from_json(
      with_sets(std::move(doc), args.sets, [](const nlohmann::json& d) { return scenario_to_json(scenario_from_json(d)); }));
}

int run(const SimulateArgs& args) {
  const Scenario scenario = scenario_with_overrides(args);
  print_robot_warnings(scenario);
  if (args.describe) {
    describe_robot(scenario);
    return kExitOk;
  }
  // The trace is streamed to its file (published whole at the end), so a
  // long run's trace costs disk, not memory.
  std::unique_ptr<CsvTraceFile> trace;
  if (!args.trace.empty()) trace = std::make_unique<CsvTraceFile>(args.trace);
  SimOptions options;
  options.trace_sink = trace.get();
  options.cancel = &stop_requested();
  SimResult result;
  {
    const StopSignals signals;
    result = simulate(scenario, options);
  }
  if (result.interrupted) {
    std::cerr << "ftclab simulate: interrupted; nothing written\n";
    return kExitInterrupted;
  }
  if (trace) trace->commit();
  std::cout << json_text(simulate_result_json(result.metrics), 2) << "\n";
  return kExitOk;
}

}  // namespace

Action add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "Run one closed-loop simulation and print its metrics as JSON");
  sub->add_option("file", args->file, "Scenario JSON file")->required();
  sub->add_option("--controller", args->controller, "Override the controller (one of `ftclab controllers`), with its default gains");
  sub->add_option("--set", args->sets, "Override a field: /json/pointer=JSON (repeatable)");
  sub->add_option("--trace", args->trace, "Write the time series to this CSV file");
  sub->add_flag("--describe", args->describe,
                "Print the robot's actuated joints in the order per-joint arrays follow (with their names), and exit");
  return [args] { return run(*args); };
}

}  // namespace ftclab::cli
