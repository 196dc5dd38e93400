#include "core/util/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/util/error.hpp"
#include "core/util/storage_error.hpp"

namespace ftclab {
namespace {

// The file that gets written: a symbolic link's final target (the link
// stays), and only ever a regular file. Renaming over a device, a FIFO or a
// socket would replace it (run as root, `--trace /dev/full` replaced the
// system's /dev/full), so those are refused as bad input.
std::string regular_target(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path target(path);
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    target = fs::weakly_canonical(target, ec);
    if (ec) throw SpecError("", "cannot write '" + path + "': cannot resolve the symbolic link: " + ec.message());
  }
  const fs::file_status st = fs::status(target, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw SpecError("", "cannot write '" + path + "': " +
                            (fs::is_directory(st) ? "it is a directory" : "it is not a regular file (a device, FIFO or socket)"));
  return target.string();
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(regular_target(path)) {
  namespace fs = std::filesystem;
  const fs::path target(path_);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  static std::atomic<unsigned> counter{0};
  tmp_ = path_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("open");
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
}

void AtomicFile::fail(const char* what) {
  const int err = errno;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  tmp_.clear();
  const std::string message = "cannot write '" + path_ + "': " + what + ": " + std::strerror(err);
  if (is_storage_errno(err)) throw StorageError(path_, is_no_space_errno(err), message);
  throw std::runtime_error(message);
}

void AtomicFile::write(std::string_view text) {
  if (fd_ < 0) throw std::logic_error("AtomicFile::write after commit or failure: " + path_);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd_, text.data() + done, text.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    done += static_cast<std::size_t>(w);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw std::logic_error("AtomicFile::commit twice or after failure: " + path_);
  if (::fsync(fd_) != 0) fail("fsync");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("close");
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail("rename");
  tmp_.clear();
}

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.write(content);
  file.commit();
}

}  // namespace ftclab
