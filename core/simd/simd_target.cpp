#include "core/simd/simd_target.hpp"

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace ftclab {

namespace {

constexpr SimdTarget kTargets[] = {SimdTarget::scalar, SimdTarget::sse2, SimdTarget::avx2, SimdTarget::avx512};

SimdTarget target_from_environment() {
  const char* v = std::getenv("FTCLAB_SIMD");
  if (v == nullptr || *v == '\0') return available_simd_targets().back();
  const std::optional<SimdTarget> t = parse_simd_target(v);
  if (!t) throw std::runtime_error(std::string("FTCLAB_SIMD=") + v + ": expected scalar, sse2, avx2 or avx512");
  if (!simd_target_available(*t))
    throw std::runtime_error(std::string("FTCLAB_SIMD=") + v + ": this CPU or build does not have it (available: " +
                             available_simd_targets_text() + ")");
  return *t;
}

std::atomic<int> forced{-1};

}  // namespace

const char* to_string(SimdTarget t) {
  switch (t) {
    case SimdTarget::scalar: return "scalar";
    case SimdTarget::sse2: return "sse2";
    case SimdTarget::avx2: return "avx2";
    case SimdTarget::avx512: return "avx512";
  }
  return "?";
}

std::optional<SimdTarget> parse_simd_target(std::string_view name) {
  for (SimdTarget t : kTargets)
    if (name == to_string(t)) return t;
  return std::nullopt;
}

bool simd_target_available(SimdTarget t) {
  switch (t) {
    case SimdTarget::scalar: return true;
#if defined(FTCLAB_LANES_X86)
    case SimdTarget::sse2: return true;  // part of x86-64
    case SimdTarget::avx2: return __builtin_cpu_supports("avx2");
    case SimdTarget::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512vl");
#endif
    default: return false;
  }
}

std::vector<SimdTarget> available_simd_targets() {
  std::vector<SimdTarget> out;
  for (SimdTarget t : kTargets)
    if (simd_target_available(t)) out.push_back(t);
  return out;
}

std::string available_simd_targets_text() {
  std::string text;
  for (SimdTarget t : available_simd_targets()) {
    if (!text.empty()) text += ", ";
    text += to_string(t);
  }
  return text;
}

SimdTarget active_simd_target() {
  const int f = forced.load(std::memory_order_relaxed);
  if (f >= 0) return static_cast<SimdTarget>(f);
  static const SimdTarget chosen = target_from_environment();
  return chosen;
}

void set_simd_target(SimdTarget t) {
  if (!simd_target_available(t))
    throw std::runtime_error(std::string("SIMD target ") + to_string(t) + " is not available here");
  forced.store(static_cast<int>(t), std::memory_order_relaxed);
}

}  // namespace ftclab
