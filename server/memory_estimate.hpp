// What a job holds in memory at its peak, estimated at validation from its
// counts and the sizes of what its run keeps (a campaign keeps every
// finished sample for its statistics; a search keeps every evaluation), and
// checked against --max-job-memory. tests/memory_estimate_test.cpp measures
// the peak of real runs against it; docs/server.md, "Memory".
#pragma once

#include <string>

#include "core/montecarlo/campaign_spec.hpp"
#include "server/jobs.hpp"

namespace ftclab::server {

// Bytes at the peak, what they are made of (for the message), and the
// pointer of the count that multiplies them most.
struct MemoryEstimate {
  double bytes = 0;
  std::string what;
  std::string at;
};

// A campaign of `samples` samples (the spec's own unless given) whose
// pointers are under `prefix`.
MemoryEstimate campaign_memory(const CampaignSpec& spec, const std::string& prefix, long long samples = -1);

// A search of `evaluations` evaluations of `variables` variables, each
// running a campaign of at most `campaign`; the search's history is kept
// whole, the campaigns one at a time.
MemoryEstimate search_memory(long long evaluations, int variables, const std::string& evaluations_at,
                             const MemoryEstimate& campaign);

// A replayed trace of `rows` rows of `columns` columns, computed and sent
// as one JSON document.
double trace_memory(long long rows, int columns);

// Refuses (SpecError at estimate.at) an estimate above limits.max_job_memory.
void check_job_memory(const MemoryEstimate& estimate, const Limits& limits);

// "1.5 GiB", "300 MiB", "12 KiB".
std::string bytes_text(double bytes);

}  // namespace ftclab::server
