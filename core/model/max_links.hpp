// Joints of a robot, at most: the bound of every fixed-size kernel array
// (dims.hpp, the laws, the signals).
#pragma once

namespace ftclab {

inline constexpr int kMaxLinks = 20;

}  // namespace ftclab
