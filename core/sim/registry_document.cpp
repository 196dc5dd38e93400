#include "core/sim/registry_document.hpp"

#include "core/controllers/registry.hpp"
#include "core/controllers/registry_json.hpp"
#include "core/sim/metrics.hpp"

namespace ftclab {

nlohmann::json registry_document() {
  nlohmann::json all = nlohmann::json::array();
  for (const ControllerDescription* c : registered_controllers()) all.push_back(controller_json(*c));
  return {{"controllers", all}, {"metrics", metric_descriptions_json()}};
}

}  // namespace ftclab
