// FTCLAB_LANE_INLINE: forced inlining for the closed loop's hot code (the lane
// kernels, core/loop/planar_lanes.hpp, and the RK4 stepper, core/loop/rk4.hpp): the calls of a
// stage are independent chains the CPU can overlap, and a kernel keeps its
// chunk's constants in registers across the stages of a step. Not in
// sanitizer builds (FTCLAB_LANES_NO_FORCED_INLINE, core/CMakeLists.txt): there
// the forced inlining multiplies the instrumented code and the compile time
// tenfold. Inlining does not change a result.
#pragma once

#if defined(FTCLAB_LANES_NO_FORCED_INLINE)
#define FTCLAB_LANE_INLINE inline
#else
#define FTCLAB_LANE_INLINE inline __attribute__((always_inline))
#endif
