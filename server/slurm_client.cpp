#include "server/slurm_client.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <chrono>

#include "server/child_process.hpp"

namespace ftclab::server {
namespace {

constexpr double kCommandSeconds = 60;

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

std::string failure_text(const std::string& what, const ChildResult& r) {
  if (!r.started) return what + ": cannot run it (is Slurm installed and on PATH?)";
  if (r.timed_out) return what + ": no answer within " + std::to_string(static_cast<int>(kCommandSeconds)) + " s";
  const std::string msg = trimmed(r.err.empty() ? r.out : r.err);
  return what + " exited with " + std::to_string(r.exit_code) + (msg.empty() ? "" : ": " + msg);
}

SlurmState state_of(const std::string& slurm_state) {
  static const std::map<std::string, SlurmState> states = {
      {"PENDING", SlurmState::pending},     {"CONFIGURING", SlurmState::pending}, {"REQUEUED", SlurmState::pending},
      {"REQUEUE_HOLD", SlurmState::pending}, {"REQUEUE_FED", SlurmState::pending}, {"RESV_DEL_HOLD", SlurmState::pending},
      {"RUNNING", SlurmState::running},     {"COMPLETING", SlurmState::running},  {"SUSPENDED", SlurmState::running},
      {"STAGE_OUT", SlurmState::running},   {"SIGNALING", SlurmState::running},   {"RESIZING", SlurmState::running},
      {"COMPLETED", SlurmState::completed},
  };
  const auto it = states.find(slurm_state);
  return it == states.end() ? SlurmState::failed : it->second;  // FAILED, CANCELLED, TIMEOUT, NODE_FAIL, ...
}

// "Key=Value Key=Value ..." of `scontrol show job -o`: the value of `key`.
std::string field(const std::string& line, const std::string& key) {
  const std::string k = key + "=";
  std::size_t at = 0;
  while ((at = line.find(k, at)) != std::string::npos) {
    if (at == 0 || line[at - 1] == ' ') {
      const std::size_t end = line.find(' ', at);
      return line.substr(at + k.size(), end == std::string::npos ? std::string::npos : end - at - k.size());
    }
    at += k.size();
  }
  return "";
}

}  // namespace

SlurmClient::SlurmClient(SlurmOptions options) : options_(std::move(options)) {}

void SlurmClient::check_ready() const {
  for (const char* tool : {"sbatch", "squeue", "scontrol", "scancel"}) {
    const ChildResult r = run_child({tool, "--version"}, kCommandSeconds);
    if (!r.ok()) throw std::runtime_error(failure_text(std::string(tool) + " --version", r));
  }
  const ChildResult ping = run_child({"squeue", "-h", "-o", "%i"}, kCommandSeconds);
  if (!ping.ok()) throw std::runtime_error(failure_text("squeue (is slurmctld reachable?)", ping));
  namespace fs = std::filesystem;
  if (options_.workdir.empty()) throw std::runtime_error("--slurm-workdir is required with --executor slurm");
  std::error_code ec;
  fs::create_directories(options_.workdir, ec);
  const fs::path probe = fs::path(options_.workdir) / (".ftclab-write-test-" + std::to_string(getpid()));
  {
    std::ofstream f(probe);
    if (!(f << "ok")) throw std::runtime_error("--slurm-workdir " + options_.workdir + " is not writable");
  }
  fs::remove(probe, ec);
  if (access(options_.executable.c_str(), X_OK) != 0)
    throw std::runtime_error("--slurm-ftclab " + options_.executable + " is not an executable file here");
}

std::string SlurmClient::submit(const std::vector<std::string>& args, const std::string& command) const {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  if (!options_.partition.empty()) argv.push_back("--partition=" + options_.partition);
  if (!options_.time.empty()) argv.push_back("--time=" + options_.time);
  for (const std::string& w : split_words(options_.extra)) argv.push_back(w);
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back("--wrap=" + command);
  const ChildResult r = run_child(argv, kCommandSeconds);
  if (!r.ok()) throw SlurmError(failure_text("sbatch", r));
  std::string id = trimmed(r.out);
  if (const std::size_t semi = id.find(';'); semi != std::string::npos) id.resize(semi);  // "id;cluster"
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw SlurmError("sbatch printed no job id: " + trimmed(r.out));
  return id;
}

std::map<std::string, SlurmJobState> SlurmClient::states(const std::vector<std::string>& ids) const {
  std::map<std::string, SlurmJobState> out;
  if (ids.empty()) return out;
  std::string list;
  for (const std::string& id : ids) list += (list.empty() ? "" : ",") + id;
  // One line per array task (-r): "123_4 RUNNING None".
  const ChildResult q = run_child({"squeue", "-h", "-r", "-j", list, "-o", "%i %T %r"}, kCommandSeconds);
  // Only ids Slurm has forgotten: squeue says so and exits 1.
  const bool answered = q.ok() || (q.started && q.err.find("Invalid job id") != std::string::npos);
  if (q.ok()) {
    std::istringstream lines(q.out);
    std::string id, state, reason;
    while (lines >> id >> state) {
      std::getline(lines, reason);
      out[id] = {state_of(state), state + trimmed(reason)};
    }
  }
  for (const std::string& id : ids) {
    if (out.count(id)) continue;
    if (!answered) {  // the controller does not answer: nothing is known to have changed
      out[id] = {SlurmState::pending, failure_text("squeue", q)};
      continue;
    }
    const ChildResult s = run_child({"scontrol", "show", "job", "-o", id}, kCommandSeconds);
    const std::string state = s.ok() ? field(s.out, "JobState") : "";
    if (state.empty()) {
      out[id] = {SlurmState::gone, "no longer known to Slurm"};
      continue;
    }
    std::string detail = state;
    if (const std::string reason = field(s.out, "Reason"); !reason.empty() && reason != "None") detail += ", " + reason;
    if (const std::string code = field(s.out, "ExitCode"); !code.empty() && code != "0:0") detail += ", exit code " + code;
    out[id] = {state_of(state), detail};
  }
  return out;
}

namespace {

// scancel exits 0 also for ids that finished; non-zero when it could not ask.
bool scancel(const std::vector<std::string>& argv) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    const ChildResult r = run_child(argv, kCommandSeconds);
    if (r.ok() || (r.started && r.err.find("Invalid job id") != std::string::npos)) return true;
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  return false;
}

}  // namespace

bool SlurmClient::cancel(const std::vector<std::string>& ids) const {
  if (ids.empty()) return true;
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), ids.begin(), ids.end());
  return scancel(argv);
}

bool SlurmClient::cancel_named(const std::string& name) const { return scancel({"scancel", "--name=" + name}); }

std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace ftclab::server
