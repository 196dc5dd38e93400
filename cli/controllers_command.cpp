// ftclab controllers [--markdown]: the controller registry as JSON (the
// document GET /api/v1/controllers serves), or as the gain table of
// docs/scenario.md (a test keeps the page equal to it).
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/controllers/registry.hpp"
#include "core/controllers/registry_json.hpp"
#include "core/util/number_text.hpp"

namespace ftclab::cli {
namespace {


std::string gain_table() {
  std::string out = "| type | key | kind | default | valid | tuning scale |\n|---|---|---|---|---|---|\n";
  for (const ControllerDescription* c : registered_controllers()) {
    bool first = true;
    for (const GainDescription& g : c->gains) {
      const std::string valid = g.range.text();
      out += "| " + (first ? "`" + c->name + "`" : std::string()) + " | `" + g.name + "` | " +
             (g.kind == GainKind::scalar ? "scalar" : "per joint") + " | " + number_text(g.default_value) + " | " + valid +
             " | " + (g.log_scale ? "log" : "linear") + " |\n";
      first = false;
    }
  }
  return out;
}

}  // namespace

Action add_controllers_command(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* sub =
      app.add_subcommand("controllers", "Print every registered controller (gains, ranges, states, estimates) as JSON");
  sub->add_flag("--markdown", *markdown, "Print the gain table of docs/scenario.md instead");
  return [markdown] {
    if (*markdown) std::cout << gain_table();
    else std::cout << registry_json().dump(2) << "\n";
    return kExitOk;
  };
}

}  // namespace ftclab::cli
