// "--set /json/pointer=JSON" (repeatable), the same for every command that
// takes it (simulate on the scenario, mc on the campaign document).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ftclab::cli {

// Sets the field of one "--set /a/b=JSON" in `doc`: the value is JSON text,
// read by the one strict parser (a number beyond a double or a duplicate key
// is an error at the pointer); text that is not JSON at all is a string.
// `as_written`: as set_by_pointer's (core/scenario/scenario_json.hpp).
void apply_set(nlohmann::json& doc, const std::string& assignment, bool as_written);

// `doc` with every override applied in order, validated once after them (by
// the caller's parse): an override can repair an invalid file. On a document
// that `normalise` accepts, the overrides address its normalised document,
// where every field exists; on one that it refuses, the document as written
// (a missing member is added and then validated).
nlohmann::json with_sets(nlohmann::json doc, const std::vector<std::string>& sets,
                         const std::function<nlohmann::json(const nlohmann::json&)>& normalise);

}  // namespace ftclab::cli
