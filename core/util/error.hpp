// Typed input error: a JSON Pointer to the offending field and a message.
// The CLI maps it to exit code 2, the server to HTTP 400.
#pragma once

#include <stdexcept>
#include <string>

namespace ftclab {

class SpecError : public std::runtime_error {
 public:
  SpecError(std::string path, const std::string& message)
      : std::runtime_error((path.empty() ? std::string("/") : path) + ": " + message),
        path_(std::move(path)),
        message_(message) {}
  const std::string& path() const { return path_; }       // JSON Pointer, "" for the whole document
  const std::string& message() const { return message_; }  // without the path

 private:
  std::string path_;
  std::string message_;
};

}  // namespace ftclab
