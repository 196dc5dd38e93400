#include "core/util/json_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/util/error.hpp"
#include "core/util/json_parse.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {

std::string read_file_text(const std::string& file, const std::string& error_path, const std::string& what) {
  const auto cannot_read = [&](int err) {
    return SpecError(error_path, "cannot read " + what + " '" + file + "': " + std::strerror(err));
  };
  // A directory opens as a stream and then reads as empty: reject it by name.
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw cannot_read(EISDIR);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw cannot_read(errno);
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw cannot_read(errno);
  return text.str();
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
