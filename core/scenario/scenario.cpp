#include "core/scenario/scenario.hpp"

namespace ftclab {

// These spellings are the JSON enum values; scenario_json.cpp parses by them.
const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::step: return "step";
    case FaultKind::ramp: return "ramp";
    case FaultKind::intermittent: return "intermittent";
  }
  return "unknown";
}

}  // namespace ftclab
