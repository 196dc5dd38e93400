// Typed input error: a JSON Pointer to the offending field and a message.
// The CLI maps it to exit code 2, the server to HTTP 400.
#pragma once

#include <stdexcept>
#include <string>

namespace ftclab {

class SpecError : public std::runtime_error {
 public:
  // `path` "" is the whole document when `whole_document`; otherwise the
  // error is about no field at all (a command-line argument, an unreadable
  // file), and the CLI prints no path for it.
  SpecError(std::string path, const std::string& message, bool whole_document = false)
      : SpecError(cut(std::move(path)), cut(message), whole_document, 0) {}

  // A value outside its valid set, kept in its two parts so that a caller can
  // quote the bound without the value: message() is "must be > 0, got -1".
  static SpecError out_of_range(std::string path, std::string requirement, const std::string& got) {
    SpecError e(std::move(path), requirement + ", got " + got);
    e.requirement_ = cut(std::move(requirement));
    return e;
  }

  // A path or message longer than this is cut (a 20-MB key or value quoted
  // back would flood a log or a reply); short ones, all real ones, stay whole.
  static constexpr std::size_t kMaxTextBytes = 2000;

  // The same error for a document embedded at `prefix` ("/campaign"): the
  // path gains the prefix, the message and the requirement stay.
  SpecError under(const std::string& prefix) const {
    SpecError e(prefix + path_, message_);
    e.requirement_ = requirement_;
    return e;
  }

  const std::string& path() const { return path_; }       // JSON Pointer, "" for the whole document
  const std::string& message() const { return message_; }  // without the path
  // "must be > 0" for an out_of_range error, else "".
  const std::string& requirement() const { return requirement_; }
  // Whether path() names a place in a document, "" (printed "/") included.
  bool names_field() const { return !path_.empty() || whole_document_; }

 private:
  SpecError(std::string path, std::string message, bool whole_document, int)
      : std::runtime_error((path.empty() ? std::string("/") : path) + ": " + message),
        path_(std::move(path)),
        message_(std::move(message)),
        whole_document_(whole_document) {}
  // Cut at a UTF-8 character boundary, with the number of bytes left out.
  static std::string cut(std::string s) {
    if (s.size() <= kMaxTextBytes) return s;
    std::size_t n = kMaxTextBytes;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
    const std::size_t left_out = s.size() - n;
    s.resize(n);
    return s + "... (" + std::to_string(left_out) + " more bytes)";
  }

  std::string path_;
  std::string message_;
  std::string requirement_;
  bool whole_document_;
};

// An exception's message for a result row, never empty.
inline std::string message_of(const std::exception& e) {
  const std::string m = e.what();
  return m.empty() ? std::string("exception without a message") : m;
}

}  // namespace ftclab
