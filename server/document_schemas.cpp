#include "server/document_schemas.hpp"

#include "core/montecarlo/campaign_schema.hpp"
#include "core/scenario/scenario_schema.hpp"
#include "server/optimizer_jobs.hpp"

namespace ftclab::server {

const std::vector<std::string>& schema_kinds() {
  static const std::vector<std::string> kinds = [] {
    std::vector<std::string> k = {"scenario", "campaign"};
    if (optimizer_available()) k.insert(k.end(), {"tune", "falsify", "compare"});
    return k;
  }();
  return kinds;
}

std::optional<nlohmann::json> document_schema(const std::string& kind) {
  if (kind == "scenario") return scenario_schema();
  if (kind == "campaign") return campaign_schema();
  return optimizer_document_schema(kind);
}

}  // namespace ftclab::server
