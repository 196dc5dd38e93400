// The scenario's fields, described once (core/util/document_fields.hpp). The
// reader takes every object's keys from this list and validate() every
// field's own range; `ftclab schema scenario` builds the JSON Schema from it
// (scenario_schema.hpp). Rules between fields (com <= length, duration a
// multiple of dt, ...) stay in validate(); docs/scenario.md, "Schema", lists
// them and tests/cli/schema_check.py checks that list.
#pragma once

#include "core/util/document_fields.hpp"

namespace ftclab {

const DocumentFields& scenario_fields();

}  // namespace ftclab
