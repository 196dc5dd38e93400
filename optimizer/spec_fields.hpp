// The fields of the optimizer's documents (tune, falsify, compare), described
// once (core/util/document_fields.hpp): the parsers take their keys and plain
// ranges from here, and `ftclab schema tune|falsify|compare` their schemas
// (spec_schemas.hpp). The search keys and the metric aggregates are shared
// blocks (search_fields, metric_aggregate_fields) listed at each place.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/util/document_fields.hpp"

namespace ftclab {

const DocumentFields& tune_fields();
const DocumentFields& falsify_fields();
const DocumentFields& compare_fields();
// A box (falsify's /box, a robust block's /robust/falsify/box) relative to
// the array: "/*", "/*/path", ...
const DocumentFields& box_fields();

// The campaign keys a tune spec owns, and why: its /campaign may not give them.
const std::vector<std::pair<std::string, std::string>>& tune_owned_campaign_keys();

}  // namespace ftclab
