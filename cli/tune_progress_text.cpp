#include "cli/tune_progress_text.hpp"

#include <cstdio>

#include "cli/stop_signals.hpp"

namespace ftclab::cli {

std::string tune_progress_text(const TuneProgress& p, bool robust) {
  char line[256];
  const SearchProgress& s = p.search;
  std::string total;
  if (s.max_evaluations > 0) total.append("/").append(std::to_string(s.max_evaluations));
  std::string round;  // appended: GCC 12 warns falsely on "literal" + std::string
  if (robust) round.append("round ").append(std::to_string(p.round)).append("  ");
  switch (p.phase) {
    case TuneProgress::Phase::search:
      if (p.multi_objective) {
        std::snprintf(line, sizeof line, "generation %d/%d  %lld%s evaluations  front %lld  hypervolume %.6g  elapsed %s  ETA %s",
                      p.pareto.generation, p.pareto.generations, s.evaluations, total.c_str(), p.pareto.front_size,
                      p.pareto.hypervolume, duration_text(p.elapsed_s).c_str(), duration_text(s.eta_s).c_str());
        break;
      }
      std::snprintf(line, sizeof line, "%s%lld%s evaluations  best %.6g%s  elapsed %s  ETA %s", round.c_str(), s.evaluations,
                    total.c_str(), s.best_objective, s.best_feasible ? "" : " (infeasible)",
                    duration_text(p.elapsed_s).c_str(), duration_text(s.eta_s).c_str());
      break;
    case TuneProgress::Phase::worst_case:
      std::snprintf(line, sizeof line, "%sworst-case search %lld%s evaluations  worst %.6g  elapsed %s", round.c_str(),
                    s.evaluations, total.c_str(), s.best_objective, duration_text(p.elapsed_s).c_str());
      break;
    case TuneProgress::Phase::validation:
      std::snprintf(line, sizeof line, "validating the %s gains  %lld/%lld samples  elapsed %s", p.validating.c_str(),
                    p.samples_done, p.samples_total, duration_text(p.elapsed_s).c_str());
      break;
  }
  return line;
}

}  // namespace ftclab::cli
