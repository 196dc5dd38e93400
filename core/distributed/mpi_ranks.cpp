#include "core/distributed/mpi_ranks.hpp"

#include <mpi.h>

#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "core/montecarlo/sample_codec.hpp"

namespace ftclab {
namespace {

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("MPI: a message over 2 GiB");
  return static_cast<int>(n);
}

// Every rank's bytes, concatenated in rank order.
std::string all_gather_bytes(const std::string& mine, int ranks) {
  const int n = as_count(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks));
  check(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
  std::size_t total = 0;
  for (int r = 0; r < ranks; ++r) {
    offsets[r] = as_count(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  as_count(total);
  std::string all(total, '\0');
  check(MPI_Allgatherv(mine.data(), n, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  return all;
}

}  // namespace

bool MpiRanks::launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

MpiRanks::MpiRanks(int& argc, char**& argv) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiRanks::~MpiRanks() { MPI_Finalize(); }

std::vector<SampleOutcome> MpiRanks::all_gather(const std::vector<SampleOutcome>& mine) {
  // Each sample as [u32 length][bytes]; the codec checks the bytes themselves.
  std::string packed;
  for (const SampleOutcome& s : mine) {
    const std::string bytes = encode_sample(s);
    const auto n = static_cast<std::uint32_t>(as_count(bytes.size()));
    packed.append(reinterpret_cast<const char*>(&n), sizeof n);
    packed += bytes;
  }
  const std::string all = all_gather_bytes(packed, size_);
  std::vector<SampleOutcome> out;
  for (std::size_t pos = 0; pos < all.size();) {
    std::uint32_t n = 0;
    if (all.size() - pos < sizeof n) throw std::runtime_error("MPI: a truncated sample message");
    std::memcpy(&n, all.data() + pos, sizeof n);
    pos += sizeof n;
    if (n > all.size() - pos) throw std::runtime_error("MPI: a truncated sample message");
    out.push_back(decode_sample(all.substr(pos, n)));
    pos += n;
  }
  return out;
}

bool MpiRanks::any(bool flag) {
  int mine = flag ? 1 : 0, result = 0;
  check(MPI_Allreduce(&mine, &result, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "MPI_Allreduce");
  return result != 0;
}

bool MpiRanks::same_everywhere(const std::string& text) {
  int n = as_count(text.size());
  check(MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string root(static_cast<std::size_t>(n), '\0');
  if (rank_ == 0) root = text;
  check(MPI_Bcast(root.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return !any(root != text);
}

}  // namespace ftclab
