// ftclab schema KIND | --list | --write-dir DIR: the JSON Schema of a document kind (the same
// that GET /api/v1/schemas/{kind} serves), with the plugins' controllers when
// --plugin loads them.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/util/atomic_file.hpp"
#include "server/document_schemas.hpp"

namespace ftclab::cli {

Action add_schema_command(CLI::App& app) {
  auto kind = std::make_shared<std::string>();
  auto list = std::make_shared<bool>(false);
  auto dir = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("schema", "Print the JSON Schema (draft 2020-12) of a document: for editors and validators");
  sub->add_option("kind", *kind, "The document kind (--list lists them)");
  sub->add_flag("--list", *list, "List the kinds that have a schema");
  sub->add_option("--write-dir", *dir, "Write every schema to DIR/<kind>.json (atomically) instead");
  return [kind, list, dir] {
    if (!dir->empty()) {
      for (const std::string& k : server::schema_kinds())
        write_file_atomic(*dir + "/" + k + ".json", server::document_schema(k)->dump(2) + "\n");
      return kExitOk;
    }
    if (*list) {
      for (const std::string& k : server::schema_kinds()) std::cout << k << "\n";
      return kExitOk;
    }
    const std::optional<nlohmann::json> doc = server::document_schema(*kind);
    if (!doc) {
      std::cerr << "ftclab schema: " << (kind->empty() ? "give a kind" : "no schema for \"" + *kind + "\"") << "; the kinds are:";
      for (const std::string& k : server::schema_kinds()) std::cerr << " " << k;
      std::cerr << "\n";
      return kExitInvalidInput;
    }
    std::cout << doc->dump(2) << "\n";
    return kExitOk;
  };
}

}  // namespace ftclab::cli
