// Nothing is half-written: outputs go to a temporary file beside the target,
// are flushed to disk, and renamed into place.
#pragma once

#include <string>
#include <string_view>

namespace ftclab {

// A file written in pieces and published whole: the text goes to a
// temporary file beside `path`; commit() flushes it to disk and renames it
// into place. Destroyed without commit() (an error, a cancelled run), it
// removes the temporary file and leaves `path` as it was. Methods throw
// std::runtime_error with the path and the reason on failure (StorageError
// when the storage refused: no space, an I/O error). A path that is a
// symbolic link writes its target; one that names a directory, a device, a
// FIFO or a socket is refused (SpecError) before anything is written.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // creates missing parent folders
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view text);
  void commit();

 private:
  [[noreturn]] void fail(const char* what);
  std::string path_, tmp_;
  int fd_ = -1;
};

// Writes `content` to `path` atomically (an AtomicFile written once).
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace ftclab
