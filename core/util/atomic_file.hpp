// Nothing is half-written: outputs go to a temporary file beside the target,
// are flushed to disk, and renamed into place.
#pragma once

#include <string>

namespace ftclab {

// Writes `content` to `path` atomically; creates missing parent folders.
// Throws std::runtime_error with the path and the reason on failure.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace ftclab
