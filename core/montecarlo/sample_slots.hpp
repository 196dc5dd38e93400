// One slot per sample of a campaign, allocated a chunk at a time when a
// sample of the chunk is first written, so that a campaign's memory grows
// with the samples that have run, not with its `samples` (a campaign of 1e7
// samples used to allocate 640 MB before its first run).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>

#include "core/montecarlo/runner.hpp"

namespace ftclab {

class SampleSlots {
 public:
  enum State : char { empty = 0, run_now = 1, resumed = 2 };

  explicit SampleSlots(long long total)
      : chunk_count_(total / kChunk + 1), chunks_(new std::atomic<Chunk*>[static_cast<std::size_t>(chunk_count_)]) {
    for (long long c = 0; c < chunk_count_; ++c) chunks_[c].store(nullptr, std::memory_order_relaxed);
  }
  ~SampleSlots() {
    for (long long c = 0; c < chunk_count_; ++c) delete chunks_[c].load();
  }
  SampleSlots(const SampleSlots&) = delete;
  SampleSlots& operator=(const SampleSlots&) = delete;

  // Stores sample i's outcome; safe from several threads for distinct i.
  void put(long long i, SampleOutcome outcome, State state) {
    Chunk& c = chunk(i);
    c.slots[i % kChunk] = std::move(outcome);
    c.state[i % kChunk] = state;
  }
  State state(long long i) const {
    const Chunk* c = chunks_[i / kChunk].load(std::memory_order_acquire);
    return c ? static_cast<State>(c->state[i % kChunk]) : empty;
  }
  bool done(long long i) const { return state(i) != empty; }
  // Sample i's outcome; only for a sample that is done().
  const SampleOutcome& operator[](long long i) const { return chunks_[i / kChunk].load()->slots[i % kChunk]; }
  SampleOutcome take(long long i) { return std::move(chunks_[i / kChunk].load()->slots[i % kChunk]); }

 private:
  static constexpr long long kChunk = 1024;
  struct Chunk {
    SampleOutcome slots[kChunk];
    char state[kChunk] = {};
  };
  Chunk& chunk(long long i) {
    std::atomic<Chunk*>& p = chunks_[i / kChunk];
    if (Chunk* c = p.load(std::memory_order_acquire)) return *c;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (Chunk* c = p.load(std::memory_order_acquire)) return *c;
    auto* c = new Chunk;
    p.store(c, std::memory_order_release);
    return *c;
  }

  long long chunk_count_;
  std::unique_ptr<std::atomic<Chunk*>[]> chunks_;
  std::mutex mutex_;
};

}  // namespace ftclab
