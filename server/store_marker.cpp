#include "server/store_marker.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ftclab::server {
namespace {

constexpr const char* kHeader = "ftclab high-water 1";

[[noreturn]] void fail(const std::string& what, const std::string& file) {
  throw std::runtime_error(what + " " + file + ": " + std::strerror(errno));
}

void sync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) fail("cannot open", path);
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) fail("cannot fsync", path);
}

}  // namespace

std::string high_water_file(const std::string& store_file) { return store_file + ".high-water"; }

std::optional<HighWater> read_high_water(const std::string& store_file) {
  const std::string file = high_water_file(store_file);
  std::error_code ec;
  // Empty: a rename that a power cut kept without its data (some file
  // systems); no better than no marker.
  if (!std::filesystem::exists(file, ec) || std::filesystem::file_size(file, ec) == 0) return std::nullopt;
  std::ifstream in(file);
  if (!in) fail("cannot read", file);
  std::string header, id_key, job_key;
  HighWater mark;
  std::getline(in, header);
  in >> id_key >> mark.store_id >> job_key >> mark.job_id;
  if (!in || header != kHeader || id_key != "store_id" || job_key != "job_id" || mark.job_id < 0)
    throw std::runtime_error("the high-water marker " + file + " is not one ftclab wrote");
  return mark;
}

void write_high_water(const std::string& store_file, const HighWater& mark, bool durable) {
  const std::string file = high_water_file(store_file);
  const std::string tmp = file + ".tmp";
  std::ostringstream text;
  text << kHeader << "\nstore_id " << mark.store_id << "\njob_id " << mark.job_id << "\n";
  const std::string s = text.str();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create", tmp);
  const bool written = ::write(fd, s.data(), s.size()) == static_cast<ssize_t>(s.size()) && (!durable || ::fsync(fd) == 0);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  if (!written) fail("cannot write", tmp);
  if (::rename(tmp.c_str(), file.c_str()) != 0) fail("cannot rename into place", file);
  if (durable) sync_parent_folder(file);
}

void sync_parent_folder(const std::string& file) {
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  sync_path(dir.empty() ? "." : dir.string(), O_RDONLY | O_DIRECTORY);
}

}  // namespace ftclab::server
