// A write that the storage refused: no room (the disk is full, a quota, the
// process's file-size limit) or an I/O error. It is a fact about the machine,
// not a fault of the program, so the service reports it by its own codes
// (storage_full, io_error) with the file, not as `internal`.
#pragma once

#include <cerrno>
#include <stdexcept>
#include <string>

namespace ftclab {

class StorageError : public std::runtime_error {
 public:
  // `message` names `file` and says what failed.
  StorageError(std::string file, bool no_space, const std::string& message)
      : std::runtime_error(message), file_(std::move(file)), no_space_(no_space) {}
  const std::string& file() const { return file_; }
  bool no_space() const { return no_space_; }
  // The job error code: "storage_full" or "io_error".
  const char* code() const { return no_space_ ? "storage_full" : "io_error"; }

 private:
  std::string file_;
  bool no_space_;
};

// errno values that mean "no room for this write": no space left, a quota
// reached, a file above the process's size limit (RLIMIT_FSIZE).
inline bool is_no_space_errno(int e) { return e == ENOSPC || e == EDQUOT || e == EFBIG; }

// errno values that are the storage's doing: no room, the device failed,
// the file system went read-only (ext4 does so after errors).
inline bool is_storage_errno(int e) { return is_no_space_errno(e) || e == EIO || e == EROFS; }

}  // namespace ftclab
