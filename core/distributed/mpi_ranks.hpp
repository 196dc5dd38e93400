// The MPI ranks of a process started by an MPI launcher (mpirun, srun): MPI
// is initialised only then, so that a plain `ftclab` never touches it. Only
// the thread that created the MpiRanks calls MPI (MPI_THREAD_FUNNELED); the
// OpenMP workers inside a rank never do.
#pragma once

#include <string>
#include <vector>

#include "core/montecarlo/ranks.hpp"

namespace ftclab {

class MpiRanks final : public Ranks {
 public:
  // Whether the environment is that of an MPI launcher (OpenMPI, PMI, PMIx).
  static bool launched();

  // MPI_Init_thread; throws std::runtime_error when MPI cannot start.
  MpiRanks(int& argc, char**& argv);
  ~MpiRanks() override;  // MPI_Finalize
  MpiRanks(const MpiRanks&) = delete;
  MpiRanks& operator=(const MpiRanks&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<SampleOutcome> all_gather(const std::vector<SampleOutcome>& mine) override;
  bool any(bool flag) override;
  // Collective: every rank's value must be the same as rank 0's (a check
  // that the ranks were given the same arguments).
  bool same_everywhere(const std::string& text);

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace ftclab
