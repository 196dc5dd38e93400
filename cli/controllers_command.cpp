// ftclab controllers [--markdown]: the controller registry as JSON (the
// document GET /api/v1/controllers serves), or as the gain table of
// docs/scenario.md (a test keeps the page equal to it).
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/controllers/registry.hpp"
#include "core/sim/registry_document.hpp"
#include "core/util/number_text.hpp"

namespace ftclab::cli {
namespace {


// As the field tables of docs/scenario.md write units: "–" for a pure number;
// "none" where the law fixes no unit (a weight whose unit follows an exponent).
std::string unit_text(const GainDescription& g) {
  if (!g.unit) return "none";
  return g.unit->empty() ? "–" : *g.unit;
}

std::string gain_table() {
  std::string out = "| type | key | kind | unit | default | valid | tuning scale |\n|---|---|---|---|---|---|---|\n";
  for (const ControllerDescription* c : registered_controllers()) {
    bool first = true;
    for (const GainDescription& g : c->gains) {
      const std::string valid = g.range.text();
      out += "| " + (first ? "`" + c->name + "`" : std::string()) + " | `" + g.name + "` | " +
             (g.kind == GainKind::scalar ? "scalar" : "per joint") + " | " + unit_text(g) + " | " + number_text(g.default_value) + " | " + valid +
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
      app.add_subcommand("controllers", "Print every registered controller (gains, ranges, states, estimates) and the run metrics, with their units, as JSON");
  sub->add_flag("--markdown", *markdown, "Print the gain table of docs/scenario.md instead");
  return [markdown] {
    if (*markdown) std::cout << gain_table();
    else std::cout << registry_document().dump(2) << "\n";
    return kExitOk;
  };
}

}  // namespace ftclab::cli
