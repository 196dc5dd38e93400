// One function per ftclab subcommand: each registers its options on the CLI11
// app and returns the action to run when that subcommand is chosen.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace ftclab::cli {

using Action = std::function<int()>;  // returns the process exit code

Action add_simulate_command(CLI::App& app);
Action add_reproduce_command(CLI::App& app);
Action add_mc_command(CLI::App& app);
Action add_merge_command(CLI::App& app);
Action add_tune_command(CLI::App& app);
Action add_compare_command(CLI::App& app);
Action add_falsify_command(CLI::App& app);
Action add_serve_command(CLI::App& app);
Action add_store_command(CLI::App& app);
Action add_controllers_command(CLI::App& app);
Action add_schema_command(CLI::App& app);
Action add_report_command(CLI::App& app);

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitInvalidInput = 2;
inline constexpr int kExitInterrupted = 130;  // stopped by SIGINT/SIGTERM; partial outputs written (128 + SIGINT)

}  // namespace ftclab::cli
