// Reading the files a user names (specs, scenarios, shard outputs): errors
// are SpecErrors that name the file, what it was meant to be, and the JSON
// Pointer of the field that named it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ftclab {

// The whole file. `what` says what it is ("scenario file"); `error_path` is
// the pointer the error carries ("" for a command-line argument).
std::string read_file_text(const std::string& file, const std::string& error_path, const std::string& what);

// The file parsed as JSON (invalid JSON is a SpecError with the parser's message).
nlohmann::json read_json_file(const std::string& file, const std::string& error_path, const std::string& what);

}  // namespace ftclab
