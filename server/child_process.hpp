// Runs a program to its end and captures what it prints: the Slurm
// commands (sbatch, squeue, scontrol, scancel) the Slurm executor drives.
#pragma once

#include <string>
#include <vector>

namespace ftclab::server {

struct ChildResult {
  bool started = false;  // false: the program could not be run (not found, not executable)
  int exit_code = -1;    // -1 when it did not exit normally (a signal, the timeout)
  bool timed_out = false;
  std::string out, err;
  bool ok() const { return started && exit_code == 0; }
};

// Runs argv[0] (searched in PATH) with argv, stdin from /dev/null, and the
// signal mask and dispositions reset (the server's threads block SIGTERM).
// Kills it with SIGKILL after `timeout_seconds`. Never throws.
ChildResult run_child(const std::vector<std::string>& argv, double timeout_seconds);

}  // namespace ftclab::server
