// The processes this ftclab run is one of: the MPI ranks when an MPI launcher
// started it (and ftclab was built with MPI), otherwise this process alone.
#pragma once

#include <string>

#include "core/montecarlo/ranks.hpp"

namespace ftclab::cli {

// Lives for the whole of main: starts MPI when launched by mpirun or srun,
// finalises it at the end. Throws SpecError when several processes were
// launched but this build has no MPI (each would run the whole job).
class ProcessRanks {
 public:
  ProcessRanks(int& argc, char**& argv);
  ~ProcessRanks();
  ProcessRanks(const ProcessRanks&) = delete;
  ProcessRanks& operator=(const ProcessRanks&) = delete;
};

// The ranks when there are several, else nullptr.
Ranks* process_ranks();
// Rank 0, or the only process: the one that prints and writes.
bool is_root_process();
// Throws SpecError unless every rank has the same `text` (the normalised
// spec): ranks that read different files would not make one campaign.
void require_same_on_every_rank(const std::string& text, const std::string& what);

}  // namespace ftclab::cli
