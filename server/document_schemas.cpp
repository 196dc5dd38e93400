#include "server/document_schemas.hpp"

#include "core/scenario/scenario_schema.hpp"

namespace ftclab::server {

const std::vector<std::string>& schema_kinds() {
  static const std::vector<std::string> kinds = {"scenario"};
  return kinds;
}

std::optional<nlohmann::json> document_schema(const std::string& kind) {
  if (kind == "scenario") return scenario_schema();
  return std::nullopt;
}

}  // namespace ftclab::server
