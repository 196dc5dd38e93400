// The most states one run's controller may have: a plugin's state_size
// beyond is refused (core/plugins/plugin_loader.cpp), and a lane block keeps
// room for that many for a law called lane by lane (core/loop/lane_block.hpp).
#pragma once

namespace ftclab {

inline constexpr int kMaxLawStates = 4096;

}  // namespace ftclab
