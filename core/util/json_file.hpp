// Reading the files a user names (specs, scenarios, shard outputs): errors
// are SpecErrors that name the file, what it was meant to be, and the JSON
// Pointer of the field that named it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace ftclab {

// The most a spec, scenario or URDF file may hold (docs/cli.md): a bound on
// what a mistaken or hostile path (a huge file) makes ftclab read.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

// The whole file. `what` says what it is ("scenario file"); `error_path` is
// the pointer the error carries ("" for a command-line argument). Only a
// regular file of at most `max_bytes` is read: a directory, a device
// (/dev/zero), a FIFO (never waited on) or a socket is a SpecError, as is a
// larger file.
std::string read_file_text(const std::string& file, const std::string& error_path, const std::string& what,
                           std::size_t max_bytes = kMaxInputFileBytes);

// The file parsed as JSON by parse_json_text (json_parse.hpp): invalid JSON,
// a duplicate key, a number beyond a double or too deep a nesting is a
// JsonTextError that names the file, at the JSON Pointer of the place in the
// document, under `document_path` (where the document sits in the one that
// named it: "/scenario" for a campaign's scenario_file; "" for a file of its own).
nlohmann::json read_json_file(const std::string& file, const std::string& error_path, const std::string& what,
                              const std::string& document_path = "");

// A scenario document whose robot names a "urdf_file" (read relative to
// `dir`) gets the file's text as its "urdf" instead (SpecError at
// at + "/robot/urdf_file"). The service never reads such files.
void inline_urdf_file(nlohmann::json& scenario, const std::filesystem::path& dir, const std::string& at);

// A spec document (campaign, tune, falsify; `what` says which): an object,
// in which the object at `at` (a JSON Pointer, "" for the top) may name a
// "scenario_file" instead of giving its "scenario". That file, read relative
// to the spec file's folder, replaces it (SpecError at at + "/scenario_file");
// then the scenario's urdf_file is inlined (relative to its own file's folder).
nlohmann::json read_spec_file(const std::string& file, const std::string& what, const std::string& at);

}  // namespace ftclab
