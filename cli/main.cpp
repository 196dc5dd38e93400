// ftclab: Monte-Carlo robustness and gain tuning for fault-tolerant control of
// free-floating space robots. Exit codes: 0 done, 2 invalid input, 1 otherwise.
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.hpp"
#include "core/util/error.hpp"

int main(int argc, char** argv) {
  using namespace ftclab::cli;
  CLI::App app{"ftclab: robustness and gain tuning for fault-tolerant control of free-floating space robots"};
  app.require_subcommand(1);
  const std::vector<std::pair<std::string, Action>> actions = {
      {"simulate", add_simulate_command(app)},
      {"reproduce", add_reproduce_command(app)},
      {"mc", add_mc_command(app)},
      {"tune", add_tune_command(app)},
      {"falsify", add_falsify_command(app)},
      {"serve", add_serve_command(app)},
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitInvalidInput;
  }
  try {
    for (const auto& [name, action] : actions)
      if (app.got_subcommand(name)) return action();
  } catch (const ftclab::SpecError& e) {
    std::cerr << "ftclab: invalid input: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "ftclab: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}
