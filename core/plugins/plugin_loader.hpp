// Controllers from shared libraries through the C ABI of
// include/ftclab/controller_plugin.h (docs/plugins.md): each is checked and
// registered beside the built-in laws, with its library's path as source.
#pragma once

#include <string>
#include <vector>

namespace ftclab {

// Loads every library (dlopen, kept open for the process) and registers its
// controllers. Call before any run starts (the registry is not thread-safe
// while it grows). Throws SpecError (path "") naming the library and the
// fault: no such file, not a shared library, no ftclab_controllers symbol,
// an ABI version other than FTCLAB_CONTROLLER_ABI_VERSION (both numbers),
// a null name or function pointer, a gain with low > high or a default
// outside its range, a name that is already registered.
void load_controller_plugins(const std::vector<std::string>& paths);

}  // namespace ftclab
