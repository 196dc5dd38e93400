// Controllers from shared libraries through the C ABI of
// include/ftclab/controller_plugin.h (docs/plugins.md): each is checked and
// registered beside the built-in laws, with its library's path as source.
#pragma once

#include <string>
#include <vector>

namespace ftclab {

// Loads every library (dlopen, kept open for the process) and registers its
// controllers. A path with a slash is that file; a bare name is the file in
// the current folder if there is one, else a library on the library path.
// Call before any run starts (the registry is not thread-safe while it
// grows). Throws SpecError (path "") naming the library, the controller and
// the field: no such file, not a shared library, no ftclab_controllers
// symbol, an ABI version other than FTCLAB_CONTROLLER_ABI_VERSION (both
// numbers), a null name or function pointer, a gain_count outside [0, 256],
// a gain without a name, listed twice, with a non-finite default, a NaN
// bound, low > high or a default outside its range, a state_size outside
// [0, kMaxLawStates] for the default gains and any n of 1 to kMaxLinks, a
// name that is already registered.
void load_controller_plugins(const std::vector<std::string>& paths);

}  // namespace ftclab
