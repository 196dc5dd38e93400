// ftclab store check --data DIR: SQLite's integrity check, the schema, the
// high-water marker and every stored checksum; exit 0 sound, 1 damaged (or
// not readable here at all: NOT CHECKED). On read-only media a store whose
// write-ahead log holds no changes is read as immutable.
// ftclab store backup --data DIR DEST: an online copy (SQLite's backup API,
// safe while a server runs on DIR) into the data folder DEST, checked before
// it is kept. docs/server.md, "Integrity".
#include <iostream>

#include "cli/commands.hpp"
#include "server/store_maintenance.hpp"

namespace ftclab::cli {

Action add_store_command(CLI::App& app) {
  struct StoreArgs {
    std::string data = "ftclab-data";
    std::string dest;
  };
  auto args = std::make_shared<StoreArgs>();
  CLI::App* sub = app.add_subcommand("store", "Check or back up the job store of a data folder (safe while ftclab serve runs)");
  sub->require_subcommand(1);
  CLI::App* check = sub->add_subcommand("check", "Check the store: SQLite's integrity check and every stored checksum (exit 0 ok, 1 damaged or not checked)");
  check->add_option("--data", args->data, "Data folder of ftclab serve")->capture_default_str();
  CLI::App* backup = sub->add_subcommand("backup", "Copy the store into the data folder DEST (online, checked before it is kept)");
  backup->add_option("--data", args->data, "Data folder of ftclab serve")->capture_default_str();
  backup->add_option("dest", args->dest, "Backup folder (created): a data folder ftclab serve can start on")->required();
  return [args, check] {
    if (check->parsed()) {
      const server::StoreCheckReport report = server::check_store(args->data);
      std::cout << report.text();
      return report.ok() ? kExitOk : kExitFailure;
    }
    const server::StoreCheckReport report = server::backup_store(args->data, args->dest);
    std::cout << report.text() << "backed up " << server::store_file_in(args->data) << " to " << report.file << "\n";
    return kExitOk;
  };
}

}  // namespace ftclab::cli
