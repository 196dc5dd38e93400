// The campaign document's fields, described once (core/util/document_fields.hpp):
// campaign_from_json takes its keys and plain ranges from here, and
// `ftclab schema campaign` its schema (campaign_schema.hpp).
#pragma once

#include <string>
#include <vector>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/util/document_fields.hpp"

namespace ftclab {

const DocumentFields& campaign_fields();

// What a contender's name may be (ECMAScript syntax, for std::regex and the
// schema): it is a CSV cell, a JSON key and a query parameter.
inline constexpr std::size_t kMaxContenderNameLength = 64;  // the pattern's {1,64}
inline constexpr const char* kContenderNamePattern = "^[A-Za-z0-9_.-]{1,64}$";

// The keys a dispersion of distribution `d` takes (its parameters); the
// required ones are all but a normal's optional truncation (low, high).
std::vector<std::string> dispersion_keys(Distribution d);

}  // namespace ftclab
