// ftclab: Monte-Carlo robustness and gain tuning for fault-tolerant control of
// free-floating space robots. Exit codes: 0 done, 2 invalid input, 1 otherwise.
// Under mpirun, `mc`, `tune` and `compare` split their samples across the ranks; rank 0
// prints and writes.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.hpp"
#include "cli/process_ranks.hpp"
#include "core/loop/lane_kernels.hpp"
#include "core/plugins/plugin_loader.hpp"
#include "core/util/error.hpp"

namespace {

// An error about the command line or an unreadable file has no field to
// point at; one about a whole document is printed at "/".
std::string error_text(const ftclab::SpecError& e) { return e.names_field() ? e.what() : e.message(); }

// Commands that split their work across MPI ranks; the others refuse to run
// as several processes rather than repeat the whole job in each.
bool splits_across_ranks(const std::string& command) {
  return command == "mc" || command == "tune" || command == "compare";
}

int run(int argc, char** argv) {
  using namespace ftclab::cli;
  CLI::App app{"ftclab: robustness and gain tuning for fault-tolerant control of free-floating space robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ftclab ") + FTCLAB_VERSION + "\nsimd: " + ftclab::simd_summary());
  const std::vector<std::pair<std::string, Action>> actions = {
      {"simulate", add_simulate_command(app)},
      {"reproduce", add_reproduce_command(app)},
      {"mc", add_mc_command(app)},
      {"merge", add_merge_command(app)},
      {"tune", add_tune_command(app)},
      {"compare", add_compare_command(app)},
      {"falsify", add_falsify_command(app)},
      {"serve", add_serve_command(app)},
      {"store", add_store_command(app)},
      {"controllers", add_controllers_command(app)},
      {"schema", add_schema_command(app)},
      {"report", add_report_command(app)},
  };

  // Controllers from shared libraries, loaded before the command runs (on every MPI rank alike).
  std::vector<std::string> plugins;
  for (const char* name : {"simulate", "mc", "tune", "compare", "falsify", "serve", "controllers", "schema", "report"})
    app.get_subcommand(name)->add_option("--plugin", plugins, "Load controllers from this shared library (repeatable; docs/plugins.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = is_root_process() ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 1);
    return code == 0 ? kExitOk : kExitInvalidInput;
  }
  try {
    ftclab::active_simd_target();  // an FTCLAB_SIMD this CPU lacks is refused before any work
  } catch (const std::exception& e) {
    if (is_root_process()) std::cerr << "ftclab: invalid input: " << e.what() << "\n";
    return kExitInvalidInput;
  }
  try {
    for (const auto& [name, action] : actions) {
      if (!app.got_subcommand(name)) continue;
      if (process_ranks() && !splits_across_ranks(name))
        throw ftclab::SpecError("", "ftclab " + name + " does not split across MPI ranks: run it without mpirun "
                                    "(mc, tune and compare do)");
      ftclab::load_controller_plugins(plugins);
      return action();
    }
  } catch (const ftclab::SpecError& e) {
    if (is_root_process()) std::cerr << "ftclab: invalid input: " << error_text(e) << "\n";  // the same on every rank
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "ftclab: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}

}  // namespace

// What a command printed must have reached its reader: a full disk or a
// closed pipe on stdout is a failure, not exit 0 with nothing written.
static int with_stdout_written(int status) {
  std::cout.flush();
  errno = 0;
  if (std::cout.good() && std::fflush(stdout) == 0 && !std::ferror(stdout)) return status;
  std::cerr << "ftclab: cannot write to standard output" << (errno ? std::string(": ") + std::strerror(errno) : "") << "\n";
  return status == ftclab::cli::kExitOk ? ftclab::cli::kExitFailure : status;
}

int main(int argc, char** argv) {
  try {
    const ftclab::cli::ProcessRanks ranks(argc, argv);
    return with_stdout_written(run(argc, argv));
  } catch (const ftclab::SpecError& e) {
    std::cerr << "ftclab: invalid input: " << error_text(e) << "\n";
    return ftclab::cli::kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "ftclab: " << e.what() << "\n";
    return ftclab::cli::kExitFailure;
  }
}
