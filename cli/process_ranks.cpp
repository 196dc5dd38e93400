#include "cli/process_ranks.hpp"

#include <cstdlib>
#include <memory>

#include "core/util/error.hpp"
#ifdef FTCLAB_WITH_MPI
#include "core/distributed/mpi_ranks.hpp"
#endif

namespace ftclab::cli {
namespace {

#ifdef FTCLAB_WITH_MPI
std::unique_ptr<MpiRanks> g_ranks;
#endif

// The launcher's process count, when one says (OpenMPI, PMI).
[[maybe_unused]] long launched_size() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v)) return std::strtol(s, nullptr, 10);
  return 1;
}

}  // namespace

ProcessRanks::ProcessRanks([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#ifdef FTCLAB_WITH_MPI
  if (MpiRanks::launched()) g_ranks = std::make_unique<MpiRanks>(argc, argv);
#else
  if (launched_size() > 1)
    throw SpecError("", "started as " + std::to_string(launched_size()) +
                            " MPI processes, but this ftclab was built without MPI (FTCLAB_MPI=OFF): each would run "
                            "the whole job; rebuild with libopenmpi-dev installed, or use --shard");
#endif
}

ProcessRanks::~ProcessRanks() {
#ifdef FTCLAB_WITH_MPI
  g_ranks.reset();
#endif
}

Ranks* process_ranks() {
#ifdef FTCLAB_WITH_MPI
  if (g_ranks && g_ranks->size() > 1) return g_ranks.get();
#endif
  return nullptr;
}

bool is_root_process() { return process_ranks() == nullptr || process_ranks()->rank() == 0; }

void require_same_on_every_rank([[maybe_unused]] const std::string& text, [[maybe_unused]] const std::string& what) {
#ifdef FTCLAB_WITH_MPI
  if (process_ranks() && !g_ranks->same_everywhere(text))
    throw SpecError("", "the MPI ranks read different " + what + "s: every rank must see the same file");
#endif
}

}  // namespace ftclab::cli
