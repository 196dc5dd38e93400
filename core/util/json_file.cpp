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

nlohmann::json read_spec_file(const std::string& file, const std::string& what, const std::string& at) {
  nlohmann::json doc = read_json_file(file, "", what);
  if (!doc.is_object()) spec::wrong_type("", "an object", doc);
  const nlohmann::json::json_pointer pointer(at);
  if (!doc.contains(pointer)) return doc;
  nlohmann::json& holder = doc[pointer];
  if (!holder.is_object() || !holder.contains("scenario_file")) return doc;
  const std::string sf_path = at + "/scenario_file";
  const std::filesystem::path name = spec::string(holder["scenario_file"], sf_path);
  if (holder.contains("scenario")) throw SpecError(sf_path, "give either \"scenario\" or \"scenario_file\", not both");
  const std::filesystem::path p = name.is_relative() ? std::filesystem::path(file).parent_path() / name : name;
  holder["scenario"] = read_json_file(p.string(), sf_path, "scenario file", at + "/scenario");
  holder.erase("scenario_file");
  return doc;
}

}  // namespace ftclab
