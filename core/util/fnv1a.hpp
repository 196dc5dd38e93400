// FNV-1a 64: the checksum of stored and exchanged bytes (the job store's rows,
// server/store_checksum.hpp; shard files, core/distributed/shard_files.cpp).
// Not a defence against an attacker, a detector of flipped bits and cut files.
#pragma once

#include <cstdint>
#include <string_view>

namespace ftclab {

inline constexpr std::uint64_t kFnv1aOffset = 0xcbf29ce484222325ULL;

// FNV-1a 64 of `bytes`, continuing from `h`.
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnv1aOffset) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace ftclab
