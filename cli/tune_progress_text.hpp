// One progress line of a tuning (tune and compare print it after their prefix).
#pragma once

#include <string>

#include "optimizer/tune.hpp"

namespace ftclab::cli {

// "37/200 evaluations  best 0.0123  elapsed 4 s  ETA 20 s", with the round of
// an adversarial tuning, its worst-case searches, and the validation.
std::string tune_progress_text(const TuneProgress& p, bool robust);

}  // namespace ftclab::cli
