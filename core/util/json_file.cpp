#include "core/util/json_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "core/util/error.hpp"
#include "core/util/json_parse.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {

std::string read_file_text(const std::string& file, const std::string& error_path, const std::string& what,
                           std::size_t max_bytes) {
  const auto cannot_read = [&](int err) {
    return SpecError(error_path, "cannot read " + what + " '" + file + "': " + std::strerror(err));
  };
  const auto too_large = [&] {
    const std::string limit = max_bytes % (1u << 20) == 0 ? std::to_string(max_bytes >> 20) + " MiB"
                                                           : std::to_string(max_bytes) + " bytes";
    return SpecError(error_path, what + " '" + file + "' is larger than " + limit + ", the most ftclab reads for it");
  };
  // Non-blocking: a FIFO with no writer must not wait forever (it is refused below).
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw cannot_read(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw cannot_read(errno);
  if (S_ISDIR(st.st_mode)) throw cannot_read(EISDIR);
  // A device (/dev/zero), a FIFO or a socket has no end to bound by its size.
  if (!S_ISREG(st.st_mode))
    throw SpecError(error_path, "cannot read " + what + " '" + file + "': not a regular file (a device, FIFO or socket)");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) throw too_large();
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw cannot_read(errno);
    }
    if (got == 0) break;
    // A file that grows while it is read (or one whose size stat does not know) is bounded too.
    if (text.size() + static_cast<std::size_t>(got) > max_bytes) throw too_large();
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

nlohmann::json read_json_file(const std::string& file, const std::string& error_path, const std::string& what,
                              const std::string& document_path) {
  const std::string text = read_file_text(file, error_path, what);
  JsonTextOptions options;
  options.path_prefix = document_path;
  options.source = '\'' + escape_invalid_utf8(file) + '\'';
  return parse_json_text(text, options);
}

void inline_urdf_file(nlohmann::json& scenario, const std::filesystem::path& dir, const std::string& at) {
  if (!scenario.is_object() || !scenario.contains("robot") || !scenario["robot"].is_object()) return;
  nlohmann::json& robot = scenario["robot"];
  if (!robot.contains("urdf_file")) return;
  const std::string path = at + "/robot/urdf_file";
  if (robot.contains("urdf")) throw SpecError(path, "give either \"urdf\" or \"urdf_file\", not both");
  const std::filesystem::path name = spec::string(robot["urdf_file"], path);
  const std::filesystem::path p = name.is_relative() ? dir / name : name;
  robot["urdf"] = read_file_text(p.string(), path, "URDF file");
  robot.erase("urdf_file");
}

nlohmann::json read_spec_file(const std::string& file, const std::string& what, const std::string& at) {
  nlohmann::json doc = read_json_file(file, "", what);
  if (!doc.is_object()) spec::wrong_type("", "an object", doc);
  const nlohmann::json::json_pointer pointer(at);
  if (!doc.contains(pointer)) return doc;
  nlohmann::json& holder = doc[pointer];
  if (!holder.is_object()) return doc;
  std::filesystem::path scenario_dir = std::filesystem::path(file).parent_path();
  if (holder.contains("scenario_file")) {
    const std::string sf_path = at + "/scenario_file";
    const std::filesystem::path name = spec::string(holder["scenario_file"], sf_path);
    if (holder.contains("scenario")) throw SpecError(sf_path, "give either \"scenario\" or \"scenario_file\", not both");
    const std::filesystem::path p = name.is_relative() ? scenario_dir / name : name;
    holder["scenario"] = read_json_file(p.string(), sf_path, "scenario file", at + "/scenario");
    holder.erase("scenario_file");
    scenario_dir = p.parent_path();
  }
  if (holder.contains("scenario")) inline_urdf_file(holder["scenario"], scenario_dir, at + "/scenario");
  return doc;
}

}  // namespace ftclab
