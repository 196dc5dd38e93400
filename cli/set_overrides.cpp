#include "cli/set_overrides.hpp"

#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/json_parse.hpp"

namespace ftclab::cli {

void apply_set(nlohmann::json& doc, const std::string& assignment, bool as_written) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SpecError("", "--set expects /json/pointer=JSON, got '" + escape_invalid_utf8(assignment) + "'");
  const std::string pointer = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  JsonTextOptions options;
  options.path_prefix = pointer;
  options.source = "--set " + escape_invalid_utf8(pointer);
  nlohmann::json value;
  try {
    value = parse_json_text(text, options);
  } catch (const JsonTextError& e) {
    if (e.problem() != JsonTextProblem::syntax) throw;
    if (!is_valid_utf8(text))
      throw SpecError(pointer, "--set value is neither JSON nor UTF-8 text: '" + escape_invalid_utf8(text) + "'");
    value = text;
  }
  set_by_pointer(doc, pointer, value, as_written);
}

nlohmann::json with_sets(nlohmann::json doc, const std::vector<std::string>& sets,
                         const std::function<nlohmann::json(const nlohmann::json&)>& normalise) {
  if (sets.empty()) return doc;
  bool as_written = false;
  try {
    doc = normalise(doc);
  } catch (const SpecError&) {
    as_written = true;
  }
  for (const std::string& s : sets) apply_set(doc, s, as_written);
  return doc;
}

}  // namespace ftclab::cli
