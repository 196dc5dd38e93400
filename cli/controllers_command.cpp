// ftclab controllers: the controller registry as JSON (the document that
// GET /api/v1/controllers serves).
#include <iostream>

#include "cli/commands.hpp"
#include "core/controllers/registry_json.hpp"

namespace ftclab::cli {

Action add_controllers_command(CLI::App& app) {
  app.add_subcommand("controllers", "Print every registered controller (gains, ranges, states, estimates) as JSON");
  return [] {
    std::cout << registry_json().dump(2) << "\n";
    return kExitOk;
  };
}

}  // namespace ftclab::cli
