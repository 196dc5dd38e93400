// The processes one campaign is split across (MPI ranks; the MPI
// implementation is core/distributed/mpi_ranks.hpp). Sample i runs on rank
// i % size(). After each round of samples every rank holds every finished
// sample, so the early-stop rule, the cancel decision and the result are the
// same on every rank, and equal to a one-process run's.
#pragma once

#include <vector>

#include "core/montecarlo/runner.hpp"

namespace ftclab {

class Ranks {
 public:
  virtual ~Ranks() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Collective: every rank passes the samples it finished since the last call
  // and receives every rank's, in rank order.
  virtual std::vector<SampleOutcome> all_gather(const std::vector<SampleOutcome>& mine) = 0;
  // Collective: whether the flag is set on any rank.
  virtual bool any(bool flag) = 0;
};

}  // namespace ftclab
