// The Slurm commands the service's Slurm executor runs (sbatch, squeue,
// scontrol, scancel), and their answers in the executor's terms.
// docs/server.md, "Slurm executor".
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftclab::server {

// `ftclab serve --executor slurm` and its --slurm-* options.
struct SlurmOptions {
  std::string workdir;     // seen by every node (and by the server) at the same path; required
  int shards = 4;          // shards (array tasks) of a campaign
  std::string partition;   // "": the cluster's default
  int cpus_per_task = 1;   // also the shard's OpenMP threads
  std::string time;        // a shard's time limit, as sbatch --time takes it; "": the partition's
  std::string extra;       // more sbatch arguments, split at spaces
  std::string executable;  // the ftclab the nodes run; "": the server's own
  double poll_seconds = 1.0;
  int max_retries = 2;     // resubmissions of one shard (or the merge) before the job fails
};

// sbatch refused a job (its message), or printed no job id.
struct SlurmError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class SlurmState { pending, running, completed, failed, gone };

struct SlurmJobState {
  SlurmState state = SlurmState::gone;
  std::string detail;  // Slurm's state and reason ("FAILED, exit code 127:0"), for errors
};

class SlurmClient {
 public:
  explicit SlurmClient(SlurmOptions options);

  // Throws std::runtime_error saying what is missing: sbatch, squeue,
  // scancel or scontrol not runnable, or the workdir not writable.
  void check_ready() const;

  // sbatch --parsable ARGS --wrap COMMAND; returns the job id.
  // Throws SlurmError with sbatch's message.
  std::string submit(const std::vector<std::string>& args, const std::string& command) const;

  // The state of each job id ("123", an array task "123_4"): squeue while
  // Slurm has it queued or running, scontrol while it remembers it, else gone.
  std::map<std::string, SlurmJobState> states(const std::vector<std::string>& ids) const;

  // scancel of every id (a finished one is fine); tried three times while
  // scancel fails (the controller busy or down). False when it never answered.
  bool cancel(const std::vector<std::string>& ids) const;
  // scancel --name=NAME: every job of that name (a submission whose id was lost).
  bool cancel_named(const std::string& name) const;

  const SlurmOptions& options() const { return options_; }

 private:
  SlurmOptions options_;
};

// `text` split at spaces (runs of them), for --slurm-extra.
std::vector<std::string> split_words(const std::string& text);
// `s` single-quoted for sh.
std::string shell_quote(const std::string& s);

}  // namespace ftclab::server
