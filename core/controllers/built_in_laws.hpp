// The built-in control laws, listed once: X(name, Law) for each, where the
// law's own files are name_law.hpp (Law<T, N>, written once on the lane type
// T) and name.cpp (ControllerDescription name_controller()). The order is the
// registry's (the first is the default controller) and the lane kernel
// table's. A new built-in law is its two files and one line here; the lane
// kernels check its gains and states against a lane block's room at compile
// time (core/loop/planar_lanes.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <string_view>

#include "core/controllers/aftc_law.hpp"
#include "core/controllers/ctc_law.hpp"
#include "core/controllers/ntsmc_law.hpp"
#include "core/controllers/pd_law.hpp"

#define FTCLAB_BUILT_IN_LAWS(X) \
  X(aftc, AftcLaw)              \
  X(ntsmc, NtsmcLaw)            \
  X(ctc, CtcLaw)                \
  X(pd, PdLaw)

namespace ftclab {

#define FTCLAB_LAW_NAME(name, Law) std::string_view(#name),
inline constexpr std::array kBuiltInLaws{FTCLAB_BUILT_IN_LAWS(FTCLAB_LAW_NAME)};
#undef FTCLAB_LAW_NAME

// A built-in law's place in kBuiltInLaws, or -1.
constexpr int built_in_law_index(std::string_view name) {
  for (int k = 0; k < static_cast<int>(kBuiltInLaws.size()); ++k)
    if (kBuiltInLaws[k] == name) return k;
  return -1;
}

// The most scalar gains, per-joint gains and controller states of any
// built-in law on n joints: the room a lane block keeps for them.
struct LawRoom {
  int scalar_gains = 0, joint_gains = 0, states = 0;
};
constexpr LawRoom built_in_law_room(int n) {
  LawRoom room;
#define FTCLAB_LAW_ROOM(name, Law)                                                                         \
  room.scalar_gains = std::max(room.scalar_gains, static_cast<int>(Law<double, 1>::kScalarGains.size())); \
  room.joint_gains = std::max(room.joint_gains, static_cast<int>(Law<double, 1>::kJointGains.size()));    \
  room.states = std::max(room.states, Law<double, 1>::state_size(n));
  FTCLAB_BUILT_IN_LAWS(FTCLAB_LAW_ROOM)
#undef FTCLAB_LAW_ROOM
  return room;
}

}  // namespace ftclab
