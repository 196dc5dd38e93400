// Reading the tune and falsify spec files: the typed reads are the core's
// (core/util/json_reader.hpp); this adds the scenario_file indirection.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/util/json_reader.hpp"

namespace ftclab::spec {

// Reads a JSON spec file (SpecError at "" when unreadable or not JSON) and,
// if the object at `at` (a JSON Pointer, "" for the top) has "scenario_file",
// replaces it with "scenario": that file's JSON, read relative to the spec
// file's folder (SpecError at at + "/scenario_file").
nlohmann::json load_document(const std::string& file, const std::string& at);

}  // namespace ftclab::spec
