// SIGINT/SIGTERM as a cancel request for long jobs (mc, tune, falsify): while
// a StopSignals is alive, the first signal sets the flag that the job checks
// between simulations; the handler then resets itself (SA_RESETHAND), so a
// second Ctrl-C ends the process at once.
#pragma once

#include <atomic>
#include <csignal>
#include <string>

namespace ftclab::cli {

// The flag the handlers set; cleared when a StopSignals is created.
const std::atomic<bool>& stop_requested();

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// "42s", "3m07s", "1h05m"; "?" when unknown (negative or absurd).
std::string duration_text(double seconds);

}  // namespace ftclab::cli
