#include "optimizer/spec_reader.hpp"

#include <filesystem>

#include "core/util/error.hpp"
#include "core/util/json_file.hpp"

namespace ftclab::spec {

using nlohmann::json;

json load_document(const std::string& file, const std::string& at) {
  json doc = read_json_file(file, "", "spec file");
  if (!doc.is_object()) throw SpecError("", std::string("expected an object, got ") + doc.type_name(), /*whole_document=*/true);
  const json::json_pointer pointer(at);
  if (!doc.contains(pointer)) return doc;
  json& holder = doc[pointer];
  if (!holder.is_object() || !holder.contains("scenario_file")) return doc;
  const std::string sf_path = at + "/scenario_file";
  const std::string& name = string(holder["scenario_file"], sf_path);
  if (holder.contains("scenario")) throw SpecError(sf_path, "give either \"scenario\" or \"scenario_file\", not both");
  std::filesystem::path p(name);
  if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
  json scenario = read_json_file(p.string(), sf_path, "scenario file", at + "/scenario");
  holder.erase("scenario_file");
  holder["scenario"] = std::move(scenario);
  return doc;
}

}  // namespace ftclab::spec
