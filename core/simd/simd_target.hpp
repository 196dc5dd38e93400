// Which instruction set the lane kernels use: the widest the CPU has among
// those built (runtime dispatch, so that one binary runs on every node of a
// cluster), or the one FTCLAB_SIMD names (scalar | sse2 | avx2 | avx512). Every
// target gives the same bits (lane_ops.hpp); they differ in speed only. The
// kernels of each target: core/loop/lane_kernels.hpp.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ftclab {

enum class SimdTarget { scalar, sse2, avx2, avx512 };

const char* to_string(SimdTarget t);
std::optional<SimdTarget> parse_simd_target(std::string_view name);
// Built into this binary and supported by this CPU.
bool simd_target_available(SimdTarget t);
std::vector<SimdTarget> available_simd_targets();  // narrowest first
std::string available_simd_targets_text();         // "scalar, sse2, avx2, avx512"
// FTCLAB_SIMD if set, else the widest available; read once. Throws
// std::runtime_error naming the variable when it holds an unknown or
// unavailable target (the CLI reports it and exits 2).
SimdTarget active_simd_target();
// Overrides the active target (tests, benchmarks); throws std::runtime_error
// when it is not available.
void set_simd_target(SimdTarget t);

}  // namespace ftclab
