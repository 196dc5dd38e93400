// The JSON Schemas of the documents users write by hand: what `ftclab schema
// KIND` prints and GET /api/v1/schemas/{kind} serves (docs/scenario.md, "Schema").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ftclab::server {

// The kinds that have a schema, in the order `ftclab schema --list` prints them.
const std::vector<std::string>& schema_kinds();

// The schema of `kind`, nullopt for a kind without one. Built from the
// parsers' own field descriptions and the controller registry at the time
// of the call (plugins included once loaded).
std::optional<nlohmann::json> document_schema(const std::string& kind);

}  // namespace ftclab::server
